//! The observer runs of Sections 5.2 (`ftdo-ismc`: FTDO (29) with the law
//! (31)) and 5.3 (`ftuo-ismc`: FTUO (37) with the completed law (39), errata
//! E11) against a second implementation: `benches/numpy_observers.py`, plain
//! NumPy written from the paper's equations and `docs/errata.md`, sharing no
//! code with the crate. It wrote `golden/independent/observers-numpy.json`
//! (`python3 benches/numpy_observers.py --write golden/independent/observers-numpy.json`,
//! about 5 min).
//!
//! - **What is compared.** The observers' sign() switching amplifies
//!   last-bit differences after about 0.6 s, so the traces are compared
//!   pointwise only over t ≤ 0.5 s (η, ν at h = 1 ms). Beyond that, what the
//!   switching leaves stable, at h = 1e-3, 5e-4 and 2.5e-4, each crate run
//!   against the NumPy run at the same step: the settling times of ‖η_e‖∞
//!   and ‖σ_e‖∞ to 1e-2 and 1e-3 and the surface time of ‖s‖∞ to 1e-3 (the
//!   recorded sample after the last one at or above the level), the peak
//!   |τᵢ| over the recorded samples and over the first stage of every RK4
//!   step, and the estimation bands: max |estimateᵢ − trueᵢ| over recorded
//!   t ≥ 10 s and over the second half of the records (the report's band),
//!   the truth being d of (42) for the FTDO and Φ of (36) for the FTUO
//!   (`Sample::estimated_truth`).
//! - **Tolerances** ([`tolerance`]): three times the largest change that
//!   moving x(0), φ(0) or x_d(0) by one ulp (up and down: six probes, run by
//!   the NumPy script at each of the three steps) makes to the quantity,
//!   per axis, the largest over the three steps; at least one record
//!   interval (0.01 s) for a time, 1e-12 (plus 1e-12 relative) for a value.
//!   That is the measured round-off sensitivity, which is all that separates
//!   two implementations of the same RK4 recursion at the same step.
//! - **Why not the step dependence.** The issue suggested
//!   max(NumPy |X(h) − X(h/4)|, crate |X(h) − X(h/4)|) (+ 0.01 s for times).
//!   Measured, NumPy (crate) h vs h/4: bands 0.086 and 0.16 on axes 1, 2
//!   (the same to 1 %), 4.9e-3 (FTDO) and 9.9e-3 (FTUO) on axis 3; FTUO
//!   surface time 0.33 s (0.67, 0.35, 0.34 s: at h = 1 ms the chattering
//!   band of s, 0.79e-3 at t = 50 s, sits just under the 1e-3 level); FTUO
//!   peak |τ₃| 0.13 (0.13); FTDO peak |τ₃| 2.2e-3 (1.4e-3); settling times
//!   0 to 0.02 s (the same); the early trace 1.8e-3 (FTDO), 1.2e-3 (FTUO)
//!   (NumPy at h/4 against the crate at h). That compares the bands on axes
//!   1, 2 about 300 times more loosely than the two implementations'
//!   largest disagreement (5.5e-4), and the FTUO surface time, which they
//!   give alike at every step, within ±0.34 s; with it (NumPy's spread
//!   alone; the crate's exceeds it by at most 1.1 %, on three FTUO bands)
//!   6 of the 16 planted changes below pass: FTDO λ₂ axis 2 × 1.1,
//!   γ₃ × 1.1, λ₁ axis 3 × 1.01; FTUO β₃ × 1.1, λ₁ axis 2 × 1.1, λ₂ axis 3
//!   × 1.1. The other way round, FTDO peak |τ₃| over the recorded samples
//!   moves by 3.6e-3 under a one-ulp probe, more than its step spread. The
//!   step spread is printed beside each tolerance.
//! - **Measured agreement**: early trace 4.4e-16 (FTDO),
//!   3.7e-12 (FTUO); every settling and surface time the same at every step
//!   (the 4.4e-16 printed on 3.28 s, and 5.7e-14 on peak |τ₂| of the FTDO,
//!   are serde_json reading the JSON's 17-digit decimals one ulp off);
//!   peak |τ₁|, |τ₂| the same (their t = 0 values); peak |τ₃| within 1.7e-3; bands within 5.5e-4
//!   (FTUO axis 1, h = 1 ms), FTDO axis 3 exactly at every step.
//! - **What it catches** ([`planted_changes_are_caught`]): 10 % changes of
//!   single observer gains (β, λ₁, λ₂, γ on one axis), β₁ and β₂ swapped,
//!   a 1 % change of λ₁ on axis 3, and sign flips of one axis of d(t) and of
//!   the vessel's N_v, each run at h = 1 ms only. The narrowest catch is
//!   FTUO λ₂ axis 3 × 1.1: only its second-half band on axis 3 moves past
//!   its tolerance, by 5.2e-4 against 4.2e-4.

