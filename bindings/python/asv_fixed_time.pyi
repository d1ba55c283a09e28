"""Type stubs of asv_fixed_time: Cui & Sun (2020), fixed-time trajectory
tracking of an autonomous surface vehicle, on NumPy arrays.

Outputs are float64 arrays: vectors (3,), matrices (3, 3), traces (n, 3).
Inputs are any array-like of real numbers (a list, a tuple, an int64,
float32 or float64 array), converted as numpy.asarray does and cast to
float64; bool, complex, string and object arrays are refused (TypeError).
The maps of the model and of the laws also take a batch along a leading
axis, shape (n, 3), and return one row per sample."""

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
_Times = Union[float, npt.NDArray[np.floating[Any]], Sequence[float]]
_Desireds = Union["Desired", Sequence["Desired"]]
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

class InvalidParameter(ValueError):
    """A parameter outside its domain; names the field, its value and the rule."""

    field: str
    value: float

class DivergenceError(RuntimeError):
    """A run whose state became non-finite or left its divergence bound."""

    time: float
    state: _Array

class FileError(ValueError):
    """A malformed scenario or study file; names the key and, where known, the line."""

    line: Optional[int]

@final
class Vessel:
    """The vessel model of Section 3: M (10), C(nu) (11), D(nu) (12), plant (6)-(7)."""

    def __new__(
        cls,
        *,
        m: float = 23.8,
        i_z: float = 1.76,
        x_g: float = 0.046,
        x_u_dot: float = -2.0,
        y_v_dot: float = -10.0,
        y_r_dot: float = 0.0,
        n_v_dot: float = 0.0,
        n_r_dot: float = -1.0,
        x_u: float = -0.72253,
        x_abs_u_u: float = -1.32742,
        x_uuu: float = -5.86643,
        y_v: float = -0.88965,
        y_abs_v_v: float = -36.47287,
        y_abs_r_v: float = -0.805,
        y_r: float = -7.25,
        y_abs_v_r: float = -0.845,
        y_abs_r_r: float = -3.45,
        n_v: float = 0.0313,
        n_abs_v_v: float = 3.95645,
        n_abs_r_v: float = 0.13,
        n_r: float = -1.9,
        n_abs_v_r: float = 0.08,
        n_abs_r_r: float = -0.75,
    ) -> Vessel:
        """The 23 parameters of eqs. (10)-(12) by name; those not given keep CyberShip II's."""
    @staticmethod
    def cybership2() -> Vessel: ...
    def params(self) -> dict[str, float]: ...
    def changed(self) -> dict[str, float]:
        """The parameters that differ from CyberShip II's."""
    def mass_matrix(self) -> _Array: ...
    def mass_matrix_inverse(self) -> _Array: ...
    def coriolis(self, nu: _Vec) -> _Array:
        """C(nu) of (11): (3, 3), or (n, 3, 3) for nu of shape (n, 3)."""
    def damping(self, nu: _Vec) -> _Array:
        """D(nu) of (12): (3, 3), or (n, 3, 3)."""
    def plant_rhs(self, eta: _Vec, nu: _Vec, tau: _Vec, d: Optional[_Vec] = None) -> tuple[_Array, _Array]:
        """(eta_dot, nu_dot) of (6)-(7), each (3,) or (n, 3)."""
    def plant_jacobian(self, eta: _Vec, nu: _Vec, d: Optional[_Vec] = None) -> _Array:
        """d(eta_dot, nu_dot)/d(eta, nu): (6, 6), or (n, 6, 6)."""
    def input_jacobian(self) -> _Array: ...
    def hydrodynamic_force_jacobian(self, nu: _Vec) -> _Array:
        """d(C(nu)nu + D(nu)nu)/dnu: (3, 3), or (n, 3, 3)."""
    def kinetic_energy(self, nu: _Vec) -> Union[float, _Array]:
        """nu'M nu/2: a float, or (n,) for nu of shape (n, 3)."""
    def __hash__(self) -> int: ...

@final
class FixedTimeGains:
    """Gains of Lemma 1, eqs. (2)-(3), and u_n of (23)."""

    def __new__(
        cls, *, rho: float, k1: float, k1_prime: float, k1_double_prime: float,
        k2: float, k2_prime: float, k2_double_prime: float,
    ) -> FixedTimeGains: ...
    @staticmethod
    def uniform(rho: float, k: float) -> FixedTimeGains: ...
    def as_dict(self) -> dict[str, float]: ...

@final
class ReachingGains:
    """Reaching-law gains of eq. (24)."""

    def __new__(cls, *, xi_1: float, xi_2: float, alpha: float, beta: float) -> ReachingGains: ...
    def as_dict(self) -> dict[str, float]: ...

