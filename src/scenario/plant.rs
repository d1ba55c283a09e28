//! The plant beside the model (`[plant]`): the model's parameters scaled
//! and set one by one, the model error of the paper's title.

use serde::{Deserialize, Serialize};

use crate::error::ParameterError;
use crate::vessel::VesselParams;

/// Single vessel parameters set on the plant (`[plant.set]`), after scaling:
/// any field of [`VesselParams`], by the name [`VesselParams::fields`] gives
/// it. In a file it is a table of those names; another key is refused with
/// its line and the list of names.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VesselOverrides {
    /// The value set on each field, in the order of [`VesselParams::fields`].
    values: [Option<f64>; 23],
}

/// The field names of [`VesselParams`], in the order of its `fields()`.
fn field_names() -> &'static [&'static str; 23] {
    // Static: serde's unknown-field error lists them by a `'static` slice.
    static NAMES: std::sync::OnceLock<[&'static str; 23]> = std::sync::OnceLock::new();
    NAMES.get_or_init(|| VesselParams::cybership2().fields().map(|(name, _)| name))
}

impl VesselOverrides {
    /// Sets the field `name` of the plant to `value`; `None` if `name` is no
    /// field of [`VesselParams`].
    pub fn with(mut self, name: &str, value: f64) -> Option<Self> {
        let i = field_names().iter().position(|n| *n == name)?;
        self.values[i] = Some(value);
        Some(self)
    }

    /// The value this sets the field `name` to, if it sets it.
    pub fn get(&self, name: &str) -> Option<f64> {
        let i = field_names().iter().position(|n| *n == name)?;
        self.values[i]
    }

    /// Sets the fields this names on `p`.
    pub(super) fn apply(&self, p: &mut VesselParams) {
        for ((_, field), value) in p.fields_mut().into_iter().zip(self.values) {
            if let Some(v) = value {
                *field = v;
            }
        }
    }
}

impl Serialize for VesselOverrides {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let set = field_names().iter().zip(self.values);
        let mut map = serializer.serialize_map(None)?;
        for (name, value) in set {
            if let Some(v) = value {
                map.serialize_entry(name, &v)?;
            }
        }
        map.end()
    }
}

/// A key of `[plant.set]`: its field's index, or the error naming it,
/// raised while the key is read so that the parser gives the key's line.
struct FieldKey;

impl<'de> serde::de::DeserializeSeed<'de> for FieldKey {
    type Value = usize;
    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<usize, D::Error> {
        let key = String::deserialize(deserializer)?;
        let names = field_names();
        names
            .iter()
            .position(|n| *n == key)
            .ok_or_else(|| serde::de::Error::unknown_field(&key, names))
    }
}

impl<'de> Deserialize<'de> for VesselOverrides {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Fields;
        impl<'de> serde::de::Visitor<'de> for Fields {
            type Value = VesselOverrides;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of vessel parameters")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<VesselOverrides, A::Error> {
                let mut set = VesselOverrides::default();
                while let Some(i) = map.next_key_seed(FieldKey)? {
                    if set.values[i].is_some() {
                        return Err(serde::de::Error::duplicate_field(field_names()[i]));
                    }
                    set.values[i] = Some(map.next_value()?);
                }
                Ok(set)
            }
        }
        deserializer.deserialize_map(Fields)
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
    ///
    /// # Errors
    ///
    /// [`ParameterError`] naming `inertia_scale` or `damping_scale` if not finite
    /// and positive; else as [`VesselParams::validate`] on the result, in table
    /// `plant.set` for a field `set` gives.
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
            if self.set.get(e.field.name).is_some() {
                e.in_table("plant.set")
            } else {
                e
            }
        })?;
        Ok(p)
    }
}
