//! The closed-loop state of the plant (6)–(7), the reference model (13)–(14)
//! and the controller, typed: η, ν, η_d, ν_d and x_c (z of (22), then the
//! observer's state and estimate of (29) or (37)). The one place its layout
//! is written; the integrators see the flat vector through
//! [`ClosedLoopState::vector`] and [`ClosedLoopState::from_vector`].

use core::ops::{Add, Mul, Sub};

use nalgebra::{SVector, Vector3};

use crate::control::{Measurement, PackedState};

/// Dimension of the closed-loop state: η, ν, η_d, ν_d (3 each) and x_c (9).
pub const STATE_DIM: usize = 12 + PackedState::DIM;

/// The parts of the state in their order, as an error message names them.
const PARTS: [&str; 7] = ["eta", "nu", "eta_d", "nu_d", "z", "observer", "estimate"];

/// Where each part starts.
const ETA: usize = 0;
const NU: usize = 3;
const ETA_D: usize = 6;
const NU_D: usize = 9;
const CONTROLLER: usize = 12;

/// The closed-loop state [η, ν, η_d, ν_d, x_c].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopState(SVector<f64, STATE_DIM>);

impl ClosedLoopState {
    /// The state of the plant `plant` (its true η, ν), the desired state
    /// η_d, ν_d and the controller's state `controller`.
    pub fn new(
        plant: &Measurement,
        eta_d: &Vector3<f64>,
        nu_d: &Vector3<f64>,
        controller: &PackedState,
    ) -> Self {
        let mut x = SVector::<f64, STATE_DIM>::zeros();
        x.fixed_rows_mut::<3>(ETA).copy_from(&plant.eta);
        x.fixed_rows_mut::<3>(NU).copy_from(&plant.nu);
        x.fixed_rows_mut::<3>(ETA_D).copy_from(eta_d);
        x.fixed_rows_mut::<3>(NU_D).copy_from(nu_d);
        x.fixed_rows_mut::<{ PackedState::DIM }>(CONTROLLER)
            .copy_from_slice(&controller.to_array());
        Self(x)
    }

    /// The state whose flat vector is `v` (an integrator's result).
    pub fn from_vector(v: SVector<f64, STATE_DIM>) -> Self {
        Self(v)
    }

    /// The flat vector, in the order [η, ν, η_d, ν_d, z, observer, estimate].
    pub fn vector(&self) -> &SVector<f64, STATE_DIM> {
        &self.0
    }

    /// The flat vector as an array.
    pub fn to_array(&self) -> [f64; STATE_DIM] {
        self.0.into()
    }

    fn part(&self, start: usize) -> Vector3<f64> {
        self.0.fixed_rows::<3>(start).into_owned()
    }

    /// η of the plant (true, not measured).
    pub fn eta(&self) -> Vector3<f64> {
        self.part(ETA)
    }

    /// ν of the plant (true, not measured).
    pub fn nu(&self) -> Vector3<f64> {
        self.part(NU)
    }

    /// The plant's true η and ν.
    pub fn plant(&self) -> Measurement {
        Measurement {
            eta: self.eta(),
            nu: self.nu(),
        }
    }

    /// η_d of the reference model.
    pub fn eta_d(&self) -> Vector3<f64> {
        self.part(ETA_D)
    }

    /// ν_d of the reference model.
    pub fn nu_d(&self) -> Vector3<f64> {
        self.part(NU_D)
    }

    /// x_c, the controller's state.
    pub fn controller(&self) -> PackedState {
        let mut slots = [0.0; PackedState::DIM];
        slots.copy_from_slice(
            self.0
                .fixed_rows::<{ PackedState::DIM }>(CONTROLLER)
                .as_slice(),
        );
        PackedState::from_array(&slots)
    }

    /// The state with x_c replaced by `controller`.
    pub fn with_controller(mut self, controller: &PackedState) -> Self {
        self.0
            .fixed_rows_mut::<{ PackedState::DIM }>(CONTROLLER)
            .copy_from_slice(&controller.to_array());
        self
    }
}

impl Add for ClosedLoopState {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self(self.0 + other.0)
    }
}

impl Sub for ClosedLoopState {
    type Output = Self;
    fn sub(self, other: Self) -> Self {
        Self(self.0 - other.0)
    }
}

impl Mul<f64> for ClosedLoopState {
    type Output = Self;
    fn mul(self, h: f64) -> Self {
        Self(self.0 * h)
    }
}

/// The parts of a flat closed-loop state, named, for an error message.
pub(super) fn describe_state(x: &[f64; STATE_DIM]) -> String {
    PARTS
        .iter()
        .enumerate()
        .map(|(k, n)| {
            format!(
                "{n} = [{:.6e}, {:.6e}, {:.6e}]",
                x[3 * k],
                x[3 * k + 1],
                x[3 * k + 2]
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}