use asv_fixed_time::scenario::{DisturbanceSpec, Scenario};
use asv_fixed_time::sim::{Sample, SimConfig, Trace};
use serde_json::Value;

/// The two laws and the three steps, with the keys of the JSON file.
const LAWS: [&str; 2] = ["ftdo-ismc", "ftuo-ismc"];
const STEPS: [(f64, &str); 3] = [(1e-3, "0.001"), (5e-4, "0.0005"), (2.5e-4, "0.00025")];

/// One record interval: the resolution of a recorded time.
const RECORD_INTERVAL: f64 = 0.01;

/// The factor over the measured round-off sensitivity.
const NOISE_FACTOR: f64 = 3.0;

/// The quantities, in the JSON's names: the times (with their levels: ‖η_e‖∞,
/// ‖σ_e‖∞ of (20), ‖s‖∞ of (22)), then the per-axis values.
const TIMES: [(&str, &str, f64); 5] = [
    ("settling_eta", "1e-2", 1e-2),
    ("settling_eta", "1e-3", 1e-3),
    ("settling_sigma", "1e-2", 1e-2),
    ("settling_sigma", "1e-3", 1e-3),
    ("surface_time", "", 1e-3),
];
const VECTORS: [&str; 4] = [
    "peak_tau_recorded",
    "peak_tau_steps",
    "band_from_10s",
    "band_second_half",
];

