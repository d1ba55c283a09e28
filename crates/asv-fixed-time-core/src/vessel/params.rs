//! Hydrodynamic parameters of the 3-DOF surface vessel, Section 3 eqs. (10)–(12),
//! with CyberShip II (named in Section 5 with ref. [38]) as default.
//!
//! CyberShip II: R. Skjetne, Ø. N. Smogeli and T. I. Fossen, "A nonlinear ship manoeuvering model: Identification and adaptive control with experiments for a model ship", Modeling, Identification and Control 25(1), 3–27, 2004 (doi:10.4173/mic.2004.1.1).

use serde::{Deserialize, Serialize};

use crate::error::{require_finite, require_positive, ParameterError, Requirement};

/// Rigid-body and hydrodynamic parameters of eqs. (10)–(12), named after the
/// hydrodynamic derivatives they hold (`x_u_dot` is X_u̇, `y_abs_v_v` is
/// Y_|v|v, …). Units: SI (kg, kg m², m, and the matching damping units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
// C layout: the C ABI (bindings/c) passes this struct as it is.
#[repr(C)]
pub struct VesselParams {
    /// Mass m.
    pub m: f64,
    /// Yaw moment of inertia I_z.
    pub i_z: f64,
    /// Longitudinal position of the centre of gravity x_g.
    pub x_g: f64,
    /// Surge added mass X_u̇.
    pub x_u_dot: f64,
    /// Sway added mass Y_v̇.
    pub y_v_dot: f64,
    /// Sway–yaw added mass Y_ṙ.
    pub y_r_dot: f64,
    /// Yaw–sway added mass N_v̇.
    pub n_v_dot: f64,
    /// Yaw added inertia N_ṙ.
    pub n_r_dot: f64,
    /// Linear surge damping X_u.
    pub x_u: f64,
    /// Quadratic surge damping X_|u|u.
    pub x_abs_u_u: f64,
    /// Cubic surge damping X_uuu.
    pub x_uuu: f64,
    /// Linear sway damping Y_v.
    pub y_v: f64,
    /// Quadratic sway damping Y_|v|v.
    pub y_abs_v_v: f64,
    /// Cross sway damping Y_|r|v.
    pub y_abs_r_v: f64,
    /// Linear sway–yaw damping Y_r.
    pub y_r: f64,
    /// Cross sway–yaw damping Y_|v|r.
    pub y_abs_v_r: f64,
    /// Quadratic sway–yaw damping Y_|r|r.
    pub y_abs_r_r: f64,
    /// Linear yaw–sway damping N_v.
    pub n_v: f64,
    /// Quadratic yaw–sway damping N_|v|v.
    pub n_abs_v_v: f64,
    /// Cross yaw–sway damping N_|r|v.
    pub n_abs_r_v: f64,
    /// Linear yaw damping N_r.
    pub n_r: f64,
    /// Cross yaw damping N_|v|r.
    pub n_abs_v_r: f64,
    /// Quadratic yaw damping N_|r|r.
    pub n_abs_r_r: f64,
}

impl VesselParams {
    /// CyberShip II, the 1:70 supply-ship model of ref. \[38\], with the values of
    /// errata R1 (the paper itself does not list them).
    pub const fn cybership2() -> Self {
        Self {
            m: 23.8,
            i_z: 1.76,
            x_g: 0.046,
            x_u_dot: -2.0,
            y_v_dot: -10.0,
            y_r_dot: 0.0,
            n_v_dot: 0.0,
            n_r_dot: -1.0,
            x_u: -0.72253,
            x_abs_u_u: -1.32742,
            x_uuu: -5.86643,
            y_v: -0.88965,
            y_abs_v_v: -36.47287,
            y_abs_r_v: -0.805,
            y_r: -7.250,
            y_abs_v_r: -0.845,
            y_abs_r_r: -3.450,
            n_v: 0.03130,
            n_abs_v_v: 3.95645,
            n_abs_r_v: 0.130,
            n_r: -1.900,
            n_abs_v_r: 0.080,
            n_abs_r_r: -0.750,
        }
    }

