//! (e) The Rust sampled loop fed measurements from elsewhere: reads the
//! gains of FTUO-ISMC (39) and the measurements (η, ν) of each sample from
//! stdin and prints the τ that [`SampledController`] returns for each, with
//! the reference model (13)–(14) of Section 5.3 advanced alongside. The
//! Python and C bindings' tests feed it the measurements their own loops
//! recorded, and compare its τ with theirs.
//!
//! Input, whitespace-separated: the period T (s); the 7 numbers of Lemma 1
//! (ϱ, k₁, k₁', k₁'', k₂, k₂', k₂''); the 4 of the reaching law (ξ₁, ξ₂, α,
//! β); the 12 of the observer (λ₁[3], λ₂[3], β[3], γ[3]); then six numbers
//! (η, ν) per sample until the end. Output: one line "τ₁ τ₂ τ₃" per sample,
//! each number in its shortest round-trip form.
//!
//! `cargo run --example replay_sampled < input.txt`

use std::io::Read;
use std::process::ExitCode;

use asv_fixed_time::control::{
    FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement, ObserverGains,
    ReachingGains, ReachingLaw, SampledController,
};
use asv_fixed_time::reference::{PeriodicThrust, ReferenceModel, ReferenceModelSpec};
use asv_fixed_time::vessel::Vessel;
use nalgebra::Vector3;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("replay_sampled: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), String> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    let numbers = text
        .split_whitespace()
        .map(|w| w.parse::<f64>().map_err(|e| format!("{w:?}: {e}")))
        .collect::<Result<Vec<f64>, String>>()?;
    if numbers.len() < 24 || (numbers.len() - 24) % 6 != 0 {
        return Err(format!(
            "expected 24 numbers of settings and 6 per sample, got {}",
            numbers.len()
        ));
    }
    let (settings, samples) = numbers.split_at(24);
    let period = settings[0];
    let g = &settings[1..];
    let axis = |k: usize| [g[11 + k], g[12 + k], g[13 + k]];
    let vessel = Vessel::cybership2();
    let err = |e: asv_fixed_time::error::ParameterError| e.to_string();
    let law = FtuoIsmc::new(
        FixedTimeLaw::new(FixedTimeGains {
            rho: g[0],
            k1: g[1],
            k1_prime: g[2],
            k1_double_prime: g[3],
            k2: g[4],
            k2_prime: g[5],
            k2_double_prime: g[6],
        })
        .map_err(err)?,
        ReachingLaw::new(ReachingGains {
            xi_1: g[7],
            xi_2: g[8],
            alpha: g[9],
            beta: g[10],
        })
        .map_err(err)?,
        Ftuo::new(
            InertiaModel::of(&vessel),
            ObserverGains {
                lambda_1: axis(0),
                lambda_2: axis(3),
                beta: axis(6),
                gamma: axis(9),
            },
        )
        .map_err(err)?,
    );
    let mut controller = SampledController::new(law, 1e-3).map_err(err)?;
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: vessel,
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        eta_d: Vector3::new(1.0, 2.0, core::f64::consts::PI / 4.0),
        nu_d: Vector3::zeros(),
        max_step: 1e-3,
    })
    .map_err(err)?;
    let mut desired = reference.desired();
    for y in samples.chunks_exact(6) {
        let m = Measurement {
            eta: Vector3::new(y[0], y[1], y[2]),
            nu: Vector3::new(y[3], y[4], y[5]),
        };
        let tau = controller.step(period, &m, &desired).map_err(err)?;
        println!("{:?} {:?} {:?}", tau[0], tau[1], tau[2]);
        desired = reference.advance(period).map_err(err)?;
    }
    Ok(())
}
