//! A sampled-data closed loop: a law running at a sampling rate inside a
//! continuously integrated plant. Beyond the paper (whose Section 5 evaluates
//! the laws in continuous time).
//!
//! Every period T = 1/rate the controller ([`SampledController`]) reads the
//! plant's (η, ν) and the reference model's desired state, returns τ and
//! advances its own state over T; τ is held (zero-order hold) while the plant
//! (6)–(7) is integrated by RK4 in ⌈T/plant_step⌉ equal sub-steps, and the
//! reference (13)–(14) is advanced over T by its [`ReferenceModel`]. With
//! [`Timing::OnePeriodDelay`] the τ held over [kT, (k+1)T) is the one
//! computed at (k−1)T (zero over the first period), as under a Jacobi
//! co-simulation master.

use nalgebra::SVector;

use crate::control::{
    ActuatorLimits, Controller, IntegrableState, Measurement, PackedState, SampledController,
    Timing,
};
use crate::disturbance::Disturbance;
use crate::error::{require_positive, ParameterError};
use crate::geometry::rotation;
use crate::ode::rk4_step;
use crate::reference::{Desired, ReferenceModel, ReferenceModelSpec, ReferenceThrust};
use crate::vessel::Vessel;

use super::{ClosedLoopState, InitialConditions, SimulationError};

/// What a sampled run recorded, one entry per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrace {
    /// Sample times ([`SampleClock`]).
    pub t: Vec<f64>,
    /// The plant's η, ν at each sample (what the controller measured).
    pub plant: Vec<[f64; 6]>,
    /// max(‖η_e‖∞, ‖σ_e‖∞) at each sample, before τ is computed.
    pub error: Vec<f64>,
    /// The τ applied over each period (after the actuator limits).
    pub tau: Vec<[f64; 3]>,
    /// Samples at which a limit was active.
    pub limited_samples: usize,
}

/// How the sample times t_k are computed (they matter where the plant's
/// disturbance reads t).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum SampleClock {
    /// t_k = k·T in f64.
    #[default]
    Multiples,
    /// t_k = (k·n)/10⁹ with n = T in whole nanoseconds: the clock of a
    /// master counting integer nanoseconds (OSP's libcosim), so that a run
    /// under it can be reproduced to the bit. Period k lasts t_{k+1} − t_k
    /// in f64 (what such a master passes as the step size: within an ulp
    /// or so of T), for the controller, the plant (⌈(t_{k+1} − t_k)/plant_step⌉
    /// sub-steps) and the reference model alike.
    Nanoseconds,
}

/// The settings of a sampled run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledConfig {
    /// Sampling rate (Hz).
    pub rate: f64,
    /// Longest RK4 sub-step of the plant and of the controller state (s).
    pub plant_step: f64,
    /// Simulated time (s); rounded to whole periods.
    pub horizon: f64,
    /// A plant state past this magnitude ends the run as diverged.
    pub divergence_bound: f64,
    /// When the τ computed at a sample is applied (at once, or one period
    /// later).
    pub timing: Timing,
    /// How the sample times are computed.
    pub clock: SampleClock,
}

