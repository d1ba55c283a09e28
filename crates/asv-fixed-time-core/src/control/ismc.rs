//! The integral sliding-mode controller of eq. (24) (Theorem 1), which knows
//! the full model (M, C, D) through Θ_e of eq. (21).

use nalgebra::{Matrix3, Matrix3x6, RealField, Vector3};

use super::{
    sliding_surface, thrust_from_bracket, thrust_jacobian, Analysis, Controller, Desired,
    FixedTimeLaw, Measurement, ReachingLaw, TrackingErrors,
};
use crate::transform::{theta_jacobian, theta_rotated};
use crate::vessel::Vessel;

/// The terms of one evaluation of (24).
#[derive(Debug, Clone, Copy)]
pub(crate) struct IsmcTerms<T: RealField + Copy> {
    /// η_e, σ_e, R(φ), R(φ_d) of (20).
    pub errors: TrackingErrors<T>,
    /// Θ_e of (21).
    pub theta_error: Vector3<T>,
    /// u_n of (23).
    pub u_n: Vector3<T>,
    /// The bracket b of (24).
    pub bracket: Vector3<T>,
}

/// ISMC, eq. (24): τ = M Rᵀ (R_d M⁻¹ τ_d − Θ_e − u_n − ξ₁⌈s⌋^α − ξ₂⌈s⌋^β).
#[derive(Debug, Clone, PartialEq)]
pub struct Ismc {
    model: Vessel,
    fixed_time: FixedTimeLaw,
    reaching: ReachingLaw,
}

impl Ismc {
    /// An ISMC for the vessel model `model` (the plant as the controller knows it).
    ///
    /// # Examples
    ///
    /// On the desired trajectory itself (no error, z(0) = 0 so s = 0) the
    /// law (24) cancels the dynamics it knows and hands over the reference's
    /// own thrust τ_d, to rounding:
    ///
    /// ```
    /// use asv_fixed_time_core::control::{
    ///     Controller, FixedTimeGains, FixedTimeLaw, Measurement, ReachingGains, ReachingLaw,
    /// };
    /// use asv_fixed_time_core::control::{Desired, Ismc};
    /// use asv_fixed_time_core::vessel::Vessel;
    /// use nalgebra::Vector3;
    ///
    /// let fixed = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    /// let reaching =
    ///     ReachingLaw::new(ReachingGains { xi_1: 3.0, xi_2: 3.0, alpha: 0.5, beta: 2.0 }).unwrap();
    /// let vessel = Vessel::cybership2();
    /// let law = Ismc::new(vessel.clone(), fixed, reaching);
    /// let (eta, nu) = (Vector3::new(1.0, 2.0, 0.8), Vector3::new(0.3, -0.1, 0.05));
    /// let tau_d = Vector3::new(5.0, 1.0, 0.2);
    /// let yd = Desired::of_model(&vessel, eta, nu, tau_d);
    /// let y = Measurement { eta, nu };
    /// let tau = law.output(0.0, &law.initial_state(&y, &yd), &y, &yd);
    /// assert!((tau - tau_d).amax() < 1e-12);
    /// ```
    pub fn new(model: Vessel, fixed_time: FixedTimeLaw, reaching: ReachingLaw) -> Self {
        Self {
            model,
            fixed_time,
            reaching,
        }
    }

    /// The model the law uses.
    pub fn model(&self) -> &Vessel {
        &self.model
    }

    /// Θ_e = Θ(η, σ) − Θ_d(η_d, σ_d), eq. (21): Θ with the law's model, Θ_d
    /// as the desired trajectory (19) hands it over, Θ(η, σ) at the φ and σ
    /// of the errors `e` (their R(φ) is reused).
    pub fn theta_error<T: RealField + Copy>(
        &self,
        yd: &Desired<T>,
        e: &TrackingErrors<T>,
    ) -> Vector3<T> {
        theta_rotated(&self.model, &e.rotation, &e.sigma) - yd.theta()
    }

