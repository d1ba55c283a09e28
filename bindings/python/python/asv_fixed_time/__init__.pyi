"""Type stubs of asv_fixed_time: Cui & Sun (2020), fixed-time trajectory
tracking of an autonomous surface vehicle, on NumPy arrays.

Outputs are float64 arrays: vectors (3,), matrices (3, 3), traces (n, 3).
Inputs are any array-like of real numbers (a list, a tuple, an int64,
float32 or float64 array), converted as numpy.asarray does and cast to
float64; bool, complex, string and object arrays are refused (TypeError).
The maps of the model and of the laws also take a batch along a leading
axis, shape (n, 3), and return one row per sample."""

from __future__ import annotations

from ._common import DivergenceError as DivergenceError
from ._common import FileError as FileError
from ._common import InvalidParameter as InvalidParameter
from ._laws import Desired as Desired
from ._laws import FtdoIsmc as FtdoIsmc
from ._laws import FtuoIsmc as FtuoIsmc
from ._laws import Ismc as Ismc
from ._laws import PeriodicThrust as PeriodicThrust
from ._laws import ReferenceModel as ReferenceModel
from ._laws import SampledController as SampledController
from ._model import ActuatorLimits as ActuatorLimits
from ._model import FixedTimeGains as FixedTimeGains
from ._model import InertiaModel as InertiaModel
from ._model import ObserverGains as ObserverGains
from ._model import ReachingGains as ReachingGains
from ._model import UniformObserverGains as UniformObserverGains
from ._model import Vessel as Vessel
from ._runs import Scenario as Scenario
from ._runs import Study as Study
from ._runs import StudyRow as StudyRow
from ._runs import Trace as Trace
from ._runs import lemma1_certificate as lemma1_certificate
from ._runs import observer_time_bound as observer_time_bound
from ._runs import reaching_time_bound as reaching_time_bound
from ._runs import run_sweep as run_sweep

__all__ = [
    "__version__",
    "ActuatorLimits",
    "Desired",
    "DivergenceError",
    "FileError",
    "FixedTimeGains",
    "FtdoIsmc",
    "FtuoIsmc",
    "InertiaModel",
    "InvalidParameter",
    "Ismc",
    "ObserverGains",
    "PeriodicThrust",
    "ReachingGains",
    "ReferenceModel",
    "SampledController",
    "Scenario",
    "Study",
    "StudyRow",
    "Trace",
    "UniformObserverGains",
    "Vessel",
    "lemma1_certificate",
    "observer_time_bound",
    "reaching_time_bound",
    "run_sweep",
]

__version__: str
