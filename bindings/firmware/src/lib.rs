//! FTUO-ISMC (36)–(39) of Section 5.3 on f32, sampled at 50 Hz, around an
//! f32 model of the plant (6)–(7) under the disturbance (42), with the
//! reference model (13)–(14) in f32 too: the loop's own arithmetic is
//! single precision. (The core still does some f64 per step: the sampled
//! controller's sub-step count and its error checks convert to f64, the
//! gains are stored as f64, and libm 0.2.16's f32 `sinf`, `cosf` work in
//! double inside (its `powf` does not); on
//! a Cortex-M4F those run as soft-float routines.)
//!
//! The same code runs as firmware under QEMU (`src/bin/firmware.rs`) and on
//! the host (`cargo run --release` here); both print τ at fixed samples, and
//! `check.sh` (in CI) diffs the two. This crate uses the core alone, so its
//! sin, cos, powf are libm's on both targets.
#![no_std]
#![warn(missing_docs)]

use asv_fixed_time_core::control::{
    FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement, ObserverGains,
    ReachingGains, ReachingLaw, SampledController,
};
use asv_fixed_time_core::error::ParameterError;
use asv_fixed_time_core::ode::rk4_step;
use asv_fixed_time_core::reference::Desired;
use asv_fixed_time_core::vessel::Vessel;
#[allow(unused_imports)]
use nalgebra::ComplexField;
use nalgebra::{SVector, Vector3};

pub mod replay;

/// The sampling period (s): 50 Hz.
pub const PERIOD: f32 = 0.02;
/// RK4 sub-steps of the plant and the reference per period (1 ms).
pub const SUBSTEPS: usize = 20;
/// Every how many samples τ is printed (0.1 s).
pub const PRINT_EVERY: usize = 5;

/// FTUO-ISMC of Section 5.3: ϱ = 0.3, k = 5, ξ₁ = ξ₂ = 4, α = 0.1, β = 2
/// and the observer gains of 5.3, knowing CyberShip II's inertia.
pub fn section_5_3_law() -> Result<FtuoIsmc, ParameterError> {
    Ok(FtuoIsmc::new(
        FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0))?,
        ReachingLaw::new(ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        })?,
        Ftuo::new(
            InertiaModel::of(&Vessel::cybership2()),
            ObserverGains::section_5_3(),
        )?,
    ))
}

/// The loop's state: the law with its sampled controller, the plant, the
/// reference model, all f32.
pub struct Loop {
    vessel: Vessel,
    controller: SampledController<FtuoIsmc, f32>,
    plant: SVector<f32, 6>,
    reference: SVector<f32, 6>,
    sample: usize,
}

/// d(t) of (42) in f32: dᵢ = aᵢ sin(ωᵢt + φᵢ) with the numbers of
/// `SinusoidalDisturbance::paper` (rounded to f32).
fn disturbance(t: f32) -> Vector3<f32> {
    let d = asv_fixed_time_core::disturbance::SinusoidalDisturbance::paper();
    Vector3::from_fn(|i, _| {
        d.amplitude[i] as f32 * (d.angular_frequency[i] as f32 * t + d.phase[i] as f32).sin()
    })
}

/// τ_d(t) of Section 5 in f32: [surge, sway·cos²(ωt), yaw·sin²(ωt)] with
/// the paper's numbers (`PeriodicThrust::paper`).
fn desired_thrust(t: f32) -> Vector3<f32> {
    let p = asv_fixed_time_core::reference::PeriodicThrust::paper();
    let (s, c) = (p.angular_frequency as f32 * t).sin_cos();
    Vector3::new(p.surge as f32, p.sway as f32 * c * c, p.yaw as f32 * s * s)
}

/// (η̇, ν̇) of (6)–(7) as one 6-vector.
fn rates(
    vessel: &Vessel,
    x: &SVector<f32, 6>,
    tau: &Vector3<f32>,
    d: &Vector3<f32>,
) -> SVector<f32, 6> {
    let (eta_dot, nu_dot) = vessel.plant_rhs(
        &x.fixed_rows::<3>(0).into_owned(),
        &x.fixed_rows::<3>(3).into_owned(),
        tau,
        d,
    );
    SVector::<f32, 6>::new(
        eta_dot[0], eta_dot[1], eta_dot[2], nu_dot[0], nu_dot[1], nu_dot[2],
    )
}

