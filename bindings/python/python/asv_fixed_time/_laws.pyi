from __future__ import annotations

import os
from typing import Any, Literal, Optional, Sequence, Union

from typing_extensions import TypedDict, final

import numpy as np
import numpy.typing as npt

from ._common import _Array, _Rows, _Times, _Vec
from ._model import (
    ActuatorLimits, FixedTimeGains, InertiaModel, ObserverGains, ReachingGains,
    UniformObserverGains, Vessel,
)

_Desireds = Union["Desired", Sequence["Desired"]]
_Observer = Union[ObserverGains, UniformObserverGains]

@final
class Ismc:
    """The ISMC of eq. (24) (Theorem 1): the sliding surface (22) with u_n of
    Lemma 1 (23) and the reaching law (24)–(25), on the model ``model``.
    State: z of (22), shape (3,).
    """

    state_len: int
    def __new__(cls, model: Vessel, fixed_time: FixedTimeGains, reaching: ReachingGains) -> Ismc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array:
        """x_c(0) from the first measurement and desired state: z(0) = 0 (22),
        χ(0) or e(0) = σ_e(0) and d̂(0) or Φ̂(0) = 0 ((29), (37)).
        """
    def output(self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds) -> _Array:
        """The output map τ = h(t, x_c, y, y_d): shape (3,), or (n, 3) for a batch."""
    def derivative(
        self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds, tau: _Rows
    ) -> _Array:
        """The state derivative ẋ_c = f(t, x_c, y, y_d, τ): shape (len,), or (n, len)."""

@final
class FtdoIsmc:
    """FTDO-ISMC, eqs. (29)–(31) (Theorem 2): the ISMC on ``model`` with the
    fixed-time disturbance observer (29) in ``observer`` (``ObserverGains`` or
    ``UniformObserverGains``). State: [z, χ, d̂], shape (9,).
    """

    state_len: int
    def __new__(
        cls, model: Vessel, fixed_time: FixedTimeGains, reaching: ReachingGains, observer: _Observer
    ) -> FtdoIsmc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array:
        """x_c(0) from the first measurement and desired state: z(0) = 0 (22),
        χ(0) or e(0) = σ_e(0) and d̂(0) or Φ̂(0) = 0 ((29), (37)).
        """
    def output(self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds) -> _Array:
        """The output map τ = h(t, x_c, y, y_d): shape (3,), or (n, 3) for a batch."""
    def derivative(
        self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds, tau: _Rows
    ) -> _Array:
        """The state derivative ẋ_c = f(t, x_c, y, y_d, τ): shape (len,), or (n, len)."""

@final
class FtuoIsmc:
    """FTUO-ISMC, eqs. (36)–(39) with (39) completed (errata E11; Theorem 3):
    the law knows only the inertia ``inertia`` (an ``InertiaModel``), and its
    observer (37) in ``observer`` estimates the lumped disturbance Φ of (36).
    State: [z, e, Φ̂], shape (9,).
    """

    state_len: int
    def __new__(
        cls, inertia: InertiaModel, fixed_time: FixedTimeGains, reaching: ReachingGains, observer: _Observer
    ) -> FtuoIsmc: ...
    def initial_state(self, eta: _Vec, nu: _Vec, desired: Desired) -> _Array:
        """x_c(0) from the first measurement and desired state: z(0) = 0 (22),
        χ(0) or e(0) = σ_e(0) and d̂(0) or Φ̂(0) = 0 ((29), (37)).
        """
    def output(self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds) -> _Array:
        """The output map τ = h(t, x_c, y, y_d): shape (3,), or (n, 3) for a batch."""
    def derivative(
        self, t: _Times, state: _Rows, eta: _Rows, nu: _Rows, desired: _Desireds, tau: _Rows
    ) -> _Array:
        """The state derivative ẋ_c = f(t, x_c, y, y_d, τ): shape (len,), or (n, len)."""

_Law = Union[Ismc, FtdoIsmc, FtuoIsmc]

