//! The fixed-time unknown observer (37) of the lumped disturbance Φ (36),
//! with e₀ = σ_e − e (errata E7), and the FTUO-ISMC law (39) completed
//! as errata E11 reads it (Theorem 3). Neither can reach the plant's C and D:
//! they hold only the inertia M ([`InertiaModel`]) and read the desired
//! trajectory's Θ_d from [`Desired`], as (19) hands it over. That is a
//! matter of types: an FTUO cannot be given a [`Vessel`],
//!
//! ```compile_fail
//! use asv_fixed_time_core::control::{Ftuo, ObserverGains};
//! use asv_fixed_time_core::vessel::Vessel;
//! // A Vessel (with C and D) is not an InertiaModel: this does not compile.
//! let _ = Ftuo::new(Vessel::cybership2(), ObserverGains::section_5_3());
//! ```
//!
//! only its inertia:
//!
//! ```
//! use asv_fixed_time_core::control::{Ftuo, InertiaModel, ObserverGains};
//! use asv_fixed_time_core::vessel::Vessel;
//! let inertia = InertiaModel::of(&Vessel::cybership2());
//! let _ = Ftuo::new(inertia, ObserverGains::section_5_3()).unwrap();
//! ```

use nalgebra::{Matrix3, Matrix3x6, RealField, Vector3};

use super::{
    observer_initial_state, sliding_surface, thrust_from_bracket, thrust_jacobian, Analysis,
    Controller, Desired, EstimateKind, FixedTimeLaw, Measurement, ObserverGains, ObserverLaw,
    ObserverLawState, ObserverWarning, ReachingLaw, SlidingObserver, TrackingErrors,
};
use crate::error::ParameterError;
use crate::geometry::{skew_product, skew_product_jacobian};
use crate::vessel::Vessel;

/// What the FTUO side knows of the plant: its inertia M (10) and M⁻¹, nothing else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaModel {
    mass: Matrix3<f64>,
    mass_inverse: Matrix3<f64>,
}

impl InertiaModel {
    /// An inertia matrix M (10) given directly: every entry finite, M
    /// symmetric (to 1e-12 of its largest entry) and positive definite (its
    /// Cholesky factor exists). The field named in an error is `mass[(i, j)]`
    /// by its row-major index i·3 + j.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `mass[k]` for a non-finite or asymmetric
    /// entry, or `mass` (with det M) if M has no Cholesky factor.
    pub fn new(mass: Matrix3<f64>) -> Result<Self, ParameterError> {
        for (k, v) in mass.transpose().iter().enumerate() {
            crate::error::require_finite(crate::error::Field::at("mass", k), *v)?;
        }
        let scale = mass.amax();
        for i in 0..3 {
            for j in (i + 1)..3 {
                if (mass[(i, j)] - mass[(j, i)]).abs() > 1e-12 * scale {
                    return Err(ParameterError::new(
                        crate::error::Field::at("mass", 3 * i + j),
                        mass[(i, j)],
                        crate::error::Requirement::Derived {
                            rule: "M must be symmetric; its transposed entry is",
                            number: mass[(j, i)],
                        },
                    ));
                }
            }
        }
        let Some(chol) = mass.cholesky() else {
            return Err(ParameterError::rule(
                "mass",
                mass.determinant(),
                "M must be positive definite (no Cholesky factor); the value is det M",
            ));
        };
        Ok(Self {
            mass,
            mass_inverse: chol.inverse(),
        })
    }

    /// Keeps only M and M⁻¹ of `vessel` (validated when the vessel was).
    pub fn of(vessel: &Vessel) -> Self {
        Self {
            mass: vessel.mass_matrix(),
            mass_inverse: vessel.mass_matrix_inverse(),
        }
    }
    /// M of eq. (10) in the scalar `T`.
    pub fn mass_matrix_in<T: RealField + Copy>(&self) -> Matrix3<T> {
        self.mass.map(crate::scalar::constant)
    }
    /// M⁻¹ of eq. (10) in the scalar `T`.
    pub fn mass_matrix_inverse_in<T: RealField + Copy>(&self) -> Matrix3<T> {
        self.mass_inverse.map(crate::scalar::constant)
    }
}

/// FTUO, eq. (37): e₀ = σ_e − e, ė = R M⁻¹τ − R_d M⁻¹τ_d − Θ_d + S(σ₃)σ + Φ̂ + ψ(e₀),
/// Φ̂̇ᵢ = βᵢ sign(e₀ᵢ), e(0) = σ_e(0), Φ̂(0) = 0. Its error dynamics are (38).
#[derive(Debug, Clone, PartialEq)]
pub struct Ftuo {
    inertia: InertiaModel,
    core: SlidingObserver,
}

impl Ftuo {
    /// An FTUO knowing only the inertia M.
    ///
    /// # Errors
    ///
    /// As [`SlidingObserver::new`]: a gain that is not finite and positive.
    pub fn new(inertia: InertiaModel, gains: ObserverGains) -> Result<Self, ParameterError> {
        Ok(Self {
            inertia,
            core: SlidingObserver::new(gains)?,
        })
    }

