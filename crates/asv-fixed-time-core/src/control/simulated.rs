//! The simulator's view of a law: f64, its state packed in a
//! [`PackedState`], object-safe so that a scenario can hold any law chosen
//! at run time. It is derived, never written: every
//! [`Controller<f64>`] + [`Analysis`] whose state has a [`Pack`] is one.

use nalgebra::Vector3;

use super::{Analysis, Controller, Desired, Measurement, Pack, PackedState};

/// A law as the simulator holds it (`Box<dyn SimulatedController>`): the
/// [`Controller<f64>`] methods on the packed state, and [`Analysis`]. Sync:
/// a law is its parameters, so one closed loop can be shared by the threads
/// of a sweep. Implemented for every law by the blanket impl below.
pub trait SimulatedController: Analysis + Sync {
    /// [`Controller::initial_state`], packed.
    fn initial_packed(&self, y: &Measurement, yd: &Desired) -> PackedState;
    /// [`Controller::output`] on the packed state.
    fn output_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
    ) -> Vector3<f64>;
    /// [`Controller::derivative`], packed.
    fn derivative_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> PackedState;
    /// [`Controller::evaluate`], packed.
    fn evaluate_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
        limit: &mut dyn FnMut(Vector3<f64>) -> Vector3<f64>,
    ) -> (Vector3<f64>, PackedState);
    /// [`Controller::suspend_integral`], packed.
    fn suspend_integral_packed(&self, dx: PackedState) -> PackedState;
}

impl<L> SimulatedController for L
where
    L: Controller<f64> + Analysis + Sync,
    L::State: Pack,
{
    fn initial_packed(&self, y: &Measurement, yd: &Desired) -> PackedState {
        self.initial_state(y, yd).pack()
    }
    fn output_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
    ) -> Vector3<f64> {
        self.output(t, &L::State::unpack(xc), y, yd)
    }
    fn derivative_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> PackedState {
        self.derivative(t, &L::State::unpack(xc), y, yd, tau).pack()
    }
    fn evaluate_packed(
        &self,
        t: f64,
        xc: &PackedState,
        y: &Measurement,
        yd: &Desired,
        limit: &mut dyn FnMut(Vector3<f64>) -> Vector3<f64>,
    ) -> (Vector3<f64>, PackedState) {
        let (tau, dx) = self.evaluate(t, &L::State::unpack(xc), y, yd, limit);
        (tau, dx.pack())
    }
    fn suspend_integral_packed(&self, dx: PackedState) -> PackedState {
        self.suspend_integral(L::State::unpack(&dx)).pack()
    }
}

/// A law chosen at run time is a [`Controller<f64>`] on its packed state,
/// so that it can be sampled (`SampledController::new(&*boxed, h)`) and
/// limited like any other.
impl Controller<f64> for dyn SimulatedController + '_ {
    type State = PackedState;
    fn initial_state(&self, y: &Measurement, yd: &Desired) -> PackedState {
        self.initial_packed(y, yd)
    }
    fn output(&self, t: f64, x: &PackedState, y: &Measurement, yd: &Desired) -> Vector3<f64> {
        self.output_packed(t, x, y, yd)
    }
    fn derivative(
        &self,
        t: f64,
        x: &PackedState,
        y: &Measurement,
        yd: &Desired,
        tau: &Vector3<f64>,
    ) -> PackedState {
        self.derivative_packed(t, x, y, yd, tau)
    }
    fn evaluate(
        &self,
        t: f64,
        x: &PackedState,
        y: &Measurement,
        yd: &Desired,
        limit: &mut dyn FnMut(Vector3<f64>) -> Vector3<f64>,
    ) -> (Vector3<f64>, PackedState) {
        self.evaluate_packed(t, x, y, yd, limit)
    }
    fn suspend_integral(&self, dx: PackedState) -> PackedState {
        self.suspend_integral_packed(dx)
    }
}
