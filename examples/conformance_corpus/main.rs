//! (f) The bindings' oracle: writes the conformance corpus, one text file
//! per case in `golden/conformance/`, each a configuration of the sampled
//! controller (the laws (24), (31), (39), the observers (29)/(37) or the
//! uniform one, actuator limits, the reference model (13)–(14) with Θ_d of
//! (19)) and a sequence of samples: the measurement (η, ν), the desired
//! state, and the s of (22), τ, limited flag, state x_c and clock that the
//! Rust [`SampledController`] gives. Every binding (Python, C, the FMU)
//! replays every case it can express and must equal it bit for bit; the
//! format is in docs/conformance.md.
//!
//! The measurements come from a closed loop the generator runs itself:
//! CyberShip II (6)–(7) under the disturbance (42), RK4 at ≤ 1 ms with τ
//! held. The bindings never see that plant: they read its samples.
//!
//! `cargo run --example conformance_corpus [-- --out DIR]` (default
//! `golden/conformance`); `.ci/run` writes into `target/` and diffs.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use asv_fixed_time::control::{
    sliding_surface, ActuatorLimits, FixedTimeLaw, Ftdo, FtdoIsmc, Ftuo, FtuoIsmc, InertiaModel,
    Ismc, Measurement, ObserverLaw, ReachingLaw, SampledController, Timing, TrackingErrors,
};
use asv_fixed_time::disturbance::{Disturbance, SinusoidalDisturbance};
use asv_fixed_time::error::ParameterError;
use asv_fixed_time::ode::rk4_step;
use asv_fixed_time::reference::{Desired, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};

mod cases;
use cases::{Case, Law, Observer};

/// The sampled controller of one case's law.
enum Sampled {
    Ismc(SampledController<Ismc>),
    Ftdo(SampledController<FtdoIsmc>),
    Ftuo(SampledController<FtuoIsmc>),
}

fn configured<C>(
    c: SampledController<C>,
    limits: Option<ActuatorLimits>,
    timing: Timing,
) -> Result<SampledController<C>, ParameterError>
where
    C: asv_fixed_time::control::Controller,
    C::State: asv_fixed_time::control::IntegrableState<f64>,
{
    let c = c.with_timing(timing);
    match limits {
        Some(l) => c.with_limits(l),
        None => Ok(c),
    }
}

impl Sampled {
    fn of(case: &Case) -> Result<Self, ParameterError> {
        let model = Vessel::new(case.model)?;
        let fixed = FixedTimeLaw::new(case.fixed_time)?;
        let reaching = ReachingLaw::new(case.reaching)?;
        let observer = match case.observer {
            Observer::Paper => ObserverLaw::Paper(case.paper_observer),
            Observer::Uniform => ObserverLaw::Uniform(case.uniform_observer),
        };
        let (h, limits, timing) = (case.max_substep, case.limits, case.timing);
        Ok(match case.law {
            Law::Ismc => Sampled::Ismc(configured(
                SampledController::new(Ismc::new(model, fixed, reaching), h)?,
                limits,
                timing,
            )?),
            Law::FtdoIsmc => {
                let law =
                    FtdoIsmc::new(Ismc::new(model, fixed, reaching), Ftdo::with_law(observer)?);
                Sampled::Ftdo(configured(SampledController::new(law, h)?, limits, timing)?)
            }
            Law::FtuoIsmc => {
                let observer = Ftuo::with_law(InertiaModel::of(&model), observer)?;
                let law = FtuoIsmc::new(fixed, reaching, observer);
                Sampled::Ftuo(configured(SampledController::new(law, h)?, limits, timing)?)
            }
        })
    }

    fn reset(&mut self, t0: f64) -> Result<(), ParameterError> {
        match self {
            Sampled::Ismc(c) => c.reset(t0),
            Sampled::Ftdo(c) => c.reset(t0),
            Sampled::Ftuo(c) => c.reset(t0),
        }
    }

