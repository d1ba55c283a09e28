from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union, overload

from typing_extensions import TypedDict, final

import numpy as np
import numpy.typing as npt

from ._common import _Array, _Rows, _Vec

@final
class Vessel:
    """The vessel model of Section 3 (CyberShip II by default).

    ``Vessel(**params)`` takes any of the 23 parameters of eqs. (10)–(12) by
    name (``m``, ``i_z``, ``x_g``, ``x_u_dot``, …, ``n_abs_r_r``; see
    ``Vessel.cybership2().params()``); those not given keep CyberShip II's
    values, as in a scenario file's ``[model]`` table. An unknown name is a
    ``TypeError``; a value outside its domain (m ≤ 0, M not positive
    definite, a non-finite value) an ``InvalidParameter`` (``ValueError``)
    naming the field, its value and the rule.
    """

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
    def cybership2() -> Vessel:
        """CyberShip II, the parameters of the paper's Table (Skjetne et al.)."""
    def params(self) -> dict[str, float]:
        """The 23 parameters as a dict (name → value)."""
    def changed(self) -> dict[str, float]:
        """The parameters that differ from CyberShip II's, as a dict."""
    def mass_matrix(self) -> _Array:
        """The inertia matrix M of eq. (10), shape (3, 3)."""
    def mass_matrix_inverse(self) -> _Array:
        """M⁻¹, shape (3, 3)."""
    def coriolis(self, nu: _Rows) -> _Array:
        """The Coriolis–centripetal matrix C(ν) of eq. (11): shape (3, 3), or
        (n, 3, 3) for ν of shape (n, 3).
        """
    def damping(self, nu: _Rows) -> _Array:
        """The damping matrix D(ν) of eq. (12): shape (3, 3), or (n, 3, 3)."""
    def plant_rhs(self, eta: _Rows, nu: _Rows, tau: _Rows, d: Optional[_Rows] = None) -> tuple[_Array, _Array]:
        """The plant (6)–(7) with g(η) = 0: returns (η̇, ν̇), η̇ = R(φ)ν and
        ν̇ = M⁻¹(τ − C(ν)ν − D(ν)ν) + R(φ)ᵀd; ``d`` defaults to zero. Each
        argument shape (3,) or (n, 3); the results (3,) or (n, 3).
        """
    def plant_jacobian(self, eta: _Rows, nu: _Rows, d: Optional[_Rows] = None) -> _Array:
        """∂(η̇, ν̇)/∂(η, ν) of the plant (6)–(7), shape (6, 6) (or (n, 6, 6)),
        rows (η̇, ν̇), columns (x, y, φ, u, v, r); ``d`` defaults to zero.
        """
    def input_jacobian(self) -> _Array:
        """∂ν̇/∂τ = M⁻¹, the input Jacobian of eq. (7), shape (3, 3)."""
    def hydrodynamic_force_jacobian(self, nu: _Rows) -> _Array:
        """∂(C(ν)ν + D(ν)ν)/∂ν, shape (3, 3) (or (n, 3, 3))."""
    @overload
    def kinetic_energy(self, nu: Sequence[float]) -> float:
        """The kinetic energy ½ νᵀMν: a float, or shape (n,) for ν of shape (n, 3)."""
    @overload
    def kinetic_energy(self, nu: Sequence[Sequence[float]]) -> _Array:
        """The kinetic energy ½ νᵀMν: a float, or shape (n,) for ν of shape (n, 3)."""
    @overload
    def kinetic_energy(self, nu: npt.NDArray[Any]) -> Union[float, _Array]:
        """The kinetic energy ½ νᵀMν: a float, or shape (n,) for ν of shape (n, 3)."""
    def __hash__(self) -> int: ...

@final
class FixedTimeGains:
    """Gains of Lemma 1, eqs. (2)–(3) and u_n of (23): ``rho`` ∈ (0, 1), from which (3) computes the exponents, and ``k1``, ``k1_prime``, ``k1_double_prime``, ``k2``, ``k2_prime``, ``k2_double_prime`` > 0. ``FixedTimeGains.uniform(rho, k)`` sets all six to k (Section 5: rho = 0.3, k = 5)."""

    def __new__(
        cls, *, rho: float, k1: float, k1_prime: float, k1_double_prime: float,
        k2: float, k2_prime: float, k2_double_prime: float,
    ) -> FixedTimeGains: ...
    @staticmethod
    def uniform(rho: float, k: float) -> FixedTimeGains:
        """All six gains equal to ``k``."""
    def as_dict(self) -> dict[str, float]:
        """The gains as a dict, named as the constructor's arguments."""

