"""asv_fixed_time: Cui & Sun (2020), fixed-time trajectory tracking of an
autonomous surface vehicle, on NumPy arrays (the Rust crate asv-fixed-time,
through PyO3). Every class names the paper's equations in its docstring."""

from .asv_fixed_time import *  # noqa: F401,F403
from .asv_fixed_time import __version__  # noqa: F401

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
