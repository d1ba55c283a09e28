//! The sampled controller of one law (ISMC (24), FTDO-ISMC (29)–(31) or
//! FTUO-ISMC (36)–(39), with the paper's or the uniform observer) behind an
//! opaque handle.

use asv_fixed_time_core::control::{
    ActuatorLimits, FixedTimeGains, FixedTimeLaw, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel,
    Ismc, Measurement, ObserverGains, ObserverLaw, ReachingGains, ReachingLaw, SampledController,
    Timing, UniformObserverGains,
};
use asv_fixed_time_core::vessel::{Vessel, VesselParams};
use nalgebra::Vector3;

use crate::reference::{desired_of, AsvDesired};
use crate::status::{guard, AsvStatus, Failure, ASV_INVALID_KIND};

/// `law` of [`AsvControllerConfig`]: the ISMC of eq. (24), Theorem 1.
pub const ASV_LAW_ISMC: u32 = 0;
/// `law`: FTDO-ISMC, eqs. (29)–(31), Theorem 2.
pub const ASV_LAW_FTDO_ISMC: u32 = 1;
/// `law`: FTUO-ISMC, eqs. (36)–(39) completed (errata E11), Theorem 3; it
/// uses only the model's inertia M.
pub const ASV_LAW_FTUO_ISMC: u32 = 2;
/// `observer` of [`AsvControllerConfig`]: the paper's observer (29)/(37),
/// gains in `paper_observer`.
pub const ASV_OBSERVER_PAPER: u32 = 0;
/// `observer`: the uniform observer (beyond the paper), gains in `uniform_observer`.
pub const ASV_OBSERVER_UNIFORM: u32 = 1;

/// For [`asv_controller_set_timing`]: the τ computed from a sample is
/// returned by the step that reads it and applied over that period (the
/// default).
pub const ASV_TIMING_IMMEDIATE: u32 = 0;
/// For [`asv_controller_set_timing`]: one period of computational delay;
/// each step returns (and the law's state integrates) the τ computed at the
/// previous step, zero at the first.
pub const ASV_TIMING_ONE_PERIOD_DELAY: u32 = 1;

/// Which law, its gains, and the sampled controller's largest RK4 sub-step.
/// The observer fields are read only for the observer laws.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct AsvControllerConfig {
    /// One of `ASV_LAW_*`.
    pub law: u32,
    /// Lemma 1, eqs. (2)–(3), u_n of (23).
    pub fixed_time: FixedTimeGains,
    /// Reaching law of (24).
    pub reaching: ReachingGains,
    /// One of `ASV_OBSERVER_*`.
    pub observer: u32,
    /// The paper's observer gains (29)/(37).
    pub paper_observer: ObserverGains,
    /// The uniform observer's gains.
    pub uniform_observer: UniformObserverGains,
    /// The largest RK4 sub-step of the law's state within one sample (s, > 0; 1e-3 in Section 5).
    pub max_substep: f64,
}

/// A law with its sampled controller. Create with [`asv_controller_new`],
/// free with [`asv_controller_free`]; not to be shared between threads
/// without a lock.
#[derive(Clone)]
pub enum AsvController {
    /// ISMC.
    Ismc(SampledController<Ismc>),
    /// FTDO-ISMC.
    Ftdo(SampledController<FtdoIsmc>),
    /// FTUO-ISMC.
    Ftuo(SampledController<FtuoIsmc>),
}

macro_rules! each_law {
    ($c:expr, $s:ident => $body:expr) => {
        match $c {
            AsvController::Ismc($s) => $body,
            AsvController::Ftdo($s) => $body,
            AsvController::Ftuo($s) => $body,
        }
    };
}

fn observer_law(config: &AsvControllerConfig) -> Result<ObserverLaw, Failure> {
    match config.observer {
        ASV_OBSERVER_PAPER => Ok(ObserverLaw::Paper(config.paper_observer)),
        ASV_OBSERVER_UNIFORM => Ok(ObserverLaw::Uniform(config.uniform_observer)),
        other => Err(Failure {
            code: ASV_INVALID_KIND,
            message: format!(
                "`observer` = {other}: must be ASV_OBSERVER_PAPER (0) or ASV_OBSERVER_UNIFORM (1)"
            ),
        }),
    }
}