impl Loop {
    /// Section 5.3: η(0) = [2, 1, π/2], ν(0) = 0, η_d(0) = [1, 2, π/4],
    /// ν_d(0) = 0; ϱ = 0.3, k = 5, ξ₁ = ξ₂ = 4, α = 0.1, β = 2 and the
    /// observer gains of 5.3; RK4 sub-steps of 1 ms in the law's state.
    pub fn section_5_3() -> Result<Self, ParameterError> {
        let vessel = Vessel::cybership2();
        let law = section_5_3_law()?;
        let pi = core::f32::consts::PI;
        Ok(Self {
            vessel,
            controller: SampledController::new(law, 1e-3)?,
            plant: SVector::<f32, 6>::new(2.0, 1.0, pi / 2.0, 0.0, 0.0, 0.0),
            reference: SVector::<f32, 6>::new(1.0, 2.0, pi / 4.0, 0.0, 0.0, 0.0),
            sample: 0,
        })
    }

    /// The time of the next sample (s).
    pub fn time(&self) -> f32 {
        self.sample as f32 * PERIOD
    }

    /// The desired state now: the reference model's (η_d, ν_d) under τ_d with its Θ_d.
    pub fn desired(&self) -> Desired<f32> {
        let r = &self.reference;
        Desired::of_model(
            &self.vessel,
            r.fixed_rows::<3>(0).into_owned(),
            r.fixed_rows::<3>(3).into_owned(),
            desired_thrust(self.time()),
        )
    }

    /// The measurement now (the plant's state).
    pub fn measurement(&self) -> Measurement<f32> {
        Measurement {
            eta: self.plant.fixed_rows::<3>(0).into_owned(),
            nu: self.plant.fixed_rows::<3>(3).into_owned(),
        }
    }

    /// The law's τ for this sample (advancing its state over the period).
    pub fn law_step(&mut self) -> Result<Vector3<f32>, ParameterError> {
        let (y, yd) = (self.measurement(), self.desired());
        self.controller.step(PERIOD, &y, &yd)
    }

    /// The plant and the reference over one period with τ held.
    pub fn advance(&mut self, tau: &Vector3<f32>) {
        let t0 = self.time();
        let h = PERIOD / SUBSTEPS as f32;
        let vessel = self.vessel;
        for j in 0..SUBSTEPS {
            let t = t0 + j as f32 * h;
            self.plant = rk4_step(
                |s, x| rates(&vessel, x, tau, &disturbance(s)),
                t,
                &self.plant,
                h,
            );
            self.reference = rk4_step(
                |s, x| rates(&vessel, x, &desired_thrust(s), &Vector3::zeros()),
                t,
                &self.reference,
                h,
            );
        }
        self.sample += 1;
    }

    /// One sample: τ, then the plant and the reference advanced. Returns τ.
    pub fn sample(&mut self) -> Result<Vector3<f32>, ParameterError> {
        let tau = self.law_step()?;
        self.advance(&tau);
        Ok(tau)
    }

    /// ‖η − η_d‖∞ now.
    pub fn tracking_error(&self) -> f32 {
        (self.measurement().eta - self.desired().eta()).amax()
    }
}

/// Runs `samples` samples from Section 5.3's start and hands `print` the
/// sample index, τ, and ‖η_e‖∞ before τ, at every [`PRINT_EVERY`]th sample.
pub fn run(
    samples: usize,
    mut print: impl FnMut(usize, &Vector3<f32>, f32),
) -> Result<(), ParameterError> {
    let mut l = Loop::section_5_3()?;
    for k in 0..samples {
        let error = l.tracking_error();
        let tau = l.sample()?;
        if k % PRINT_EVERY == 0 {
            print(k, &tau, error);
        }
    }
    Ok(())
}

/// The line printed for one sample, the same on both targets: the index,
/// τ in f32's shortest round-trip form, and ‖η_e‖∞.
pub fn line<W: core::fmt::Write>(
    w: &mut W,
    k: usize,
    tau: &Vector3<f32>,
    error: f32,
) -> core::fmt::Result {
    writeln!(w, "{k} {:?} {:?} {:?} {:?}", tau[0], tau[1], tau[2], error)
}

/// The line printed for one replayed corpus sample, the same on both
/// targets: `r`, the index and τ in f32's shortest round-trip form.
pub fn replay_line<W: core::fmt::Write>(
    w: &mut W,
    k: usize,
    tau: &Vector3<f32>,
) -> core::fmt::Result {
    writeln!(w, "r {k} {:?} {:?} {:?}", tau[0], tau[1], tau[2])
}
