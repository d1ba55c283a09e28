//! The one classical RK4 stepper of the crate, generic over the state: the
//! closed loop, the sampled controller and the sweeps all advance with it.
//! It sits at the bottom layer so that the control layer (the sampled
//! controller) can use it without reaching up into the simulator.

use core::ops::{Add, Mul};

use nalgebra::RealField;

/// One classical RK4 step of ẋ = f(t, x) from (t, x) over h, also returning
/// what `f` reported at the first stage (the closed loop keeps τ there):
/// k₁ = f(t, x), k₂ = f(t + h/2, x + h/2·k₁), k₃ = f(t + h/2, x + h/2·k₂),
/// k₄ = f(t + h, x + h·k₃), x' = x + h/6·(k₁ + 2k₂ + 2k₃ + k₄).
/// Generic over the scalar `T` (f64, f32, dual numbers); for f64 the
/// constants are exact and the arithmetic is that of the f64 formula.
pub fn rk4_step_with<T, S, A>(f: impl Fn(T, &S) -> (S, A), t: T, x: &S, h: T) -> (S, A)
where
    T: RealField + Copy,
    S: Copy + Add<Output = S> + Mul<T, Output = S>,
{
    let half = T::from_subset(&0.5);
    let two = T::from_subset(&2.0);
    let six = T::from_subset(&6.0);
    let (k1, first) = f(t, x);
    let k2 = f(t + half * h, &(*x + k1 * (half * h))).0;
    let k3 = f(t + half * h, &(*x + k2 * (half * h))).0;
    let k4 = f(t + h, &(*x + k3 * h)).0;
    (*x + (k1 + k2 * two + k3 * two + k4) * (h / six), first)
}

/// One classical RK4 step of ẋ = f(t, x) ([`rk4_step_with`] without the
/// first-stage output).
pub fn rk4_step<T, S>(f: impl Fn(T, &S) -> S, t: T, x: &S, h: T) -> S
where
    T: RealField + Copy,
    S: Copy + Add<Output = S> + Mul<T, Output = S>,
{
    rk4_step_with(|t, x| (f(t, x), ()), t, x, h).0
}

/// A function of t alone, evaluated once per distinct time of a row of
/// calls: the RK4 stages 2 and 3 share t + h/2, and where the caller
/// advances t by t += h, stage 4's t + h is bit for bit the next step's t.
/// So a run of fixed steps evaluates it twice a step instead of four times,
/// and every value is the one the function gives at that t (the key is the
/// time's bits, never a nearby time).
pub struct StageMemo<F, V> {
    f: F,
    last: core::cell::Cell<Option<(f64, V)>>,
}

impl<F, V> core::fmt::Debug for StageMemo<F, V> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("StageMemo").finish_non_exhaustive()
    }
}

impl<F: Fn(f64) -> V, V: Copy> StageMemo<F, V> {
    /// Wraps `f`; nothing is evaluated yet.
    pub fn new(f: F) -> Self {
        Self {
            f,
            last: core::cell::Cell::new(None),
        }
    }

    /// f(t), from the last call if it was at the same t.
    #[inline]
    pub fn at(&self, t: f64) -> V {
        match self.last.get() {
            Some((at, v)) if at.to_bits() == t.to_bits() => v,
            _ => {
                let v = (self.f)(t);
                self.last.set(Some((t, v)));
                v
            }
        }
    }
}
