//! The laws' states x_c: [`ObserverLawState`] of the observer laws (z of
//! (22), χ of (29) or e of (37), d̂ or Φ̂), the state of a static law
//! ([`Stateless`]), and what the sampled controller needs of any state to
//! integrate it ([`IntegrableState`]). The simulator's packed form of every
//! law's state is a type of its own, `PackedState`.

use core::ops::{Add, Mul};

use nalgebra::{RealField, Vector3};

use crate::error::Field;

/// The state x_c of the observer laws: the surface integral z of (22), and
/// the observer's auxiliary state (χ of (29) or e of (37)) and estimate (d̂ or
/// Φ̂), as FTDO-ISMC (31) and FTUO-ISMC (39) carry it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverLawState<T: RealField + Copy = f64> {
    /// z = ∫u_n dt of (22), z(0) = 0.
    pub z: Vector3<T>,
    /// χ of (29) or e of (37).
    pub observer: Vector3<T>,
    /// d̂ of (29) or Φ̂ of (37).
    pub estimate: Vector3<T>,
}

impl<T: RealField + Copy> Default for ObserverLawState<T> {
    /// All zero.
    fn default() -> Self {
        Self {
            z: Vector3::zeros(),
            observer: Vector3::zeros(),
            estimate: Vector3::zeros(),
        }
    }
}

impl<T: RealField + Copy> ObserverLawState<T> {
    /// Number of scalars in the state.
    pub const DIM: usize = 9;

    /// The state as 9 numbers (z, observer, estimate).
    pub fn to_array(&self) -> [T; 9] {
        let (z, o, e) = (&self.z, &self.observer, &self.estimate);
        [z[0], z[1], z[2], o[0], o[1], o[2], e[0], e[1], e[2]]
    }

    /// The same state in the scalar `U` (f32 ↔ f64), entry by entry.
    pub fn cast<U>(&self) -> ObserverLawState<U>
    where
        U: RealField + Copy + simba::scalar::SupersetOf<T>,
    {
        ObserverLawState {
            z: self.z.cast::<U>(),
            observer: self.observer.cast::<U>(),
            estimate: self.estimate.cast::<U>(),
        }
    }

    /// The same rate with ż of (22) zero: what anti-windup integrates
    /// (`Controller::suspend_integral` of the observer laws).
    pub fn without_surface_integral(self) -> Self {
        Self {
            z: Vector3::zeros(),
            ..self
        }
    }

    /// The inverse of [`Self::to_array`].
    pub fn from_array(a: &[T; 9]) -> Self {
        Self {
            z: Vector3::new(a[0], a[1], a[2]),
            observer: Vector3::new(a[3], a[4], a[5]),
            estimate: Vector3::new(a[6], a[7], a[8]),
        }
    }
}

impl<T: RealField + Copy> Add for ObserverLawState<T> {
    type Output = Self;
    /// Entry by entry, as the 9-vector of [`Self::to_array`] would add.
    fn add(self, other: Self) -> Self {
        Self {
            z: self.z + other.z,
            observer: self.observer + other.observer,
            estimate: self.estimate + other.estimate,
        }
    }
}

impl<T: RealField + Copy> Mul<T> for ObserverLawState<T> {
    type Output = Self;
    /// Every entry times `k`.
    fn mul(self, k: T) -> Self {
        Self {
            z: self.z * k,
            observer: self.observer * k,
            estimate: self.estimate * k,
        }
    }
}

/// What the sampled controller needs of a law's state x_c to advance it by
/// RK4: a vector space over `T` (RK4 adds states and scales them), whose
/// entries it can check finite and name.
pub trait IntegrableState<T>: Copy + Add<Output = Self> + Mul<T, Output = Self> {
    /// The first entry that is not finite, as its field (`z[1]`,
    /// `observer[0]` …) and value, or `None`.
    fn first_non_finite(&self) -> Option<(Field, T)>;
}

fn first_non_finite_of<T: RealField + Copy>(
    name: &'static str,
    v: &Vector3<T>,
) -> Option<(Field, T)> {
    (0..3)
        .find(|&i| !v[i].is_finite())
        .map(|i| (Field::at(name, i), v[i]))
}

impl<T: RealField + Copy> IntegrableState<T> for Vector3<T> {
    /// Named `z[i]`: the state of the ISMC (24) is z of (22).
    fn first_non_finite(&self) -> Option<(Field, T)> {
        first_non_finite_of("z", self)
    }
}

impl<T: RealField + Copy> IntegrableState<T> for ObserverLawState<T> {
    fn first_non_finite(&self) -> Option<(Field, T)> {
        first_non_finite_of("z", &self.z)
            .or_else(|| first_non_finite_of("observer", &self.observer))
            .or_else(|| first_non_finite_of("estimate", &self.estimate))
    }
}

/// The state of a law that has none (a static law such as a PD law).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stateless;

impl Add for Stateless {
    type Output = Self;
    fn add(self, _: Self) -> Self {
        Stateless
    }
}

impl<T> Mul<T> for Stateless {
    type Output = Self;
    fn mul(self, _: T) -> Self {
        Stateless
    }
}

impl<T> IntegrableState<T> for Stateless {
    fn first_non_finite(&self) -> Option<(Field, T)> {
        None
    }
}