    fn step(
        &mut self,
        dt: f64,
        y: &Measurement,
        yd: &Desired,
    ) -> Result<Vector3<f64>, ParameterError> {
        match self {
            Sampled::Ismc(c) => c.step(dt, y, yd),
            Sampled::Ftdo(c) => c.step(dt, y, yd),
            Sampled::Ftuo(c) => c.step(dt, y, yd),
        }
    }

    /// The state as 9 numbers (the ISMC's z padded with zeros), or `None`.
    fn state(&self) -> Option<[f64; 9]> {
        match self {
            Sampled::Ismc(c) => c
                .state()
                .map(|z| [z[0], z[1], z[2], 0., 0., 0., 0., 0., 0.]),
            Sampled::Ftdo(c) => c.state().map(|x| x.to_array()),
            Sampled::Ftuo(c) => c.state().map(|x| x.to_array()),
        }
    }

    fn was_limited(&self) -> bool {
        match self {
            Sampled::Ismc(c) => c.was_limited(),
            Sampled::Ftdo(c) => c.was_limited(),
            Sampled::Ftuo(c) => c.was_limited(),
        }
    }

    fn time(&self) -> f64 {
        match self {
            Sampled::Ismc(c) => c.time(),
            Sampled::Ftdo(c) => c.time(),
            Sampled::Ftuo(c) => c.time(),
        }
    }
}