@final
class ObserverGains:
    """Gains of the observers (29) and (37), one per axis."""

    def __new__(
        cls, *, lambda_1: _Vec, lambda_2: _Vec, beta: _Vec, gamma: _Vec
    ) -> ObserverGains: ...
    @staticmethod
    def section_5_2() -> ObserverGains: ...
    @staticmethod
    def section_5_3() -> ObserverGains: ...
    def as_dict(self) -> dict[str, tuple[float, float, float]]: ...

@final
class UniformObserverGains:
    """Gains of the uniform observer (beyond the paper)."""

    def __new__(cls, *, k_1: _Vec, k_2: _Vec, mu_1: _Vec, mu_2: _Vec) -> UniformObserverGains: ...
    @staticmethod
    def matching(paper: ObserverGains) -> UniformObserverGains: ...
    def as_dict(self) -> dict[str, tuple[float, float, float]]: ...

@final
class ActuatorLimits:
    """Magnitude and rate limits on tau, with anti-windup of z (22)."""

    def __new__(
        cls, *, magnitude: _Vec = ..., rate: _Vec = ..., anti_windup: bool = True
    ) -> ActuatorLimits:
        """magnitude and rate default to (inf, inf, inf): no limit."""
    def as_dict(self) -> dict[str, Any]: ...

_Observer = Union[ObserverGains, UniformObserverGains]

@final
class Ismc:
    """The ISMC of eq. (24), Theorem 1. State: z of (22), shape (3,)."""

    state_len: int
    def __new__(cls, model: Vessel, fixed_time: FixedTimeGains, reaching: ReachingGains) -> Ismc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array: ...
    def output(self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds) -> _Array:
        """tau of the output map: (3,), or (n, 3) for a batch along a leading axis."""
    def derivative(
        self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds, tau: _Vec
    ) -> _Array:
        """The state derivative: (state_len,), or (n, state_len) for a batch."""

@final
class FtdoIsmc:
    """FTDO-ISMC, eqs. (29)-(31), Theorem 2. State: [z, chi, d_hat], shape (9,)."""

    state_len: int
    def __new__(
        cls, model: Vessel, fixed_time: FixedTimeGains, reaching: ReachingGains, observer: _Observer
    ) -> FtdoIsmc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array: ...
    def output(self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds) -> _Array:
        """tau of the output map: (3,), or (n, 3) for a batch along a leading axis."""
    def derivative(
        self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds, tau: _Vec
    ) -> _Array:
        """The state derivative: (state_len,), or (n, state_len) for a batch."""

@final
class InertiaModel:
    """What the FTUO-ISMC knows of the plant: its inertia M (10)."""

    def __new__(cls, mass: _Array) -> InertiaModel: ...
    @staticmethod
    def of(vessel: Vessel) -> InertiaModel: ...
    def mass(self) -> _Array: ...

@final
class FtuoIsmc:
    """FTUO-ISMC, eqs. (36)-(39) completed (errata E11), Theorem 3. State: [z, e, Phi_hat], shape (9,)."""

    state_len: int
    def __new__(
        cls, inertia: InertiaModel, fixed_time: FixedTimeGains, reaching: ReachingGains, observer: _Observer
    ) -> FtuoIsmc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array: ...
    def output(self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds) -> _Array:
        """tau of the output map: (3,), or (n, 3) for a batch along a leading axis."""
    def derivative(
        self, t: _Times, state: _Vec, eta: _Vec, nu: _Vec, desired: _Desireds, tau: _Vec
    ) -> _Array:
        """The state derivative: (state_len,), or (n, state_len) for a batch."""

_Law = Union[Ismc, FtdoIsmc, FtuoIsmc]

@final
class Desired:
    """The desired state (13)-(14) with Theta_d of (19)."""

    def __new__(cls, eta: _Vec, nu: _Vec, thrust: _Vec, theta: _Vec) -> Desired: ...
    @staticmethod
    def of_model(model: Vessel, eta: _Vec, nu: _Vec, thrust: _Vec) -> Desired: ...
    @property
    def eta(self) -> _Array: ...
    @property
    def nu(self) -> _Array: ...
    @property
    def thrust(self) -> _Array: ...
    @property
    def theta(self) -> _Array: ...
    @property
    def rotation(self) -> _Array: ...

@final
class PeriodicThrust:
    """tau_d(t) of Section 5."""

    def __new__(
        cls, *, surge: float = 5.0, sway: float = 2.0, yaw: float = 1.0,
        angular_frequency: float = 0.3141592653589793,
    ) -> PeriodicThrust: ...
    def as_dict(self) -> dict[str, float]: ...

