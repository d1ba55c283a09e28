from __future__ import annotations

import os
from typing import Any, Literal, Optional, Sequence, Union

from typing_extensions import TypedDict, final

import numpy as np
import numpy.typing as npt

from ._common import _Array, _Metrics, _Vec
from ._model import ActuatorLimits
from ._model import FixedTimeGains, ObserverGains, ReachingGains

@final
class Trace:
    """A recorded run: samples every ``record_interval`` (10 ms in Section 5),
    each a row of the arrays below, shape (n,) for ``t`` and (n, 3) for the rest.
    """

    @property
    def t(self) -> _Array:
        """Sample times (s), shape (n,)."""
    @property
    def eta(self) -> _Array:
        """η = [x, y, φ] (6)."""
    @property
    def nu(self) -> _Array:
        """ν = [u, v, r] (7)."""
    @property
    def eta_d(self) -> _Array:
        """η_d of (13)."""
    @property
    def nu_d(self) -> _Array:
        """ν_d of (14)."""
    @property
    def eta_e(self) -> _Array:
        """η_e = η − η_d (20)."""
    @property
    def sigma_e(self) -> _Array:
        """σ_e = σ − σ_d (15), (20)."""
    @property
    def s(self) -> _Array:
        """The sliding surface s of (22)."""
    @property
    def s_dot(self) -> _Array:
        """ṡ."""
    @property
    def tau(self) -> _Array:
        """τ at the sample instant."""
    @property
    def disturbance(self) -> _Array:
        """d(t) of (7)."""
    @property
    def lumped_disturbance(self) -> _Array:
        """Φ of (36)."""
    @property
    def z(self) -> _Array:
        """z of (22), shape (n, 3)."""
    @property
    def estimate(self) -> Optional[_Array]:
        """The observer's estimate (d̂ for FTDO-ISMC, Φ̂ for FTUO-ISMC), shape
        (n, 3), or None for the ISMC.
        """
    @property
    def estimated_truth(self) -> Optional[_Array]:
        """What the estimate estimates (d or Φ), shape (n, 3), or None for the ISMC."""
    @property
    def step_tau(self) -> _Array:
        """τ at every RK4 step (not only the samples), shape (steps, 3)."""
    @property
    def controller(self) -> str:
        """The law that ran."""
    def config(self) -> dict[str, float]:
        """The run's settings as a dict."""
    def metrics(self) -> _Metrics:
        """The report's measurements of this run (as in ``summary.json``):
        settling times of ‖η_e‖∞ and ‖σ_e‖∞ per level, the surface time
        (‖s‖∞ < 1e-3 for good), final errors, peak and total variation of τ,
        the chattering ratio, and for observer laws the estimation metrics
        and the check of Assumption 1 or 2.
        """
    def to_dict(self) -> dict[str, _Array]:
        """Every column as a dict of arrays: ``t`` (n,), and (n, 3) each of
        ``eta``, ``nu``, ``eta_d``, ``nu_d``, ``eta_e``, ``sigma_e``, ``s``,
        ``s_dot``, ``tau``, ``disturbance``, ``lumped_disturbance``, ``z``,
        and ``estimate``, ``estimated_truth`` for the observer laws.
        """
    def to_pandas(self) -> Any:
        """The columns as a pandas DataFrame (pandas is an optional
        dependency: an ``ImportError`` says so if it is missing): ``t`` and,
        for each (n, 3) column of ``to_dict``, ``name_1``, ``name_2``, ``name_3``.
        """
    def __len__(self) -> int: ...

@final
class Scenario:
    """One closed-loop run, as configured by a scenario file.

    ``Scenario.preset(name)`` is one of the paper's runs (``Scenario.presets()``
    lists them); ``Scenario.load(path)`` and ``Scenario.from_toml(text)`` read
    a scenario file (errors name the key and line: ``FileError``).
    ``run()`` integrates it (releasing the GIL) and returns a ``Trace``.
    """

    @staticmethod
    def preset(name: str) -> Scenario:
        """A Section 5 preset by name, e.g. ``"ismc-case1"``, ``"ftuo-ismc"``."""
    @staticmethod
    def presets() -> list[str]:
        """The preset names."""
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Scenario:
        """A scenario file (TOML)."""
    @staticmethod
    def from_toml(text: str) -> Scenario:
        """A scenario from TOML text."""
    def to_toml(self) -> str:
        """The scenario as TOML text (``Scenario.from_toml`` reads it back)."""
    @property
    def name(self) -> str:
        """The run's name."""
    @property
    def law(self) -> str:
        """The law's name: ``"ismc"``, ``"ftdo-ismc"``, ``"ftuo-ismc"``, …."""
    def sim(self) -> dict[str, float]:
        """The scenario's integration settings as a dict (``step``,
        ``horizon``, ``record_interval``, ``divergence_bound``).
        """
    def run(self, horizon: Optional[float] = None, step: Optional[float] = None) -> Trace:
        """Integrates the closed loop by RK4 with the scenario's settings, or
        with ``horizon`` and ``step`` (s) if given; the GIL is released while
        it runs. A divergence raises ``DivergenceError`` with its time and state.
        """
    def run_sampled(
        self,
        rate: float,
        plant_step: float = 1e-3,
        horizon: Optional[float] = None,
        limits: Optional[ActuatorLimits] = None,
        timing: Literal["immediate", "one_period_delay"] = "immediate",
        clock: Literal["multiples", "nanoseconds"] = "multiples",
    ) -> dict[str, Any]:
        """Runs the scenario's law sampled at ``rate`` (Hz) around its plant:
        τ held over each period, the plant (6)–(7) and the law's state by RK4
        in sub-steps of at most ``plant_step``, for ``horizon`` (default the
        scenario's), under ``limits`` (an ``ActuatorLimits``; the scenario's
        own are not applied). GIL released. Returns a dict: ``t`` (n+1,),
        ``error`` = max(‖η_e‖∞, ‖σ_e‖∞) at each sample before τ (n+1,),
        ``tau`` (n, 3), ``plant`` = η, ν at each sample (n+1, 6),
        ``limited_samples``. ``timing`` = ``"immediate"`` applies each τ over
        its own period, ``"one_period_delay"`` over the next (zero over the
        first), as a Jacobi master does; ``clock`` = ``"multiples"`` samples
        at k/rate, ``"nanoseconds"`` at a master's integer-nanosecond times
        (libcosim's). A ``DivergenceError`` here carries η, ν, η_d, ν_d; the
        law's state entries are zero.
        """
    def validate(self) -> None:
        """Checks every value's domain (raises ``InvalidParameter``)."""
    def __hash__(self) -> int: ...