    /// The FTUO's structure with either observer law in the slots of (37):
    /// [`ObserverLaw::Paper`] is (37) itself, [`ObserverLaw::Uniform`] the
    /// uniform observer beyond the paper.
    ///
    /// # Errors
    ///
    /// As [`SlidingObserver::from_law`].
    pub fn with_law(inertia: InertiaModel, law: ObserverLaw) -> Result<Self, ParameterError> {
        Ok(Self {
            inertia,
            core: SlidingObserver::from_law(law)?,
        })
    }

    /// The observer core.
    pub fn core(&self) -> &SlidingObserver {
        &self.core
    }

    /// (ė, Φ̂̇) of (37).
    pub fn derivative<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
        e_state: &Vector3<T>,
        phi_hat: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        self.derivative_from(&TrackingErrors::new(y, yd), yd, tau, e_state, phi_hat)
    }

    /// [`Self::derivative`] from the errors the law has already evaluated
    /// (the fused path of [`FtuoIsmc::evaluate`]).
    fn derivative_from<T: RealField + Copy>(
        &self,
        e: &TrackingErrors<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
        e_state: &Vector3<T>,
        phi_hat: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let m_inv = self.inertia.mass_matrix_inverse_in::<T>();
        let e0 = e.sigma_e - e_state;
        let theta_d = yd.theta();
        let e_dot = e.rotation * (m_inv * tau) - e.rotation_d * (m_inv * yd.thrust()) - theta_d
            + skew_product(&e.sigma)
            + phi_hat
            + self.core.correction(&e0);
        (e_dot, self.core.estimate_rate(&e0))
    }
}

/// Which form of eq. (39) to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Law39Form {
    /// Completed: M Rᵀ (R_d M⁻¹ τ_d + Θ_d − S(σ₃)σ − Φ̂ − u_n − ξ₁⌈s⌋^α − ξ₂⌈s⌋^β).
    #[default]
    Completed,
    /// As printed: M Rᵀ (R_d M⁻¹ τ_d + Θ_d − S(σ₃)σ) (errata E11).
    Printed,
}

/// FTUO-ISMC, eq. (39) completed as errata E11 reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct FtuoIsmc {
    inertia: InertiaModel,
    fixed_time: FixedTimeLaw,
    reaching: ReachingLaw,
    observer: Ftuo,
    form: Law39Form,
}

impl FtuoIsmc {
    /// The FTUO-ISMC with the observer `observer`; the inertia is the observer's.
    ///
    /// # Examples
    ///
    /// The law (39) knows M alone. On the desired trajectory at rest, where
    /// C(ν) and D(ν) vanish, it hands over τ_d; moving, it cannot cancel the
    /// damping it does not know, and the gap is what Φ̂ of (37) must learn:
    ///
    /// ```
    /// use asv_fixed_time_core::control::{
    ///     Controller, Desired, FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel,
    ///     Measurement, ObserverGains, ReachingGains, ReachingLaw,
    /// };
    /// use asv_fixed_time_core::vessel::Vessel;
    /// use nalgebra::Vector3;
    ///
    /// let fixed = FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap();
    /// let reaching =
    ///     ReachingLaw::new(ReachingGains { xi_1: 3.0, xi_2: 3.0, alpha: 0.5, beta: 2.0 }).unwrap();
    /// let vessel = Vessel::cybership2();
    /// let observer = Ftuo::new(InertiaModel::of(&vessel), ObserverGains::section_5_3()).unwrap();
    /// let law = FtuoIsmc::new(fixed, reaching, observer);
    /// let tau_d = Vector3::new(5.0, 1.0, 0.2);
    /// let tau_on_trajectory = |nu: Vector3<f64>| {
    ///     let eta = Vector3::new(1.0, 2.0, 0.8);
    ///     let yd = Desired::of_model(&vessel, eta, nu, tau_d);
    ///     let y = Measurement { eta, nu };
    ///     law.output(0.0, &law.initial_state(&y, &yd), &y, &yd)
    /// };
    /// assert!((tau_on_trajectory(Vector3::zeros()) - tau_d).amax() < 1e-12);
    /// let moving = tau_on_trajectory(Vector3::new(0.3, -0.1, 0.05));
    /// assert!((moving - tau_d).amax() > 1e-2);
    /// ```
    pub fn new(fixed_time: FixedTimeLaw, reaching: ReachingLaw, observer: Ftuo) -> Self {
        Self {
            inertia: observer.inertia,
            fixed_time,
            reaching,
            observer,
            form: Law39Form::Completed,
        }
    }

    /// The same law in another form of (39).
    pub fn with_form(mut self, form: Law39Form) -> Self {
        self.form = form;
        self
    }

    /// The observer.
    pub fn observer(&self) -> &Ftuo {
        &self.observer
    }

