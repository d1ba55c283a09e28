//! The plant beside the model (`[plant]`): the model's parameters scaled
//! and set one by one, the model error of the paper's title.

use serde::{Deserialize, Serialize};

use crate::error::ParameterError;
use crate::vessel::VesselParams;

/// Single vessel parameters set on the plant (`[plant.set]`), after scaling.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselOverrides {
    /// Sets `m` of the plant.
    pub m: Option<f64>,
    /// Sets `i_z` of the plant.
    pub i_z: Option<f64>,
    /// Sets `x_g` of the plant.
    pub x_g: Option<f64>,
    /// Sets `x_u_dot` of the plant.
    pub x_u_dot: Option<f64>,
    /// Sets `y_v_dot` of the plant.
    pub y_v_dot: Option<f64>,
    /// Sets `y_r_dot` of the plant.
    pub y_r_dot: Option<f64>,
    /// Sets `n_v_dot` of the plant.
    pub n_v_dot: Option<f64>,
    /// Sets `n_r_dot` of the plant.
    pub n_r_dot: Option<f64>,
    /// Sets `x_u` of the plant.
    pub x_u: Option<f64>,
    /// Sets `x_abs_u_u` of the plant.
    pub x_abs_u_u: Option<f64>,
    /// Sets `x_uuu` of the plant.
    pub x_uuu: Option<f64>,
    /// Sets `y_v` of the plant.
    pub y_v: Option<f64>,
    /// Sets `y_abs_v_v` of the plant.
    pub y_abs_v_v: Option<f64>,
    /// Sets `y_abs_r_v` of the plant.
    pub y_abs_r_v: Option<f64>,
    /// Sets `y_r` of the plant.
    pub y_r: Option<f64>,
    /// Sets `y_abs_v_r` of the plant.
    pub y_abs_v_r: Option<f64>,
    /// Sets `y_abs_r_r` of the plant.
    pub y_abs_r_r: Option<f64>,
    /// Sets `n_v` of the plant.
    pub n_v: Option<f64>,
    /// Sets `n_abs_v_v` of the plant.
    pub n_abs_v_v: Option<f64>,
    /// Sets `n_abs_r_v` of the plant.
    pub n_abs_r_v: Option<f64>,
    /// Sets `n_r` of the plant.
    pub n_r: Option<f64>,
    /// Sets `n_abs_v_r` of the plant.
    pub n_abs_v_r: Option<f64>,
    /// Sets `n_abs_r_r` of the plant.
    pub n_abs_r_r: Option<f64>,
}

impl VesselOverrides {
    /// Whether this sets the field `name`.
    pub(super) fn names(&self, name: &str) -> bool {
        match name {
            "m" => self.m.is_some(),
            "i_z" => self.i_z.is_some(),
            "x_g" => self.x_g.is_some(),
            "x_u_dot" => self.x_u_dot.is_some(),
            "y_v_dot" => self.y_v_dot.is_some(),
            "y_r_dot" => self.y_r_dot.is_some(),
            "n_v_dot" => self.n_v_dot.is_some(),
            "n_r_dot" => self.n_r_dot.is_some(),
            "x_u" => self.x_u.is_some(),
            "x_abs_u_u" => self.x_abs_u_u.is_some(),
            "x_uuu" => self.x_uuu.is_some(),
            "y_v" => self.y_v.is_some(),
            "y_abs_v_v" => self.y_abs_v_v.is_some(),
            "y_abs_r_v" => self.y_abs_r_v.is_some(),
            "y_r" => self.y_r.is_some(),
            "y_abs_v_r" => self.y_abs_v_r.is_some(),
            "y_abs_r_r" => self.y_abs_r_r.is_some(),
            "n_v" => self.n_v.is_some(),
            "n_abs_v_v" => self.n_abs_v_v.is_some(),
            "n_abs_r_v" => self.n_abs_r_v.is_some(),
            "n_r" => self.n_r.is_some(),
            "n_abs_v_r" => self.n_abs_v_r.is_some(),
            "n_abs_r_r" => self.n_abs_r_r.is_some(),
            _ => false,
        }
    }

