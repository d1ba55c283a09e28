//! The fixed-time disturbance observer (29) with the corrected auxiliary
//! variable χ₀ = σ_e − χ (errata E7), and the FTDO-ISMC law (31)
//! (Theorem 2).

use nalgebra::{Matrix3x6, RealField, Vector3};

use super::{
    observer_initial_state, thrust_from_bracket, thrust_jacobian, Analysis, Controller, Desired,
    EstimateKind, FixedTimeLaw, Ismc, Measurement, ObserverGains, ObserverLaw, ObserverLawState,
    ObserverWarning, ReachingLaw, SlidingObserver, TrackingErrors,
};
use crate::error::ParameterError;

/// FTDO, eq. (29): χ₀ = σ_e − χ, χ̇ = R M⁻¹τ − R_d M⁻¹τ_d + Θ_e + d̂ + ψ(χ₀),
/// d̂̇ᵢ = βᵢ sign(χ₀ᵢ), χ(0) = σ_e(0), d̂(0) = 0. Its error dynamics are (30).
#[derive(Debug, Clone, PartialEq)]
pub struct Ftdo {
    core: SlidingObserver,
}

impl Ftdo {
    /// Validates the gains (γᵢ ≤ 1 is accepted with a warning).
    ///
    /// # Errors
    ///
    /// As [`SlidingObserver::new`]: a gain that is not finite and positive.
    pub fn new(gains: ObserverGains) -> Result<Self, ParameterError> {
        Ok(Self {
            core: SlidingObserver::new(gains)?,
        })
    }

    /// The FTDO's structure with either observer law in the slots of (29):
    /// [`ObserverLaw::Paper`] is (29) itself, [`ObserverLaw::Uniform`] the
    /// uniform observer beyond the paper.
    ///
    /// # Errors
    ///
    /// As [`SlidingObserver::from_law`].
    pub fn with_law(law: ObserverLaw) -> Result<Self, ParameterError> {
        Ok(Self {
            core: SlidingObserver::from_law(law)?,
        })
    }

    /// The observer core.
    pub fn core(&self) -> &SlidingObserver {
        &self.core
    }

    /// (χ̇, d̂̇) of (29), given the law's model (through `law`) and the thrust τ.
    pub fn derivative<T: RealField + Copy>(
        &self,
        law: &Ismc,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
        chi: &Vector3<T>,
        d_hat: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let e = TrackingErrors::new(y, yd);
        let theta_error = law.theta_error(yd, &e);
        self.derivative_from(law, &e, &theta_error, yd, tau, chi, d_hat)
    }

    /// [`Self::derivative`] from the errors and Θ_e the law has already
    /// evaluated (the fused path of [`FtdoIsmc::evaluate`]).
    #[allow(clippy::too_many_arguments)]
    fn derivative_from<T: RealField + Copy>(
        &self,
        law: &Ismc,
        e: &TrackingErrors<T>,
        theta_error: &Vector3<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
        chi: &Vector3<T>,
        d_hat: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let m_inv = law.model().mass_matrix_inverse_as::<T>();
        let chi0 = e.sigma_e - chi;
        let chi_dot = e.rotation * (m_inv * tau) - e.rotation_d * (m_inv * yd.thrust())
            + theta_error
            + d_hat
            + self.core.correction(&chi0);
        (chi_dot, self.core.estimate_rate(&chi0))
    }
}

/// FTDO-ISMC, eq. (31): the ISMC bracket of (24) with −d̂ added.
#[derive(Debug, Clone, PartialEq)]
pub struct FtdoIsmc {
    law: Ismc,
    observer: Ftdo,
}

impl FtdoIsmc {
    /// Combines the ISMC of (24) with the FTDO of (29).
    ///
    /// # Examples
    ///
    /// The law (31) starts with d̂(0) = 0 and χ(0) = σ_e(0): on the desired
    /// trajectory it hands over τ_d, and its estimate then moves with the
    /// observer (29) only:
    ///
    /// ```
    /// use asv_fixed_time_core::control::{
    ///     Controller, FixedTimeGains, FixedTimeLaw, Measurement, ReachingGains, ReachingLaw,
    /// };
    /// use asv_fixed_time_core::control::{Desired, Ftdo, FtdoIsmc, Ismc, ObserverGains};
    /// use asv_fixed_time_core::vessel::Vessel;
    /// use nalgebra::Vector3;
    ///
    /// let fixed = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    /// let reaching =
    ///     ReachingLaw::new(ReachingGains { xi_1: 3.0, xi_2: 3.0, alpha: 0.5, beta: 2.0 }).unwrap();
    /// let vessel = Vessel::cybership2();
    /// let observer = Ftdo::new(ObserverGains::section_5_2()).unwrap();
    /// let law = FtdoIsmc::new(Ismc::new(vessel.clone(), fixed, reaching), observer);
    /// let (eta, nu) = (Vector3::new(1.0, 2.0, 0.8), Vector3::new(0.3, -0.1, 0.05));
    /// let tau_d = Vector3::new(5.0, 1.0, 0.2);
    /// let yd = Desired::of_model(&vessel, eta, nu, tau_d);
    /// let y = Measurement { eta, nu };
    /// let x0 = law.initial_state(&y, &yd);
    /// assert_eq!(x0.estimate, Vector3::zeros());
    /// assert!((law.output(0.0, &x0, &y, &yd) - tau_d).amax() < 1e-12);
    /// ```
    pub fn new(law: Ismc, observer: Ftdo) -> Self {
        Self { law, observer }
    }

