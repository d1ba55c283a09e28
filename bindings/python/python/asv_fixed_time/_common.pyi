from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

from typing_extensions import TypedDict, final

import numpy as np
import numpy.typing as npt

_Array = npt.NDArray[np.float64]
# Any array-like of real numbers (int or float dtype); shape (3,) or (n, 3)
# where a method takes a batch.
_Vec = Union[npt.NDArray[np.floating[Any]], npt.NDArray[np.integer[Any]], Sequence[float]]
# Where a batch along a leading axis is taken: also rows of numbers.
_Rows = Union[_Vec, Sequence[Sequence[float]]]
_Times = Union[float, npt.NDArray[np.floating[Any]], Sequence[float]]
_Triple = tuple[float, float, float]

# Trace.metrics(), as in summary.json (docs/summary.md): settling times of
# |eta_e|inf and |sigma_e|inf per level (None if never settled).
_Levels = TypedDict("_Levels", {"1e-2": Optional[float], "1e-3": Optional[float], "1e-4": Optional[float]})

class _SettlingTimes(TypedDict):
    eta: _Levels
    sigma: _Levels

class _FinalError(TypedDict):
    eta: float
    s: float
    sigma: float

class _ObserverMetrics(TypedDict):
    estimates: str
    band: _Triple
    convergence_time: tuple[Optional[float], Optional[float], Optional[float]]
    peak_truth: _Triple

class _AssumptionCheck(TypedDict):
    assumption: str
    sup_rate: _Triple
    beta: _Triple
    holds: tuple[bool, bool, bool]

class _Metrics(TypedDict):
    """What Trace.metrics() returns (the report's measurements of one run)."""

    settling_time: _SettlingTimes
    surface_time: Optional[float]
    final_error: _FinalError
    peak_tau: _Triple
    total_variation_tau: _Triple
    chattering_ratio: _Triple
    observer: Optional[_ObserverMetrics]
    assumption: Optional[_AssumptionCheck]

class InvalidParameter(ValueError):
    """A parameter outside its domain. The message names the field, its value and the allowed range; the attributes `field` (str) and `value` (float) hold the first two."""

    field: str
    value: float

class DivergenceError(RuntimeError):
    """A run whose state became non-finite or left its divergence bound. Attributes: `time` (s) and `state`, the 21 numbers [eta, nu, eta_d, nu_d, z, observer, estimate]."""

    time: float
    state: _Array

class FileError(ValueError):
    """A malformed scenario or study file: the message names the key and, where known, the line (attribute `line`, 1-based, or None)."""

    line: Optional[int]
