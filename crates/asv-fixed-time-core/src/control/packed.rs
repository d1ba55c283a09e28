//! The simulator's packed form of a law's state: nine numbers in three
//! slots, whatever the law ([`PackedState`]), and the map from a law's own
//! state into it and back ([`Pack`]).
//!
//! The closed loop integrates every law in one state vector, so a law
//! chosen at run time must hand its x_c over in one shape. The slots follow
//! the observer laws' x_c: z of (22), the observer's auxiliary state (χ of
//! (29) or e of (37)) and its estimate (d̂ or Φ̂); a law without an observer
//! leaves the last two zero. Only the packing knows this layout; a law sees
//! its own state.

use core::ops::{Add, Mul};

use nalgebra::Vector3;

use super::state::{IntegrableState, ObserverLawState};
use crate::error::Field;

/// A law's state x_c as the simulator carries it: z of (22), then the
/// observer's auxiliary state and its estimate, zero for a law without one.
/// It holds the three slots in an [`ObserverLawState`], whose arithmetic
/// (entry by entry, as RK4 adds and scales) and checks it shares; a law sees
/// the slots only through [`Pack`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PackedState(ObserverLawState);

/// The packed state is the simulator's, not part of the C ABI (whose state
/// array is `AsvControllerState_DIM` long), so cbindgen leaves it out:
///
/// cbindgen:ignore
impl PackedState {
    /// Number of scalars in the packed state.
    pub const DIM: usize = 9;

    /// z = ∫u_n dt of (22): every law of Section 4 has it, so s = σ_e + z.
    pub fn z(&self) -> Vector3<f64> {
        self.0.z
    }

    /// χ of (29) or e of (37); zero for a law without an observer.
    pub fn observer(&self) -> Vector3<f64> {
        self.0.observer
    }

    /// d̂ of (29) or Φ̂ of (37); zero for a law without an observer.
    pub fn estimate(&self) -> Vector3<f64> {
        self.0.estimate
    }

    /// The nine numbers (z, observer, estimate).
    pub fn to_array(&self) -> [f64; 9] {
        self.0.to_array()
    }

    /// The inverse of [`Self::to_array`].
    pub fn from_array(a: &[f64; 9]) -> Self {
        Self(ObserverLawState::from_array(a))
    }
}

impl Add for PackedState {
    type Output = Self;
    /// Entry by entry.
    fn add(self, other: Self) -> Self {
        Self(self.0 + other.0)
    }
}

impl Mul<f64> for PackedState {
    type Output = Self;
    /// Every entry times `k`.
    fn mul(self, k: f64) -> Self {
        Self(self.0 * k)
    }
}

impl IntegrableState<f64> for PackedState {
    /// Named after the slot: `z[i]`, `observer[i]` or `estimate[i]`.
    fn first_non_finite(&self) -> Option<(Field, f64)> {
        self.0.first_non_finite()
    }
}

/// A law's own state with a packed form: what makes a
/// `Controller<f64>` a `SimulatedController`.
pub trait Pack: Sized {
    /// Into the packed form (unused slots zero).
    fn pack(&self) -> PackedState;
    /// Out of the packed form.
    fn unpack(packed: &PackedState) -> Self;
}

/// The ISMC's z of (22): the first slot.
impl Pack for Vector3<f64> {
    fn pack(&self) -> PackedState {
        PackedState(ObserverLawState {
            z: *self,
            ..ObserverLawState::default()
        })
    }
    fn unpack(packed: &PackedState) -> Self {
        packed.0.z
    }
}

/// The observer laws' x_c: slot for slot.
impl Pack for ObserverLawState {
    fn pack(&self) -> PackedState {
        PackedState(*self)
    }
    fn unpack(packed: &PackedState) -> Self {
        packed.0
    }
}

/// The packed state is its own packing (a law chosen at run time).
impl Pack for PackedState {
    fn pack(&self) -> PackedState {
        *self
    }
    fn unpack(packed: &PackedState) -> Self {
        *packed
    }
}