    /// The underlying ISMC.
    pub fn ismc(&self) -> &Ismc {
        &self.law
    }

    /// The observer.
    pub fn observer(&self) -> &Ftdo {
        &self.observer
    }

    /// τ of eq. (31).
    pub fn thrust<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
        d_hat: &Vector3<T>,
    ) -> Vector3<T> {
        let (e, b) = self.law.bracket(y, yd, z);
        thrust_from_bracket(
            &self.law.model().mass_matrix_in(),
            &e.rotation,
            &(b - d_hat),
        )
    }

    /// Explicit ∂τ/∂(η_e, σ_e) of (31), with z and d̂ fixed.
    pub fn thrust_jacobian(
        &self,
        y: &Measurement,
        yd: &Desired,
        z: &Vector3<f64>,
        d_hat: &Vector3<f64>,
    ) -> Matrix3x6<f64> {
        let (e, b) = self.law.bracket(y, yd, z);
        let (d_eta, d_sigma) = self.law.bracket_jacobian(y, &e, z);
        thrust_jacobian(
            &self.law.model().mass_matrix(),
            &e.rotation,
            &(b - d_hat),
            &d_eta,
            &d_sigma,
        )
    }
}

impl<T: RealField + Copy> Controller<T> for FtdoIsmc {
    type State = ObserverLawState<T>;
    fn initial_state(&self, y: &Measurement<T>, yd: &Desired<T>) -> ObserverLawState<T> {
        observer_initial_state(y, yd)
    }
    fn output(
        &self,
        _t: T,
        xc: &ObserverLawState<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
    ) -> Vector3<T> {
        self.thrust(y, yd, &xc.z, &xc.estimate)
    }
    fn derivative(
        &self,
        t: T,
        xc: &ObserverLawState<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
    ) -> ObserverLawState<T> {
        let z = <Ismc as Controller<T>>::derivative(&self.law, t, &xc.z, y, yd, tau);
        let (observer, estimate) =
            self.observer
                .derivative(&self.law, y, yd, tau, &xc.observer, &xc.estimate);
        ObserverLawState {
            z,
            observer,
            estimate,
        }
    }
    /// τ of (31) through `limit` (the actuator, or the identity) and the
    /// state derivative (ż = u_n, the observer (29) driven by that τ), from
    /// one evaluation of the terms of (24): the simulator's fast path, equal
    /// to [`Controller::output`] then [`Controller::derivative`].
    fn evaluate(
        &self,
        _t: T,
        xc: &ObserverLawState<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        limit: &mut dyn FnMut(Vector3<T>) -> Vector3<T>,
    ) -> (Vector3<T>, ObserverLawState<T>) {
        let k = self.law.terms(y, yd, &xc.z);
        let tau = limit(thrust_from_bracket(
            &self.law.model().mass_matrix_in(),
            &k.errors.rotation,
            &(k.bracket - xc.estimate),
        ));
        let (observer, estimate) = self.observer.derivative_from(
            &self.law,
            &k.errors,
            &k.theta_error,
            yd,
            &tau,
            &xc.observer,
            &xc.estimate,
        );
        (
            tau,
            ObserverLawState {
                z: k.u_n,
                observer,
                estimate,
            },
        )
    }
    /// ż = 0; the observer keeps running on the applied τ.
    fn suspend_integral(&self, dx: ObserverLawState<T>) -> ObserverLawState<T> {
        dx.without_surface_integral()
    }
}

impl Analysis for FtdoIsmc {
    fn name(&self) -> &'static str {
        match self.observer.core.law() {
            ObserverLaw::Paper(_) => "ftdo-ismc",
            ObserverLaw::Uniform(_) => "ftdo-ismc-uniform",
        }
    }
    fn estimate_kind(&self) -> Option<EstimateKind> {
        Some(EstimateKind::Disturbance)
    }
    fn reaching_law(&self) -> &ReachingLaw {
        self.law.reaching_law()
    }
    fn fixed_time_law(&self) -> &FixedTimeLaw {
        self.law.fixed_time_law()
    }
    fn warnings(&self) -> &[ObserverWarning] {
        self.observer.core.warnings()
    }
    fn observer(&self) -> Option<&SlidingObserver> {
        Some(&self.observer.core)
    }
}