impl AsvController {
    /// The controller of `config` on the model `model`, every gain validated.
    ///
    /// # Errors
    ///
    /// [`Failure`] with code `ASV_INVALID_PARAMETER` naming a parameter outside its
    /// domain, or `ASV_INVALID_KIND` for a `law` or `observer` outside its constants.
    pub fn new(model: &VesselParams, config: &AsvControllerConfig) -> Result<Self, Failure> {
        build(model, config)
    }

    /// One sample ([`SampledController::step`]).
    ///
    /// # Errors
    ///
    /// As [`SampledController::step`].
    pub fn step(
        &mut self,
        dt: f64,
        y: &Measurement,
        yd: &asv_fixed_time_core::reference::Desired,
    ) -> Result<Vector3<f64>, asv_fixed_time_core::error::ParameterError> {
        each_law!(self, s => s.step(dt, y, yd))
    }

    /// The same controller applying τ with `timing` ([`Timing`]).
    pub fn with_timing(self, timing: Timing) -> Self {
        match self {
            AsvController::Ismc(s) => AsvController::Ismc(s.with_timing(timing)),
            AsvController::Ftdo(s) => AsvController::Ftdo(s.with_timing(timing)),
            AsvController::Ftuo(s) => AsvController::Ftuo(s.with_timing(timing)),
        }
    }

    /// With one period of delay, the τ the next step returns (computed at
    /// the last one; zero before the first and with no delay).
    pub fn pending_thrust(&self) -> Vector3<f64> {
        each_law!(self, s => s.progress().pending)
    }

    /// The sliding surface s = σ_e + z of (22) at (y, y_d) with the current
    /// z (zero before the first step).
    pub fn surface(
        &self,
        y: &Measurement,
        yd: &asv_fixed_time_core::reference::Desired,
    ) -> Vector3<f64> {
        let e = asv_fixed_time_core::control::TrackingErrors::new(y, yd);
        let z = match self {
            AsvController::Ismc(s) => s.state().copied().unwrap_or_default(),
            AsvController::Ftdo(s) => s.state().map(|x| x.z).unwrap_or_default(),
            AsvController::Ftuo(s) => s.state().map(|x| x.z).unwrap_or_default(),
        };
        asv_fixed_time_core::control::sliding_surface(&e.sigma_e, &z)
    }
}

fn build(model: &VesselParams, config: &AsvControllerConfig) -> Result<AsvController, Failure> {
    let vessel = Vessel::new(*model)?;
    let fixed = FixedTimeLaw::new(config.fixed_time)?;
    let reaching = ReachingLaw::new(config.reaching)?;
    let h = config.max_substep;
    Ok(match config.law {
        ASV_LAW_ISMC => {
            AsvController::Ismc(SampledController::new(Ismc::new(vessel, fixed, reaching), h)?)
        }
        ASV_LAW_FTDO_ISMC => {
            let observer = Ftdo::with_law(observer_law(config)?)?;
            let law = FtdoIsmc::new(Ismc::new(vessel, fixed, reaching), observer);
            AsvController::Ftdo(SampledController::new(law, h)?)
        }
        ASV_LAW_FTUO_ISMC => {
            let observer = Ftuo::with_law(InertiaModel::of(&vessel), observer_law(config)?)?;
            AsvController::Ftuo(SampledController::new(FtuoIsmc::new(fixed, reaching, observer), h)?)
        }
        other => {
            return Err(Failure {
                code: ASV_INVALID_KIND,
                message: format!("`law` = {other}: must be ASV_LAW_ISMC (0), ASV_LAW_FTDO_ISMC (1) or ASV_LAW_FTUO_ISMC (2)"),
            })
        }
    })
}

/// A copy of `*p`, or a NULL-pointer failure naming `name`. Inputs are
/// copied before any output is written, so an output buffer may be the
/// same memory as an input (no reference to both is ever held).
///
/// # Errors
///
/// [`Failure::null`] (`ASV_NULL_POINTER`) naming `name` if `p` is NULL.
///
/// # Safety
/// `p` is NULL or valid for reads of `T`.
pub unsafe fn read<T: Copy>(p: *const T, name: &str) -> Result<T, Failure> {
    if p.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: the caller's contract; read_unaligned copies without a reference.
    Ok(unsafe { p.read_unaligned() })
}

/// `*p` for a handle, or a NULL-pointer failure naming `name`.
///
/// # Errors
///
/// [`Failure::null`] (`ASV_NULL_POINTER`) naming `name` if `p` is NULL.
///
/// # Safety
/// `p` is NULL or a live handle.
pub unsafe fn handle<'a, T>(p: *const T, name: &str) -> Result<&'a T, Failure> {
    // SAFETY: the caller's contract.
    unsafe { p.as_ref() }.ok_or_else(|| Failure::null(name))
}