/// The NumPy script's output, `golden/independent/observers-numpy.json`.
fn numpy() -> Value {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join("independent")
        .join("observers-numpy.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// The recorded time after the last recorded value at or above `level` (the
/// first time if none is; `None` if the last value is): the settling time
/// as the report defines it, written again here.
fn settling(t: &[f64], values: &[f64], level: f64) -> Option<f64> {
    match values.iter().rposition(|v| v.is_nan() || *v >= level) {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// One measured quantity: its name (with the axis for a vector), and
/// whether it is a time.
struct Quantity {
    name: String,
    key: String,
    axis: Option<usize>,
    time: bool,
}

/// Every compared quantity, in the order [`measure`] returns them.
fn quantities() -> Vec<Quantity> {
    let mut out = vec![];
    for (key, sub, _) in TIMES {
        let name = if sub.is_empty() {
            key.to_string()
        } else {
            format!("{key}.{sub}")
        };
        out.push(Quantity {
            name: name.clone(),
            key: name,
            axis: None,
            time: true,
        });
    }
    for key in VECTORS {
        for i in 0..3 {
            out.push(Quantity {
                name: format!("{key}[{}]", i + 1),
                key: key.to_string(),
                axis: Some(i),
                time: false,
            });
        }
    }
    out
}

/// The quantities of [`quantities`], measured on a crate trace.
fn measure(trace: &Trace) -> Vec<Option<f64>> {
    let p = &trace.samples;
    let t: Vec<f64> = p.iter().map(|s| s.t).collect();
    let norm = |f: fn(&Sample) -> f64| -> Vec<f64> { p.iter().map(f).collect() };
    let eta = norm(|s| s.eta_e.amax());
    let sigma = norm(|s| s.sigma_e.amax());
    let surface = norm(|s| s.s.amax());
    let mut out: Vec<Option<f64>> = TIMES
        .iter()
        .map(|&(key, _, level)| {
            let values = match key {
                "settling_eta" => &eta,
                "settling_sigma" => &sigma,
                _ => &surface,
            };
            settling(&t, values, level)
        })
        .collect();
    let error = |s: &Sample, i: usize| {
        let truth = s
            .estimated_truth(trace.estimate_kind)
            .expect("an observer law");
        (s.controller.estimate()[i] - truth[i]).abs()
    };
    let half = p.len() / 2;
    let from_10 = p.iter().position(|s| s.t >= 10.0 - 1e-9).unwrap();
    let max = |it: &mut dyn Iterator<Item = f64>| it.fold(0.0_f64, f64::max);
    for key in VECTORS {
        for i in 0..3 {
            out.push(Some(match key {
                "peak_tau_recorded" => max(&mut p.iter().map(|s| s.tau[i].abs())),
                "peak_tau_steps" => max(&mut trace.step_tau.iter().map(|v| v[i].abs())),
                "band_from_10s" => max(&mut p[from_10..].iter().map(|s| error(s, i))),
                _ => max(&mut p[half..].iter().map(|s| error(s, i))),
            }));
        }
    }
    out
}

/// A quantity's entry in one of the JSON's per-step objects: `steps` nests
/// the times (`settling_eta` → `1e-2`), `roundoff` and `spread` name them
/// flat (`settling_eta.1e-2`). `None` for a null.
fn entry(object: &Value, q: &Quantity) -> Option<f64> {
    let v = if object.get(&q.key).is_some() {
        &object[&q.key]
    } else {
        q.key.split('.').fold(object, |v, part| &v[part])
    };
    match q.axis {
        Some(i) => v[i].as_f64(),
        None => v.as_f64(),
    }
}

/// [`NOISE_FACTOR`] × the largest one-ulp change of `q` over the three
/// steps (the NumPy probes), at least one record interval for a time and
/// 1e-12 + 1e-12 |value| for a value.
fn tolerance(json: &Value, law: &str, q: &Quantity) -> f64 {
    let noise = STEPS
        .iter()
        .map(|(_, key)| {
            entry(&json[law]["roundoff"][key], q).unwrap_or_else(|| {
                panic!(
                    "{law} {}: a one-ulp probe changed whether it is defined",
                    q.name
                )
            })
        })
        .fold(0.0_f64, f64::max);
    let floor = if q.time {
        RECORD_INTERVAL + 1e-9
    } else {
        let scale = STEPS
            .iter()
            .filter_map(|(_, key)| entry(&json[law]["steps"][key], q))
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        1e-12 + 1e-12 * scale
    };
    (NOISE_FACTOR * noise).max(floor)
}

/// The scenario's run with RK4 step `step` (its own horizon and recording).
fn run(scenario: &Scenario, step: f64) -> Trace {
    scenario
        .run_with(&SimConfig {
            step,
            ..scenario.sim
        })
        .unwrap()
}

/// max |η, ν difference| over the NumPy early trace (t ≤ 0.5 s, h = 1 ms).
fn early_difference(trace: &Trace, json: &Value, law: &str) -> f64 {
    let early = &json[law]["early_trace"];
    let times = early["t"].as_array().unwrap();
    assert_eq!(times.len(), 51, "t = 0 .. 0.5 every 0.01 s");
    let mut worst = 0.0_f64;
    for (k, t) in times.iter().enumerate() {
        let p = &trace.samples[k];
        assert!((p.t - t.as_f64().unwrap()).abs() < 1e-9);
        for i in 0..3 {
            worst = worst.max((p.eta[i] - early["eta"][k][i].as_f64().unwrap()).abs());
            worst = worst.max((p.nu[i] - early["nu"][k][i].as_f64().unwrap()).abs());
        }
    }
    worst
}

/// The early-trace tolerance: [`NOISE_FACTOR`] × the largest change a
/// one-ulp probe makes to it at h = 1 ms, at least 1e-12.
fn early_tolerance(json: &Value, law: &str) -> f64 {
    let noise = json[law]["roundoff"][STEPS[0].1]["early_trace"]
        .as_f64()
        .unwrap();
    (NOISE_FACTOR * noise).max(1e-12)
}

/// Compares `trace` (the crate's run of `law` at the step of `key`) with
/// the NumPy run at the same step; returns one line per quantity and the
/// failures.
fn compare(trace: &Trace, json: &Value, law: &str, key: &str) -> (Vec<String>, Vec<String>) {
    let ours = measure(trace);
    let (mut lines, mut failures) = (vec![], vec![]);
    for (q, crate_value) in quantities().iter().zip(ours) {
        let numpy_value = entry(&json[law]["steps"][key], q);
        let tol = tolerance(json, law, q);
        let spread = entry(&json[law]["spread"]["h_h4"], q);
        let (diff, ok) = match (crate_value, numpy_value) {
            (Some(a), Some(b)) => ((a - b).abs(), (a - b).abs() <= tol),
            (None, None) => (0.0, true),
            _ => (f64::INFINITY, false),
        };
        let line = format!(
            "{law} h={key} {:<22} crate {crate_value:?} numpy {numpy_value:?} |diff| {diff:.2e} tol {tol:.2e} (NumPy step spread h vs h/4 {spread:?})",
            q.name
        );
        if !ok {
            failures.push(line.clone());
        }
        lines.push(line);
    }
    if key == STEPS[0].1 {
        let diff = early_difference(trace, json, law);
        let tol = early_tolerance(json, law);
        let line = format!(
            "{law} h={key} early trace (t <= 0.5 s) max |eta, nu diff| {diff:.2e} tol {tol:.2e}"
        );
        if diff.is_nan() || diff > tol {
            failures.push(line.clone());
        }
        lines.push(line);
    }
    (lines, failures)
}

/// The crate's two observer presets agree with the NumPy implementation at
/// h, h/2 and h/4, each quantity within its [`tolerance`]; also prints the
/// crate's own step dependence (h vs h/4).
#[test]
fn observer_runs_agree_with_an_independent_numpy_implementation() {
    let json = numpy();
    assert!(json["generated_by"]
        .as_str()
        .unwrap()
        .starts_with("python3 benches/numpy_observers.py --write"));
    let mut failures = vec![];
    for law in LAWS {
        let scenario = Scenario::preset(law).unwrap();
        let mut measured = vec![];
        for (step, key) in STEPS {
            let trace = run(&scenario, step);
            assert_eq!(trace.samples.len(), 5001, "0 to 50 s every 0.01 s");
            assert_eq!(
                json[law]["steps"][key]["records"].as_u64(),
                Some(5001),
                "{law} {key}"
            );
            let (lines, fails) = compare(&trace, &json, law, key);
            for line in lines {
                println!("{line}");
            }
            failures.extend(fails);
            measured.push(measure(&trace));
        }
        for (k, q) in quantities().iter().enumerate() {
            let spread = match (measured[0][k], measured[2][k]) {
                (Some(a), Some(b)) => format!("{:.2e}", (a - b).abs()),
                (a, b) => format!("{a:?} vs {b:?}"),
            };
            println!("{law} crate step spread h vs h/4 {:<22} {spread}", q.name);
        }
    }
    assert!(
        failures.is_empty(),
        "crate vs NumPy outside tolerance:\n{}",
        failures.join("\n")
    );
}

/// A change to a scenario, standing for a plausible bug.
type Planted = fn(&mut Scenario);

/// Changes that a wrong gain, a swapped index or a flipped sign in the
/// observer, the law or the model would make, each applied to a local copy
/// of the preset and run at h = 1 ms: the comparison must fail for every
/// one. Prints what caught each.
#[test]
fn planted_changes_are_caught() {
    fn gains(s: &mut Scenario) -> &mut asv_fixed_time::control::ObserverGains {
        s.law.paper_observer_mut().unwrap()
    }
    fn flip_d3(s: &mut Scenario) {
        if let DisturbanceSpec::Sinusoidal { amplitude, .. } = &mut s.disturbance {
            amplitude[2] = -amplitude[2];
        }
    }
    fn flip_phase1(s: &mut Scenario) {
        if let DisturbanceSpec::Sinusoidal { phase, .. } = &mut s.disturbance {
            phase[0] = -phase[0];
        }
    }
    let planted: [(&str, &str, Planted); 16] = [
        ("ftdo-ismc", "beta_2 x 1.1", |s| gains(s).beta[1] *= 1.1),
        ("ftdo-ismc", "beta_3 x 1.1", |s| gains(s).beta[2] *= 1.1),
        ("ftdo-ismc", "lambda_1 axis 1 x 1.1", |s| {
            gains(s).lambda_1[0] *= 1.1
        }),
        ("ftdo-ismc", "lambda_2 axis 2 x 1.1", |s| {
            gains(s).lambda_2[1] *= 1.1
        }),
        ("ftdo-ismc", "gamma_3 x 1.1", |s| gains(s).gamma[2] *= 1.1),
        ("ftdo-ismc", "beta_1, beta_2 swapped", |s| {
            gains(s).beta.swap(0, 1)
        }),
        ("ftdo-ismc", "lambda_1 axis 3 x 1.01", |s| {
            gains(s).lambda_1[2] *= 1.01
        }),
        ("ftdo-ismc", "d_3 sign flipped", flip_d3),
        ("ftdo-ismc", "N_v sign flipped", |s| {
            s.vessel.n_v = -s.vessel.n_v
        }),
        ("ftuo-ismc", "beta_1 x 1.1", |s| gains(s).beta[0] *= 1.1),
        ("ftuo-ismc", "beta_3 x 1.1", |s| gains(s).beta[2] *= 1.1),
        ("ftuo-ismc", "lambda_1 axis 2 x 1.1", |s| {
            gains(s).lambda_1[1] *= 1.1
        }),
        ("ftuo-ismc", "lambda_2 axis 3 x 1.1", |s| {
            gains(s).lambda_2[2] *= 1.1
        }),
        ("ftuo-ismc", "gamma_1 x 1.1", |s| gains(s).gamma[0] *= 1.1),
        ("ftuo-ismc", "phase of d_1 sign flipped", flip_phase1),
        ("ftuo-ismc", "N_v sign flipped", |s| {
            s.vessel.n_v = -s.vessel.n_v
        }),
    ];
    let json = numpy();
    let (step, key) = STEPS[0];
    let mut missed = vec![];
    for (law, what, plant) in planted {
        let mut scenario = Scenario::preset(law).unwrap();
        plant(&mut scenario);
        let (_, failures) = compare(&run(&scenario, step), &json, law, key);
        println!(
            "{law} {what}: {} quantities outside tolerance",
            failures.len()
        );
        for f in &failures {
            println!("    {f}");
        }
        if failures.is_empty() {
            missed.push(format!("{law} {what}"));
        }
    }
    assert!(missed.is_empty(), "not caught: {missed:?}");
}