    /// Every field with its name, in declaration order.
    pub fn fields(&self) -> [(&'static str, f64); 23] {
        let mut copy = *self;
        copy.fields_mut().map(|(name, value)| (name, *value))
    }

    /// Every field with its name, in declaration order, to be set: the one
    /// list of the names, which [`fields`](Self::fields) reads too.
    pub fn fields_mut(&mut self) -> [(&'static str, &mut f64); 23] {
        [
            ("m", &mut self.m),
            ("i_z", &mut self.i_z),
            ("x_g", &mut self.x_g),
            ("x_u_dot", &mut self.x_u_dot),
            ("y_v_dot", &mut self.y_v_dot),
            ("y_r_dot", &mut self.y_r_dot),
            ("n_v_dot", &mut self.n_v_dot),
            ("n_r_dot", &mut self.n_r_dot),
            ("x_u", &mut self.x_u),
            ("x_abs_u_u", &mut self.x_abs_u_u),
            ("x_uuu", &mut self.x_uuu),
            ("y_v", &mut self.y_v),
            ("y_abs_v_v", &mut self.y_abs_v_v),
            ("y_abs_r_v", &mut self.y_abs_r_v),
            ("y_r", &mut self.y_r),
            ("y_abs_v_r", &mut self.y_abs_v_r),
            ("y_abs_r_r", &mut self.y_abs_r_r),
            ("n_v", &mut self.n_v),
            ("n_abs_v_v", &mut self.n_abs_v_v),
            ("n_abs_r_v", &mut self.n_abs_r_v),
            ("n_r", &mut self.n_r),
            ("n_abs_v_r", &mut self.n_abs_v_r),
            ("n_abs_r_r", &mut self.n_abs_r_r),
        ]
    }

    /// Checks the domain of eq. (10): every value finite, m > 0, I_z > 0, and
    /// M = Mᵀ > 0. A failure names the field to change.
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming the field: a non-finite value, `m` or `i_z`
    /// not positive, `n_v_dot` ≠ `y_r_dot`, or a leading minor of M that is
    /// not positive (named `x_u_dot`, `y_v_dot` or `n_r_dot`).
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, value) in self.fields() {
            require_finite(name, value)?;
        }
        require_positive("m", self.m)?;
        require_positive("i_z", self.i_z)?;
        // Symmetry of (10) needs m x_g − Y_ṙ = m x_g − N_v̇, i.e. Y_ṙ = N_v̇
        // (errata E2: the paper's "Y_i = N_i").
        if self.y_r_dot != self.n_v_dot {
            return Err(ParameterError::new(
                "n_v_dot",
                self.n_v_dot,
                Requirement::Derived {
                    rule: "M of eq. (10) is symmetric only if n_v_dot = y_r_dot, here y_r_dot =",
                    number: self.y_r_dot,
                },
            ));
        }
        // Sylvester's criterion on the leading minors of (10).
        let m11 = self.m - self.x_u_dot;
        if m11 <= 0.0 {
            return Err(ParameterError::new(
                "x_u_dot",
                self.x_u_dot,
                Requirement::Derived {
                    rule: "M of eq. (10) is not positive definite: m - x_u_dot <= 0, here",
                    number: m11,
                },
            ));
        }
        let m22 = self.m - self.y_v_dot;
        if m22 <= 0.0 {
            return Err(ParameterError::new(
                "y_v_dot",
                self.y_v_dot,
                Requirement::Derived {
                    rule: "M of eq. (10) is not positive definite: m - y_v_dot <= 0, here",
                    number: m22,
                },
            ));
        }
        let m23 = self.m * self.x_g - self.y_r_dot;
        let m33 = self.i_z - self.n_r_dot;
        let minor = m22 * m33 - m23 * m23;
        if minor <= 0.0 {
            return Err(ParameterError::new(
                "n_r_dot",
                self.n_r_dot,
                Requirement::Derived {
                    rule: "M of eq. (10) is not positive definite: (m - y_v_dot)(i_z - n_r_dot) - (m x_g - y_r_dot)^2 <= 0, here",
                    number: minor,
                },
            ));
        }
        Ok(())
    }
}

impl Default for VesselParams {
    fn default() -> Self {
        Self::cybership2()
    }
}