/// `*p` mutably, or a NULL-pointer failure naming `name`.
///
/// # Errors
///
/// [`Failure::null`] (`ASV_NULL_POINTER`) naming `name` if `p` is NULL.
///
/// # Safety
/// `p` is NULL or valid for writes of `T`, with no other reference to it.
pub unsafe fn write<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| Failure::null(name))
}

/// Creates the controller of `config` on the model `model` (the laws' M, C,
/// D; FTUO-ISMC takes only M) and stores it in `*out`. Every gain is
/// validated; a failure leaves `*out` untouched.
///
/// # Safety
/// Each pointer is NULL or valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_new(
    model: *const VesselParams,
    config: *const AsvControllerConfig,
    out: *mut *mut AsvController,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (model, config, out) = unsafe {
            (
                read(model, "model")?,
                read(config, "config")?,
                write(out, "out")?,
            )
        };
        *out = Box::into_raw(Box::new(build(&model, &config)?));
        Ok(())
    })
}

/// Frees a controller (NULL is ignored).
///
/// # Safety
/// `controller` is NULL or from [`asv_controller_new`], not freed before.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_free(controller: *mut AsvController) {
    if !controller.is_null() {
        // SAFETY: the caller's contract: it came from Box::into_raw.
        drop(unsafe { Box::from_raw(controller) });
    }
}

/// One sample: τ for the measurement (η, ν) and the desired state into
/// `tau_out[3]`, then the law's state advanced over `dt` with τ held. On
/// failure (dt not > 0, a non-finite input, a τ or state that came out
/// non-finite) `tau_out` is untouched and the state kept.
///
/// # Safety
/// `controller` from [`asv_controller_new`]; `eta`, `nu`, `tau_out` point to
/// 3 doubles; `desired` is valid. NULL is refused.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_step(
    controller: *mut AsvController,
    dt: f64,
    eta: *const [f64; 3],
    nu: *const [f64; 3],
    desired: *const AsvDesired,
    tau_out: *mut [f64; 3],
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (c, eta, nu, yd, tau_out) = unsafe {
            (
                write(controller, "controller")?,
                read(eta, "eta")?,
                read(nu, "nu")?,
                read(desired, "desired")?,
                write(tau_out, "tau_out")?,
            )
        };
        let y = Measurement {
            eta: Vector3::from(eta),
            nu: Vector3::from(nu),
        };
        let yd = desired_of(&yd);
        let tau = c.step(dt, &y, &yd)?;
        *tau_out = tau.into();
        Ok(())
    })
}

/// The sliding surface s = σ_e + z of (22) at (η, ν) and the desired state,
/// with the controller's current z (zero before the first step), into `s_out[3]`.
///
/// # Safety
/// As [`asv_controller_step`].
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_surface(
    controller: *const AsvController,
    eta: *const [f64; 3],
    nu: *const [f64; 3],
    desired: *const AsvDesired,
    s_out: *mut [f64; 3],
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (c, eta, nu, yd, s_out) = unsafe {
            (
                handle(controller, "controller")?,
                read(eta, "eta")?,
                read(nu, "nu")?,
                read(desired, "desired")?,
                write(s_out, "s_out")?,
            )
        };
        let y = Measurement {
            eta: Vector3::from(eta),
            nu: Vector3::from(nu),
        };
        *s_out = c.surface(&y, &desired_of(&yd)).into();
        Ok(())
    })
}

/// Forgets the law's state (the next step initialises it from its
/// measurement, as (22), (29), (37) set it) and restarts the clock at `t0`.
///
/// # Safety
/// `controller` from [`asv_controller_new`].
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_reset(
    controller: *mut AsvController,
    t0: f64,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { write(controller, "controller")? };
        each_law!(c, s => s.reset(t0))?;
        Ok(())
    })
}

/// Per-axis limits on τ (beyond the paper), for [`asv_controller_set_limits`].
#[repr(C)]
#[derive(Clone, Copy)]
pub struct AsvActuatorLimits {
    /// τ̄ᵢ > 0 (N, N, N m): |τᵢ| ≤ τ̄ᵢ; INFINITY leaves an axis free.
    pub magnitude: [f64; 3],
    /// ṙᵢ > 0 (per second): |Δτᵢ| ≤ ṙᵢ dt between samples; INFINITY for none.
    pub rate: [f64; 3],
    /// 1: z of (22) is not integrated while τ is limited (anti-windup); 0: it is.
    pub anti_windup: i32,
}