@final
class ReferenceModel:
    """The desired trajectory (13)-(14) for a user's loop."""

    def __new__(
        cls,
        model: Vessel,
        eta_d: _Vec,
        nu_d: _Vec,
        thrust: Optional[PeriodicThrust] = None,
        t0: float = 0.0,
        max_step: float = 1e-3,
    ) -> ReferenceModel: ...
    @property
    def time(self) -> float: ...
    def desired(self) -> Desired: ...
    def advance(self, dt: float) -> Desired: ...

@final
class SampledController:
    """A law run by the caller's loop at its own rate."""

    def __new__(cls, law: _Law, max_substep: float = 1e-3, limits: Optional[ActuatorLimits] = None) -> SampledController: ...
    def step(self, dt: float, eta: _Vec, nu: _Vec, desired: Desired) -> _Array: ...
    def reset(self, t0: float = 0.0) -> None: ...
    @property
    def state(self) -> Optional[_Array]: ...
    @state.setter
    def state(self, value: _Vec) -> None: ...
    @property
    def time(self) -> float: ...
    @property
    def max_substep(self) -> float: ...
    def held_thrust(self) -> _Array: ...
    @property
    def was_limited(self) -> bool: ...

@final
class Trace:
    """A recorded closed-loop run."""

    @property
    def t(self) -> _Array: ...
    @property
    def eta(self) -> _Array: ...
    @property
    def nu(self) -> _Array: ...
    @property
    def eta_d(self) -> _Array: ...
    @property
    def nu_d(self) -> _Array: ...
    @property
    def eta_e(self) -> _Array: ...
    @property
    def sigma_e(self) -> _Array: ...
    @property
    def s(self) -> _Array: ...
    @property
    def s_dot(self) -> _Array: ...
    @property
    def tau(self) -> _Array: ...
    @property
    def disturbance(self) -> _Array: ...
    @property
    def lumped_disturbance(self) -> _Array: ...
    @property
    def z(self) -> _Array: ...
    @property
    def estimate(self) -> Optional[_Array]: ...
    @property
    def estimated_truth(self) -> Optional[_Array]: ...
    @property
    def step_tau(self) -> _Array: ...
    @property
    def controller(self) -> str: ...
    def config(self) -> dict[str, float]: ...
    def metrics(self) -> _Metrics: ...
    def to_dict(self) -> dict[str, _Array]:
        """Every column: t (n,), the others (n, 3); estimate, estimated_truth only for observer laws."""
    def to_pandas(self) -> Any:
        """The columns as a pandas DataFrame (t, then name_1..name_3 per column); needs pandas."""
    def __len__(self) -> int: ...

@final
class Scenario:
    """One closed-loop run: a Section 5 preset or a scenario file."""

    @staticmethod
    def preset(name: str) -> Scenario: ...
    @staticmethod
    def presets() -> list[str]: ...
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Scenario: ...
    @staticmethod
    def from_toml(text: str) -> Scenario: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def law(self) -> str: ...
    def sim(self) -> dict[str, float]: ...
    def run(self, horizon: Optional[float] = None, step: Optional[float] = None) -> Trace: ...
    def run_sampled(
        self,
        rate: float,
        plant_step: float = 1e-3,
        horizon: Optional[float] = None,
        limits: Optional[ActuatorLimits] = None,
    ) -> dict[str, Any]: ...
    def validate(self) -> None: ...
    def __hash__(self) -> int: ...

@final
class StudyRow:
    """What one run of a study measured."""

    def as_dict(self) -> dict[str, Any]: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> StudyRow: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...

@final
class Study:
    """A study beyond the paper: many closed-loop runs."""

    @staticmethod
    def preset(name: str) -> Study: ...
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> Study: ...
    @staticmethod
    def from_toml(text: str) -> Study: ...
    @property
    def name(self) -> str: ...
    def __len__(self) -> int: ...
    def run_point(self, index: int) -> StudyRow: ...
    def rows_csv(self, rows: Sequence[StudyRow]) -> str: ...
    def column_names(self) -> tuple[list[str], list[str]]: ...
    def as_dict(self) -> dict[str, Any]: ...
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Study: ...
    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]: ...

def run_sweep(study: Union[Study, str]) -> list[StudyRow]:
    """Runs every point of a study in parallel, GIL released."""

def reaching_time_bound(reaching: ReachingGains) -> float:
    """T0 of (27)."""

def observer_time_bound(observer: ObserverGains, kappa: _Vec) -> list[Optional[float]]:
    """T* after (30)/(38) per axis, or None where undefined."""

def lemma1_certificate(fixed_time: FixedTimeGains) -> dict[str, Any]:
    """The numerical certificate of Lemma 1's t_f (errata E15)."""