@final
class ReachingGains:
    """Reaching-law gains of eq. (24): ``xi_1``, ``xi_2`` > 0, 0 < ``alpha`` < 1 < ``beta``. T₀ of (27) is ``reaching_time_bound(gains)``."""

    def __new__(cls, *, xi_1: float, xi_2: float, alpha: float, beta: float) -> ReachingGains: ...
    def as_dict(self) -> dict[str, float]:
        """The gains as a dict, named as the constructor's arguments."""

@final
class ObserverGains:
    """Gains of the paper's observers (29) and (37), one per axis (sequences of three): ``lambda_1``, ``lambda_2``, ``beta``, ``gamma`` > 0. The fixed-time guarantee after (30) needs gamma > 1, which Section 5 does not have (errata E8): such gains are accepted. ``ObserverGains.section_5_2()`` and ``section_5_3()`` are the paper's."""

    def __new__(
        cls, *, lambda_1: _Vec, lambda_2: _Vec, beta: _Vec, gamma: _Vec
    ) -> ObserverGains: ...
    @staticmethod
    def section_5_2() -> ObserverGains:
        """Section 5.2: λ₁ = λ₂ = 6, β = [9, 6, 3], γ = [0.3, 0.3, 0.8]."""
    @staticmethod
    def section_5_3() -> ObserverGains:
        """Section 5.3: λ₁ = λ₂ = 6, β = [9, 7, 4], γ = [0.3, 0.3, 0.6]."""
    def as_dict(self) -> dict[str, tuple[float, float, float]]:
        """The gains as a dict, named as the constructor's arguments."""

@final
class UniformObserverGains:
    """Gains of the uniform observer (beyond the paper; Cruz-Zavala, Moreno and Fridman 2011) in the slots of (29)/(37), one per axis: ``k_1``, ``k_2``, ``mu_1``, ``mu_2`` > 0. ``UniformObserverGains.matching(paper)`` keeps the paper's numbers where they have a counterpart."""

    def __new__(cls, *, k_1: _Vec, k_2: _Vec, mu_1: _Vec, mu_2: _Vec) -> UniformObserverGains: ...
    @staticmethod
    def matching(paper: ObserverGains) -> UniformObserverGains:
        """k₁ = λ₁, k₂ = 2β, μ₁ = μ₂ = 1 (needs λ₁ = λ₂ on every axis)."""
    def as_dict(self) -> dict[str, tuple[float, float, float]]:
        """The gains as a dict, named as the constructor's arguments."""

@final
class ActuatorLimits:
    """Magnitude and rate limits on τ (beyond the paper), applied by a
    ``SampledController``: ``magnitude`` τ̄ᵢ > 0 with |τᵢ| ≤ τ̄ᵢ, ``rate`` ṙᵢ > 0
    (per second) with |Δτᵢ| ≤ ṙᵢ·dt between samples, each a sequence of three
    (default: unlimited), and ``anti_windup`` (default True): z of (22) is
    not integrated while τ is limited.
    """

    def __new__(
        cls, *, magnitude: _Vec = ..., rate: _Vec = ..., anti_windup: bool = True
    ) -> ActuatorLimits:
        """magnitude and rate default to (inf, inf, inf): no limit."""
    def as_dict(self) -> dict[str, Any]:
        """The limits as a dict."""

@final
class InertiaModel:
    """What the FTUO-ISMC knows of the plant: its inertia M of (10), nothing
    else. ``InertiaModel(mass)`` takes a symmetric positive definite float64
    (3, 3) array; ``InertiaModel.of(vessel)`` takes a vessel's M.
    """

    def __new__(cls, mass: _Array) -> InertiaModel: ...
    @staticmethod
    def of(vessel: Vessel) -> InertiaModel:
        """The inertia of ``vessel`` (its M and M⁻¹ as the vessel computed them)."""
    def mass(self) -> _Array:
        """M, shape (3, 3)."""