/// Runs `controller` sampled at `config.rate` around `plant`, from `ic`.
/// A non-finite or unbounded plant state is [`SimulationError::Diverged`]
/// with its time; a controller whose τ or state is not finite is reported
/// the same way (the sampled controller names the field in the reason).
///
/// # Errors
///
/// [`SimulationError::Parameter`] for invalid `ic`, a `rate`, `plant_step`, `horizon` or
/// `divergence_bound` not finite and positive, a horizon not 1 to 1e8 periods, a `rate` off
/// the nanosecond clock, `limits` that fail [`ActuatorLimits::validate`], or a reference model
/// that fails ([`ReferenceModel::new`], [`ReferenceModel::advance`]); else
/// [`SimulationError::Diverged`] as above.
#[allow(clippy::too_many_arguments)]
pub fn run_sampled<C, R: ReferenceThrust>(
    plant: &Vessel,
    model: Vessel,
    thrust: R,
    disturbance: &dyn Disturbance,
    controller: C,
    limits: Option<ActuatorLimits>,
    ic: &InitialConditions,
    config: &SampledConfig,
) -> Result<SampledTrace, SimulationError>
where
    C: Controller<f64>,
    C::State: IntegrableState<f64>,
{
    ic.validate()?;
    require_positive("rate", config.rate)?;
    require_positive("plant_step", config.plant_step)?;
    require_positive("horizon", config.horizon)?;
    require_positive("divergence_bound", config.divergence_bound)?;
    let period = 1.0 / config.rate;
    let samples = (config.horizon / period).round() as usize;
    if samples == 0 || samples > 100_000_000 {
        return Err(ParameterError::rule(
            "horizon",
            config.horizon,
            "must hold 1 to 1e8 sampling periods",
        )
        .into());
    }
    // 1/rate to within a few ulps (1/(1/0.013) is 0.013 plus an ulp).
    let nanoseconds = (period * 1e9).round();
    let whole = (nanoseconds / 1e9 - period).abs() <= 4.0 * f64::EPSILON * period;
    // (A period under half a nanosecond rounds to 0 and is not whole.)
    if config.clock == SampleClock::Nanoseconds && !whole {
        return Err(ParameterError::rule(
            "rate",
            config.rate,
            "with the nanosecond clock, 1/rate must be a whole number of nanoseconds (to a few ulps)",
        )
        .into());
    }
    let sample_time = |k: usize| match config.clock {
        SampleClock::Nanoseconds => (k as f64 * nanoseconds) / 1e9,
        _ => k as f64 * period,
    };
    // The length of period k: T, or on the nanosecond clock the difference
    // of its ends in f64, as a master that converts its integer times
    // passes it (0.02 s steps then differ from T in the last bits).
    let period_of = |k: usize| match config.clock {
        SampleClock::Nanoseconds => sample_time(k + 1) - sample_time(k),
        _ => period,
    };
    let mut law = SampledController::new(controller, config.plant_step)?.with_timing(config.timing);
    if let Some(l) = limits {
        law = law.with_limits(l)?;
    }
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model,
        thrust,
        t0: 0.0,
        eta_d: ic.eta_d.into(),
        nu_d: ic.nu_d.into(),
        max_step: config.plant_step,
    })?;
    let mut x = SVector::<f64, 6>::from_iterator(ic.eta.iter().chain(&ic.nu).copied());
    let mut desired = reference.desired();
    let mut out = SampledTrace {
        t: Vec::with_capacity(samples + 1),
        plant: Vec::with_capacity(samples + 1),
        error: Vec::with_capacity(samples + 1),
        tau: Vec::with_capacity(samples),
        limited_samples: 0,
    };
    let diverged = |t: f64, x: &SVector<f64, 6>, desired: &Desired, reason: String| {
        // η, ν of the plant and η_d, ν_d of the last sample; the law's own
        // state stays zero (`C::State` is any law's, not the packed one).
        let plant = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let state = ClosedLoopState::new(
            &plant,
            &desired.eta(),
            &desired.nu(),
            &PackedState::default(),
        );
        SimulationError::Diverged {
            time: t,
            reason,
            state: Box::new(state.to_array()),
        }
    };
    for k in 0..=samples {
        let t = sample_time(k);
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let sigma_e = rotation(y.eta[2]) * y.nu - rotation(desired.eta()[2]) * desired.nu();
        out.t.push(t);
        out.plant.push(core::array::from_fn(|i| {
            if i < 3 {
                y.eta[i]
            } else {
                y.nu[i - 3]
            }
        }));
        out.error
            .push((y.eta - desired.eta()).amax().max(sigma_e.amax()));
        if k == samples {
            break;
        }
        let dt = period_of(k);
        let substeps = (dt / config.plant_step).ceil().max(1.0) as usize;
        let h = dt / substeps as f64;
        let tau = law.step(dt, &y, &desired).map_err(|e| {
            diverged(
                t,
                &x,
                &desired,
                format!("the sampled controller refused: {e}"),
            )
        })?;
        out.limited_samples += usize::from(law.was_limited());
        out.tau.push([tau[0], tau[1], tau[2]]);
        for j in 0..substeps {
            let f = |t: f64, x: &SVector<f64, 6>| {
                let (a, b) = plant.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &disturbance.value(t),
                );
                SVector::<f64, 6>::from_iterator(a.iter().chain(&b).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
        if let Some(i) = x
            .iter()
            .position(|v| !v.is_finite() || v.abs() > config.divergence_bound)
        {
            return Err(diverged(
                t + dt,
                &x,
                &desired,
                format!(
                    "plant state component {i} = {:e} is not finite or exceeds {:e}",
                    x[i], config.divergence_bound
                ),
            ));
        }
        desired = reference.advance(dt)?;
    }
    Ok(out)
}

/// The τ of a sampled trace as one series per axis.
pub fn tau_columns(trace: &SampledTrace) -> [Vec<f64>; 3] {
    core::array::from_fn(|i| trace.tau.iter().map(|v| v[i]).collect())
}

/// max over axes of |τᵢ| over the run.
pub fn peak_thrust(trace: &SampledTrace) -> f64 {
    trace
        .tau
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()))
}