    /// What one evaluation of (24) computes, kept for the state derivative
    /// and the observers: the errors (20), Θ_e (21), u_n (23) and the bracket.
    pub(crate) fn terms<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
    ) -> IsmcTerms<T> {
        let e = TrackingErrors::new(y, yd);
        let s = sliding_surface(&e.sigma_e, z);
        let m_inv = self.model.mass_matrix_inverse_as::<T>();
        let theta_error = self.theta_error(yd, &e);
        let u_n = self.fixed_time.output(&e.eta_e, &e.sigma_e);
        let bracket =
            e.rotation_d * (m_inv * yd.thrust()) - theta_error - u_n - self.reaching.term(&s);
        IsmcTerms {
            errors: e,
            theta_error,
            u_n,
            bracket,
        }
    }

    /// The bracket b of (24) and the tracking errors it was computed from.
    pub fn bracket<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
    ) -> (TrackingErrors<T>, Vector3<T>) {
        let k = self.terms(y, yd, z);
        (k.errors, k.bracket)
    }

    /// τ of eq. (24).
    pub fn thrust<T: RealField + Copy>(
        &self,
        y: &Measurement<T>,
        yd: &Desired<T>,
        z: &Vector3<T>,
    ) -> Vector3<T> {
        let (e, b) = self.bracket(y, yd, z);
        thrust_from_bracket(&self.model.mass_matrix_in(), &e.rotation, &b)
    }

    /// Explicit ∂b/∂(η_e, σ_e) of the bracket of (24), desired state fixed:
    /// ∂b/∂η_e = −∂Θ/∂φ e₃ᵀ − ∂u_n/∂η_e, ∂b/∂σ_e = −∂Θ/∂σ − ∂u_n/∂σ_e − ∂(ξ₁⌈s⌋^α + ξ₂⌈s⌋^β)/∂s.
    pub(crate) fn bracket_jacobian(
        &self,
        y: &Measurement,
        e: &TrackingErrors,
        z: &Vector3<f64>,
    ) -> (Matrix3<f64>, Matrix3<f64>) {
        let s = sliding_surface(&e.sigma_e, z);
        let th = theta_jacobian(&self.model, y.eta[2], &e.sigma);
        let (un_eta, un_sigma) = self.fixed_time.jacobian(&e.eta_e, &e.sigma_e);
        let mut d_eta = -un_eta;
        for i in 0..3 {
            d_eta[(i, 2)] -= th[(i, 0)];
        }
        let d_sigma =
            -th.fixed_view::<3, 3>(0, 1).into_owned() - un_sigma - self.reaching.term_jacobian(&s);
        (d_eta, d_sigma)
    }

    /// Explicit ∂τ/∂(η_e, σ_e) of (24) with the desired state and z fixed.
    pub fn thrust_jacobian(
        &self,
        y: &Measurement,
        yd: &Desired,
        z: &Vector3<f64>,
    ) -> Matrix3x6<f64> {
        let (e, b) = self.bracket(y, yd, z);
        let (d_eta, d_sigma) = self.bracket_jacobian(y, &e, z);
        thrust_jacobian(&self.model.mass_matrix(), &e.rotation, &b, &d_eta, &d_sigma)
    }
}

/// The ISMC's state is z of (22) alone.
impl<T: RealField + Copy> Controller<T> for Ismc {
    type State = Vector3<T>;
    fn initial_state(&self, _y: &Measurement<T>, _yd: &Desired<T>) -> Vector3<T> {
        Vector3::zeros()
    }
    fn output(&self, _t: T, z: &Vector3<T>, y: &Measurement<T>, yd: &Desired<T>) -> Vector3<T> {
        self.thrust(y, yd, z)
    }
    fn derivative(
        &self,
        _t: T,
        _z: &Vector3<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        _tau: &Vector3<T>,
    ) -> Vector3<T> {
        let e = TrackingErrors::new(y, yd);
        self.fixed_time.output(&e.eta_e, &e.sigma_e)
    }
    /// τ of (24) through `limit` (the actuator, or the identity) and ż = u_n
    /// of (22)–(23), from one evaluation of the shared terms: the simulator's
    /// fast path, equal to [`Controller::output`] then
    /// [`Controller::derivative`] (test `law_domain::fused_evaluation_*`).
    fn evaluate(
        &self,
        _t: T,
        z: &Vector3<T>,
        y: &Measurement<T>,
        yd: &Desired<T>,
        limit: &mut dyn FnMut(Vector3<T>) -> Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        let k = self.terms(y, yd, z);
        let tau = limit(thrust_from_bracket(
            &self.model.mass_matrix_in(),
            &k.errors.rotation,
            &k.bracket,
        ));
        (tau, k.u_n)
    }
    /// ż = 0: the whole state is z of (22).
    fn suspend_integral(&self, _dx: Vector3<T>) -> Vector3<T> {
        Vector3::zeros()
    }
}

impl Analysis for Ismc {
    fn name(&self) -> &'static str {
        "ismc"
    }
    fn reaching_law(&self) -> &ReachingLaw {
        &self.reaching
    }
    fn fixed_time_law(&self) -> &FixedTimeLaw {
        &self.fixed_time
    }
}