    fn bracket<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
        phi_hat: &Vector3<T>,
    ) -> (TrackingErrors<T>, Vector3<T>) {
        let (e, _, b) = self.terms(y, yd, z, phi_hat);
        (e, b)
    }

    /// The errors (20), u_n (23) and the bracket of (39): what one evaluation
    /// computes, kept for the state derivative.
    fn terms<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
        phi_hat: &Vector3<T>,
    ) -> (TrackingErrors<T>, Vector3<T>, Vector3<T>) {
        let e = TrackingErrors::new(y, yd);
        let m_inv = self.inertia.mass_matrix_inverse_in::<T>();
        let theta_d = yd.theta();
        let known = e.rotation_d * (m_inv * yd.thrust()) + theta_d - skew_product(&e.sigma);
        let u_n = self.fixed_time.output(&e.eta_e, &e.sigma_e);
        let b = match self.form {
            Law39Form::Printed => known,
            Law39Form::Completed => {
                let s = sliding_surface(&e.sigma_e, z);
                known - phi_hat - u_n - self.reaching.term(&s)
            }
        };
        (e, u_n, b)
    }

    /// τ of eq. (39) (completed unless [`Law39Form::Printed`] was chosen).
    pub fn thrust<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
        phi_hat: &Vector3<T>,
    ) -> Vector3<T> {
        let (e, b) = self.bracket(y, yd, z, phi_hat);
        thrust_from_bracket(&self.inertia.mass_matrix_in(), &e.rotation, &b)
    }

    /// Explicit ∂τ/∂(η_e, σ_e) of the completed (39), z and Φ̂ fixed:
    /// ∂b/∂η_e = −∂u_n/∂η_e, ∂b/∂σ_e = −∂(S(σ₃)σ)/∂σ − ∂u_n/∂σ_e − ∂(ξ₁⌈s⌋^α + ξ₂⌈s⌋^β)/∂s.
    pub fn thrust_jacobian(
        &self,
        y: &Measurement,
        yd: &Desired,
        z: &Vector3<f64>,
        phi_hat: &Vector3<f64>,
    ) -> Matrix3x6<f64> {
        let (e, b) = self.bracket(y, yd, z, phi_hat);
        let s = sliding_surface(&e.sigma_e, z);
        let (un_eta, un_sigma) = self.fixed_time.jacobian(&e.eta_e, &e.sigma_e);
        let d_sigma = -skew_product_jacobian(&e.sigma) - un_sigma - self.reaching.term_jacobian(&s);
        thrust_jacobian(&self.inertia.mass, &e.rotation, &b, &(-un_eta), &d_sigma)
    }
}

impl<T: RealField + Copy> Controller<T> for FtuoIsmc {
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
        _t: T,
        xc: &ObserverLawState<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        tau: &Vector3<T>,
    ) -> ObserverLawState<T> {
        let e = TrackingErrors::new(y, yd);
        let (observer, estimate) = self
            .observer
            .derivative(y, yd, tau, &xc.observer, &xc.estimate);
        ObserverLawState {
            z: self.fixed_time.output(&e.eta_e, &e.sigma_e),
            observer,
            estimate,
        }
    }
    /// τ of (39) through `limit` (the actuator, or the identity) and the
    /// state derivative (ż = u_n, the observer (37) driven by that τ), from
    /// one evaluation of the errors and u_n: the simulator's fast path,
    /// equal to [`Controller::output`] then [`Controller::derivative`].
    fn evaluate(
        &self,
        _t: T,
        xc: &ObserverLawState<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        limit: &mut dyn FnMut(Vector3<T>) -> Vector3<T>,
    ) -> (Vector3<T>, ObserverLawState<T>) {
        let (e, u_n, b) = self.terms(y, yd, &xc.z, &xc.estimate);
        let tau = limit(thrust_from_bracket(
            &self.inertia.mass_matrix_in(),
            &e.rotation,
            &b,
        ));
        let (observer, estimate) =
            self.observer
                .derivative_from(&e, yd, &tau, &xc.observer, &xc.estimate);
        (
            tau,
            ObserverLawState {
                z: u_n,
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

impl Analysis for FtuoIsmc {
    fn name(&self) -> &'static str {
        match self.observer.core.law() {
            ObserverLaw::Paper(_) => "ftuo-ismc",
            ObserverLaw::Uniform(_) => "ftuo-ismc-uniform",
        }
    }
    fn estimate_kind(&self) -> Option<EstimateKind> {
        Some(EstimateKind::LumpedDisturbance)
    }
    fn reaching_law(&self) -> &ReachingLaw {
        &self.reaching
    }
    fn fixed_time_law(&self) -> &FixedTimeLaw {
        &self.fixed_time
    }
    fn warnings(&self) -> &[ObserverWarning] {
        self.observer.core.warnings()
    }
    fn observer(&self) -> Option<&SlidingObserver> {
        Some(&self.observer.core)
    }
}