@final
class StudyRow:
    """What one run of a study measured. ``as_dict()`` gives every field;
    rows pickle (to travel between processes).
    """

    def as_dict(self) -> dict[str, Any]:
        """The fields: index, law, inputs, step, settling (per level 1e-1,
        1e-2, 1e-3 of max(‖η_e‖∞, ‖σ_e‖∞)), surface_time, peak_tau,
        chattering_ratio, bound, bound_held, diverged_at, extra, integrator,
        steps, rejected_steps. Times not reached are None.
        """
    @staticmethod
    def from_dict(d: dict[str, Any]) -> StudyRow:
        """A row from its ``as_dict()`` (what unpickling calls)."""
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...

@final
class Study:
    """A study file: ``Study.preset(name)`` (``fixed-time``, ``initial-conditions``,
    ``model-error``, ``sampling-and-limits``, ``step-size``), ``Study.load(path)``
    or ``Study.from_toml(text)``. ``len(study)`` points, each run alone by
    ``run_point(i)`` (for a cluster: see ``examples/sweep_on_dask.py``), or all by
    ``run_sweep(study)``; ``rows_csv(rows)`` writes the CLI's CSV.
    """

    @staticmethod
    def preset(name: str) -> Study:
        """A preset study by name."""
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Study:
        """A study file (TOML)."""
    @staticmethod
    def from_toml(text: str) -> Study:
        """A study from TOML text."""
    @property
    def name(self) -> str:
        """The study's name (its file's ``study`` tag)."""
    def __len__(self) -> int: ...
    def run_point(self, index: int) -> StudyRow:
        """Runs point ``index`` alone (GIL released): the row ``run_sweep``
        gives at that index, but a step-size study's observed order, which
        ``rows_csv`` joins.
        """
    def rows_csv(self, rows: Sequence[StudyRow]) -> str:
        """The CSV the CLI writes (``asv-fixed-time sweep``) for these rows, in
        the order given.
        A row whose inputs or outputs do not have this study's columns (a
        row of another study) is a ``ValueError`` naming it.
        """
    def column_names(self) -> tuple[list[str], list[str]]:
        """The column names of the study's inputs and its own outputs."""
    def as_dict(self) -> dict[str, Any]:
        """The study as a dict (its file's keys), which ``Study.from_dict`` reads
        back; studies pickle through it (to travel to a cluster's workers).
        """
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Study:
        """A study from its ``as_dict()``, validated like a file."""
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...

def run_sweep(study: Union[Study, str]) -> list[StudyRow]:
    """Runs every point of a study (a ``Study`` or a preset name) in parallel
    on the machine's cores, GIL released, and returns the rows in point order.
    """

def reaching_time_bound(reaching: ReachingGains) -> float:
    """T₀ of (27), the reaching-time bound of the reaching law (24)–(25) (s)."""

def observer_time_bound(observer: ObserverGains, kappa: _Vec) -> list[Optional[float]]:
    """The observer's fixed-time bound T* after (30)/(38) per axis (errata E9
    reading) for rate bounds ``kappa`` (Assumption 1: |aᵢωᵢ|; Assumption 2:
    h₀): a float per axis, or None where the bound is undefined (γᵢ ≤ 1 as in
    Section 5, or βᵢ ≤ κᵢ).
    """

def lemma1_certificate(fixed_time: FixedTimeGains) -> dict[str, Any]:
    """The numerical certificate of Lemma 1's settling time t_f for these
    gains (the paper gives none, errata E15): a dict with ``bound`` (s), the
    grid supremum and where it was measured, the decade times and the tail
    ratio. Takes seconds; the GIL is released.
    """