/// The numbers of a line, each in its shortest round-trip form.
fn line(out: &mut String, key: &str, numbers: impl IntoIterator<Item = f64>) {
    out.push_str(key);
    for x in numbers {
        let _ = write!(out, " {x:?}");
    }
    out.push('\n');
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// A line of whole numbers (kinds, flags, counts), written without a fraction.
fn whole(out: &mut String, key: &str, numbers: impl IntoIterator<Item = u32>) {
    out.push_str(key);
    for x in numbers {
        let _ = write!(out, " {x}");
    }
    out.push('\n');
}

/// The case's header: its configuration, one keyword per line.
fn header(out: &mut String, case: &Case) {
    let _ = writeln!(
        out,
        "# asv-fixed-time conformance case; format: docs/conformance.md"
    );
    let _ = writeln!(out, "# {}", case.what);
    let _ = writeln!(out, "case {}", case.name);
    whole(out, "law", [case.law as u32]);
    whole(out, "observer", [case.observer as u32]);
    let f = &case.fixed_time;
    line(
        out,
        "fixed_time",
        [
            f.rho,
            f.k1,
            f.k1_prime,
            f.k1_double_prime,
            f.k2,
            f.k2_prime,
            f.k2_double_prime,
        ],
    );
    let r = &case.reaching;
    line(out, "reaching", [r.xi_1, r.xi_2, r.alpha, r.beta]);
    let p = &case.paper_observer;
    line(
        out,
        "paper_observer",
        [p.lambda_1, p.lambda_2, p.beta, p.gamma].concat(),
    );
    let u = &case.uniform_observer;
    line(
        out,
        "uniform_observer",
        [u.k_1, u.k_2, u.mu_1, u.mu_2].concat(),
    );
    line(out, "max_substep", [case.max_substep]);
    line(out, "model", case.model.fields().map(|(_, x)| x));
    let unlimited = ActuatorLimits {
        magnitude: [f64::INFINITY; 3],
        rate: [f64::INFINITY; 3],
        anti_windup: false,
    };
    let l = case.limits.unwrap_or(unlimited);
    whole(out, "limits", [u32::from(case.limits.is_some())]);
    line(out, "magnitude", l.magnitude);
    line(out, "rate", l.rate);
    whole(out, "anti_windup", [u32::from(l.anti_windup)]);
    line(
        out,
        "reference_model",
        case.reference_model.fields().map(|(_, x)| x),
    );
    let t = &case.thrust;
    line(
        out,
        "reference_thrust",
        [t.surge, t.sway, t.yaw, t.angular_frequency],
    );
    line(
        out,
        "reference",
        [
            [case.t0].as_slice(),
            &case.eta_d0,
            &case.nu_d0,
            &[case.reference_max_step],
        ]
        .concat(),
    );
    line(out, "start", [case.start]);
    line(out, "period", [case.period]);
    let timing = match case.timing {
        Timing::OnePeriodDelay => 1,
        _ => 0,
    };
    whole(out, "timing", [timing]);
    whole(out, "samples", [case.samples as u32]);
}

/// The case's text: its header, then a `reset` or a `sample` line per event.
fn generate(case: &Case) -> Result<String, ParameterError> {
    let mut out = String::new();
    header(&mut out, case);
    let plant = Vessel::cybership2();
    let disturbance = SinusoidalDisturbance::paper();
    let mut controller = Sampled::of(case)?;
    // As every replay does: the clock set before the first sample.
    controller.reset(case.start)?;
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: Vessel::new(case.reference_model)?,
        thrust: case.thrust,
        t0: case.t0,
        eta_d: Vector3::from(case.eta_d0),
        nu_d: Vector3::from(case.nu_d0),
        max_step: case.reference_max_step,
    })?;
    let mut x = SVector::<f64, 6>::from_iterator(case.eta0.into_iter().chain(case.nu0));
    let mut t = case.t0;
    for k in 0..case.samples {
        if let Some((at, t_reset)) = case.reset {
            if at == k {
                controller.reset(t_reset)?;
                line(&mut out, "reset", [t_reset]);
            }
        }
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let yd = reference.desired();
        let z = controller.state().map_or([0.0; 3], |s| [s[0], s[1], s[2]]);
        let s = sliding_surface(&TrackingErrors::new(&y, &yd).sigma_e, &Vector3::from(z));
        let tau = controller.step(case.period, &y, &yd)?;
        let state = controller.state().unwrap_or([f64::NAN; 9]);
        let numbers = [
            [case.period].as_slice(),
            &v3(&y.eta),
            &v3(&y.nu),
            &v3(&yd.eta()),
            &v3(&yd.nu()),
            &v3(&yd.thrust()),
            &v3(&yd.theta()),
            &v3(&s),
            &v3(&tau),
            &[f64::from(u8::from(controller.was_limited()))],
            &state,
            &[controller.time()],
        ]
        .concat();
        line(&mut out, "sample", numbers);
        // The plant over the period with τ held, RK4 at ≤ 1 ms.
        let n = (case.period / 1e-3).ceil();
        let h = case.period / n;
        for j in 0..n as usize {
            x = rk4_step(
                |s, x: &SVector<f64, 6>| {
                    let (eta_dot, nu_dot) = plant.plant_rhs(
                        &x.fixed_rows::<3>(0).into_owned(),
                        &x.fixed_rows::<3>(3).into_owned(),
                        &tau,
                        &disturbance.value(s),
                    );
                    SVector::<f64, 6>::from_iterator(eta_dot.iter().chain(nu_dot.iter()).copied())
                },
                t + j as f64 * h,
                &x,
                h,
            );
        }
        t += case.period;
        reference.advance(case.period)?;
    }
    Ok(out)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let mut dir = PathBuf::from("golden/conformance");
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--out", Some(d)) => dir = PathBuf::from(d),
            _ => {
                eprintln!("usage: conformance_corpus [--out DIR]");
                return ExitCode::from(2);
            }
        }
    }
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("conformance_corpus: {}: {e}", dir.display());
        return ExitCode::FAILURE;
    }
    for case in cases::all() {
        let text = match generate(&case) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("conformance_corpus: case {}: {e}", case.name);
                return ExitCode::FAILURE;
            }
        };
        let path = dir.join(format!("{}.txt", case.name));
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("conformance_corpus: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    println!("wrote {} cases to {}", cases::all().len(), dir.display());
    ExitCode::SUCCESS
}