    pub(super) fn apply(&self, p: &mut VesselParams) {
        if let Some(v) = self.m {
            p.m = v;
        }
        if let Some(v) = self.i_z {
            p.i_z = v;
        }
        if let Some(v) = self.x_g {
            p.x_g = v;
        }
        if let Some(v) = self.x_u_dot {
            p.x_u_dot = v;
        }
        if let Some(v) = self.y_v_dot {
            p.y_v_dot = v;
        }
        if let Some(v) = self.y_r_dot {
            p.y_r_dot = v;
        }
        if let Some(v) = self.n_v_dot {
            p.n_v_dot = v;
        }
        if let Some(v) = self.n_r_dot {
            p.n_r_dot = v;
        }
        if let Some(v) = self.x_u {
            p.x_u = v;
        }
        if let Some(v) = self.x_abs_u_u {
            p.x_abs_u_u = v;
        }
        if let Some(v) = self.x_uuu {
            p.x_uuu = v;
        }
        if let Some(v) = self.y_v {
            p.y_v = v;
        }
        if let Some(v) = self.y_abs_v_v {
            p.y_abs_v_v = v;
        }
        if let Some(v) = self.y_abs_r_v {
            p.y_abs_r_v = v;
        }
        if let Some(v) = self.y_r {
            p.y_r = v;
        }
        if let Some(v) = self.y_abs_v_r {
            p.y_abs_v_r = v;
        }
        if let Some(v) = self.y_abs_r_r {
            p.y_abs_r_r = v;
        }
        if let Some(v) = self.n_v {
            p.n_v = v;
        }
        if let Some(v) = self.n_abs_v_v {
            p.n_abs_v_v = v;
        }
        if let Some(v) = self.n_abs_r_v {
            p.n_abs_r_v = v;
        }
        if let Some(v) = self.n_r {
            p.n_r = v;
        }
        if let Some(v) = self.n_abs_v_r {
            p.n_abs_v_r = v;
        }
        if let Some(v) = self.n_abs_r_r {
            p.n_abs_r_r = v;
        }
    }
}

pub(super) fn one() -> f64 {
    1.0
}

pub(super) fn is_one(x: &f64) -> bool {
    *x == 1.0
}

/// The plant the simulator integrates, as a deviation from the scenario's
/// nominal model (`[vessel]`, also accepted as `[model]`): the model-error
/// part of the paper's title. By default the plant is the model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Multiplies m, I_z and the added masses X_u̇, Y_v̇, Y_ṙ, N_v̇, N_ṙ (not x_g).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub inertia_scale: f64,
    /// Multiplies every damping coefficient of (12).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub damping_scale: f64,
    /// Single fields, set after the scaling.
    #[serde(default)]
    pub set: VesselOverrides,
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            inertia_scale: 1.0,
            damping_scale: 1.0,
            set: VesselOverrides::default(),
        }
    }
}

impl PlantSpec {
    /// The plant's parameters: `model` scaled, then the single fields set.
    /// Scales must be finite and > 0; the result is validated as a vessel.
    pub fn apply(&self, model: &VesselParams) -> Result<VesselParams, ParameterError> {
        crate::error::require_positive("inertia_scale", self.inertia_scale)?;
        crate::error::require_positive("damping_scale", self.damping_scale)?;
        let mut p = *model;
        p.m *= self.inertia_scale;
        p.i_z *= self.inertia_scale;
        p.x_u_dot *= self.inertia_scale;
        p.y_v_dot *= self.inertia_scale;
        p.y_r_dot *= self.inertia_scale;
        p.n_v_dot *= self.inertia_scale;
        p.n_r_dot *= self.inertia_scale;
        p.x_u *= self.damping_scale;
        p.x_abs_u_u *= self.damping_scale;
        p.x_uuu *= self.damping_scale;
        p.y_v *= self.damping_scale;
        p.y_abs_v_v *= self.damping_scale;
        p.y_abs_r_v *= self.damping_scale;
        p.y_r *= self.damping_scale;
        p.y_abs_v_r *= self.damping_scale;
        p.y_abs_r_r *= self.damping_scale;
        p.n_v *= self.damping_scale;
        p.n_abs_v_v *= self.damping_scale;
        p.n_abs_r_v *= self.damping_scale;
        p.n_r *= self.damping_scale;
        p.n_abs_v_r *= self.damping_scale;
        p.n_abs_r_r *= self.damping_scale;
        self.set.apply(&mut p);
        // A field the file sets in [plant.set] is named there; one that only
        // the scaling moved is named in [plant].
        p.validate().map_err(|e| {
            if self.set.names(e.field.name) {
                e.in_table("plant.set")
            } else {
                e
            }
        })?;
        Ok(p)
    }
}