/// Sets magnitude and rate limits on τ with anti-windup of z (beyond the
/// paper); the limits are validated (`anti_windup` must be 0 or 1), and on
/// failure the controller keeps its old limits.
///
/// # Safety
/// `controller` from [`asv_controller_new`]; `limits` valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_set_limits(
    controller: *mut AsvController,
    limits: *const AsvActuatorLimits,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (limits, c) = unsafe { (read(limits, "limits")?, write(controller, "controller")?) };
        let anti_windup = match limits.anti_windup {
            0 => false,
            1 => true,
            other => {
                return Err(Failure {
                    code: crate::status::ASV_INVALID_PARAMETER,
                    message: format!("invalid parameter `anti_windup` = {other}: must be 0 or 1"),
                })
            }
        };
        let limits = ActuatorLimits {
            magnitude: limits.magnitude,
            rate: limits.rate,
            anti_windup,
        };
        *c = match c {
            AsvController::Ismc(s) => AsvController::Ismc(s.clone().with_limits(limits)?),
            AsvController::Ftdo(s) => AsvController::Ftdo(s.clone().with_limits(limits)?),
            AsvController::Ftuo(s) => AsvController::Ftuo(s.clone().with_limits(limits)?),
        };
        Ok(())
    })
}

/// Sets when a computed τ is applied: [`ASV_TIMING_IMMEDIATE`] (the
/// default) or [`ASV_TIMING_ONE_PERIOD_DELAY`] (each step returns the τ
/// computed at the previous one, zero at the first: the loop of a Jacobi
/// co-simulation master). Set after steps, the delay applies the τ the last
/// step returned over the next period. Any other value is `ASV_INVALID_KIND`
/// and leaves the controller as it was.
///
/// # Safety
/// `controller` from [`asv_controller_new`].
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_set_timing(
    controller: *mut AsvController,
    timing: u32,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract.
        let c = unsafe { write(controller, "controller")? };
        let timing = match timing {
            ASV_TIMING_IMMEDIATE => Timing::Immediate,
            ASV_TIMING_ONE_PERIOD_DELAY => Timing::OnePeriodDelay,
            other => {
                return Err(Failure {
                    code: ASV_INVALID_KIND,
                    message: format!("`timing` = {other}: must be ASV_TIMING_IMMEDIATE (0) or ASV_TIMING_ONE_PERIOD_DELAY (1)"),
                })
            }
        };
        *c = c.clone().with_timing(timing);
        Ok(())
    })
}

/// Copies the law's state into `state_out` (9 doubles: z, then χ or e and
/// d̂ or Φ̂, zero for the ISMC) and sets `*has_state` to 0 before the first
/// step or after a reset, 1 otherwise.
///
/// # Safety
/// `controller` from [`asv_controller_new`]; `state_out` points to 9 doubles.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_state(
    controller: *const AsvController,
    state_out: *mut [f64; 9],
    has_state: *mut i32,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (c, out, has) = unsafe {
            (
                handle(controller, "controller")?,
                write(state_out, "state_out")?,
                write(has_state, "has_state")?,
            )
        };
        let state = match c {
            AsvController::Ismc(s) => s.state().map(|z| {
                let mut a = [0.0; 9];
                a[..3].copy_from_slice(z.as_slice());
                a
            }),
            AsvController::Ftdo(s) => s.state().map(|x| x.to_array()),
            AsvController::Ftuo(s) => s.state().map(|x| x.to_array()),
        };
        *has = i32::from(state.is_some());
        *out = state.unwrap_or([0.0; 9]);
        Ok(())
    })
}

/// The controller's clock (s) into `*time_out`.
///
/// # Safety
/// `controller` from [`asv_controller_new`]; `time_out` valid.
#[cfg(feature = "export")]
#[no_mangle]
pub unsafe extern "C" fn asv_controller_time(
    controller: *const AsvController,
    time_out: *mut f64,
) -> AsvStatus {
    guard(|| {
        // SAFETY: the caller's contract, for each pointer.
        let (c, out) = unsafe {
            (
                handle(controller, "controller")?,
                write(time_out, "time_out")?,
            )
        };
        *out = each_law!(c, s => s.time());
        Ok(())
    })
}