@final
class Desired:
    """What the desired trajectory lets a law know at one instant: η_d, ν_d,
    the thrust τ_d driving them and Θ_d of (19) (σ̇_d = R(φ_d)M⁻¹τ_d + Θ_d).

    ``Desired.of_model(model, eta, nu, thrust)`` computes Θ_d from the
    reference model ``model``; ``Desired(eta, nu, thrust, theta)`` takes a
    Θ_d computed elsewhere. R(φ_d) is always computed from η_d.
    """

    def __new__(cls, eta: _Vec, nu: _Vec, thrust: _Vec, theta: _Vec) -> Desired: ...
    @staticmethod
    def of_model(model: Vessel, eta: _Vec, nu: _Vec, thrust: _Vec) -> Desired:
        """The desired state of the reference model ``model`` at (η_d, ν_d) under τ_d."""
    @property
    def eta(self) -> _Array:
        """η_d = [x_d, y_d, φ_d]."""
    @property
    def nu(self) -> _Array:
        """ν_d = [u_d, v_d, r_d]."""
    @property
    def thrust(self) -> _Array:
        """τ_d."""
    @property
    def theta(self) -> _Array:
        """Θ_d of (19)."""
    @property
    def rotation(self) -> _Array:
        """R(φ_d) of (8), shape (3, 3)."""

@final
class PeriodicThrust:
    """The desired thrust of Section 5, τ_d(t) = [surge, sway·cos²(ωt),
    yaw·sin²(ωt)]; ``PeriodicThrust()`` is the paper's (``surge``, ``sway``,
    ``yaw``, ``angular_frequency`` by keyword override it).
    """

    def __new__(
        cls, *, surge: float = 5.0, sway: float = 2.0, yaw: float = 1.0,
        angular_frequency: float = 0.3141592653589793,
    ) -> PeriodicThrust: ...
    def as_dict(self) -> dict[str, float]:
        """The parameters as a dict."""

@final
class ReferenceModel:
    """The desired trajectory (13)–(14) for a user's loop: the reference model
    ``model`` driven by ``thrust`` (default: the paper's) with no
    disturbance, from (η_d, ν_d) at ``t0``, by classical RK4 in sub-steps of
    at most ``max_step`` (1e-3 s in Section 5).

    It pickles and copies at its current time and state: the copy goes on
    as the original would, bit for bit.
    """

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
    def time(self) -> float:
        """The current time (s)."""
    def desired(self) -> Desired:
        """The desired state now."""
    def advance(self, dt: float) -> Desired:
        """Advances by ``dt`` > 0 and returns the desired state at the new time
        (GIL released).
        """

@final
class SampledController:
    """A law run by the caller's loop: ``SampledController(law,
    max_substep=1e-3, limits=None, timing="immediate")`` with ``law`` an
    ``Ismc``, ``FtdoIsmc`` or ``FtuoIsmc`` and ``limits`` an
    ``ActuatorLimits``.

    ``step(dt, eta, nu, desired)`` returns the τ to apply over ``dt`` and
    advances the law's state over ``dt`` with it: with ``timing =
    "immediate"`` the τ of this measurement (η, ν) and desired state, with
    ``"one_period_delay"`` the τ computed at the previous step (zero at the
    first), as under a Jacobi co-simulation master. The state
    starts at the first step from that step's measurement, as (22), (29),
    (37) set it. Errors name the field: ``dt`` not > 0, a non-finite input,
    a law whose τ or state came out non-finite (the state is then kept).

    It pickles and copies with its law, limits, state, clock and last τ, so a
    rollout can be checkpointed or branched and resumed bit for bit.
    """

    def __new__(cls, law: _Law, max_substep: float = 1e-3, limits: Optional[ActuatorLimits] = None,
                timing: Literal["immediate", "one_period_delay"] = "immediate") -> SampledController: ...
    def step(self, dt: float, eta: _Vec, nu: _Vec, desired: Desired) -> _Array:
        """One sample: τ now, then the state advanced over ``dt``."""
    def reset(self, t0: float = 0.0) -> None:
        """Forgets the state (the next step initialises it) and restarts the
        clock at ``t0``.
        """
    @property
    def state(self) -> Optional[_Array]:
        """The law's state x_c (see the law's ``state_len``), or None before
        the first step. Setting it checks the length and that every entry is
        finite.
        """
    @state.setter
    def state(self, value: _Vec) -> None: ...
    @property
    def time(self) -> float:
        """The controller's clock (s): t₀ plus the sum of the steps' dt."""
    @property
    def max_substep(self) -> float:
        """The bound on the RK4 sub-step (s)."""
    @property
    def timing(self) -> str:
        """When a computed τ is applied: ``"immediate"`` or ``"one_period_delay"``."""
    def held_thrust(self) -> _Array:
        """The τ the last step returned (zero before the first)."""
    @property
    def was_limited(self) -> bool:
        """Whether the limits changed the last step's τ."""
