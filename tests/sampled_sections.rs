//! Sections 5.2 and 5.3 under a caller's sampled loop: the library's loop
//! against one written here, and the sampling rates at which tracking holds.

use asv_fixed_time::control::*;
use nalgebra::SVector;

/// Section 5.2 or 5.3 (or its uniform-observer rerun) under a caller's loop
/// at `rate` Hz: the law sampled with τ held, the plant and the reference
/// integrated by RK4 at 1 ms. Returns (settle |η_e|∞ to 1e-2, to 1e-3, max
/// |η_e|∞ over 40–50 s, peak |τ|∞).
fn sampled_run(name: &str, rate: f64) -> (Option<f64>, Option<f64>, f64, f64) {
    let (a, b, c, d, _) = sampled_run_with_thrust(name, rate, 50.0);
    (a, b, c, d)
}

/// The library's sampled loop (`sim::run_sampled`) against this file's own
/// loop (written independently, above): the same τ at every sample, bit for
/// bit. Catches a sub-step of the wrong length, d(t) at the wrong time, the
/// desired state advanced before it is read, or τ recorded before the limit.
#[test]
fn the_library_sampled_loop_equals_the_hand_written_one() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::SampledConfig;
    for (name, rate) in [
        ("ftdo-ismc", 50.0),
        ("ftuo-ismc", 100.0),
        ("ismc-case1", 20.0),
    ] {
        let (.., own) = sampled_run_with_thrust(name, rate, 5.0);
        let lib = Scenario::preset(name)
            .unwrap()
            .run_sampled(
                None,
                &SampledConfig {
                    rate,
                    plant_step: 1e-3,
                    horizon: 5.0,
                    divergence_bound: 1e6,
                    timing: asv_fixed_time::control::Timing::Immediate,
                    clock: asv_fixed_time::sim::SampleClock::Multiples,
                },
            )
            .unwrap();
        assert_eq!(lib.tau.len(), own.len(), "{name}");
        assert_eq!(lib.tau, own, "{name} at {rate} Hz");
    }
}

fn sampled_run_with_thrust(
    name: &str,
    rate: f64,
    horizon: f64,
) -> (Option<f64>, Option<f64>, f64, f64, Vec<[f64; 3]>) {
    use asv_fixed_time::scenario::Scenario;
    let sc = Scenario::preset(name).unwrap();
    let built = sc.build().unwrap();
    let period = 1.0 / rate;
    let mut law = SampledController::new(built.controller.as_ref(), 1e-3).unwrap();
    let ic = sc.initial;
    let mut reference = crate::common::scenario_reference(&sc, &built);
    let mut x = SVector::<f64, 6>::from_iterator(ic.eta.iter().chain(&ic.nu).copied());
    let substeps = (period / 1e-3).round() as usize;
    let h = period / substeps as f64;
    let mut desired = reference.desired();
    let (mut last_above_2, mut last_above_3, mut late, mut peak) = (0.0, 0.0, 0.0_f64, 0.0_f64);
    let samples = (horizon * rate).round() as usize;
    let mut thrusts = Vec::with_capacity(samples);
    for k in 0..samples {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let err = (y.eta - desired.eta()).amax();
        if err >= 1e-2 {
            last_above_2 = t + period;
        }
        if err >= 1e-3 {
            last_above_3 = t + period;
        }
        if t >= 40.0 {
            late = late.max(err);
        }
        let tau = law.step(period, &y, &desired).unwrap();
        thrusts.push([tau[0], tau[1], tau[2]]);
        peak = peak.max(tau.amax());
        x = crate::common::plant_over(&built, &tau, t, x, h, substeps);
        desired = reference.advance(period).unwrap();
    }
    let settled = |t: f64| (t < horizon - 1.0).then_some(t);
    (
        settled(last_above_2),
        settled(last_above_3),
        late,
        peak,
        thrusts,
    )
}

#[test]
fn sampling_rates_of_sections_5_2_and_5_3() {
    // Measured (printed; README "Embedding"): tracking at 1000, 100, 50 and
    // 10 Hz. Asserted: at 1000 Hz the sampled loop settles to 1e-3 within
    // 0.1 s of the simulator's continuous run (4.33 s for 5.2, 3.28 s for
    // 5.3, from the golden traces), a second code path for the same law.
    let fmt = |t: Option<f64>| t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into());
    println!(
        "run                rate (Hz)   settle 1e-2 / 1e-3 (s)   max |eta_e| 40-50 s   peak |tau|"
    );
    for (name, continuous) in [
        ("ftdo-ismc", 4.33),
        ("ftuo-ismc", 3.28),
        ("ftdo-ismc-uniform", 4.33),
        ("ftuo-ismc-uniform", 3.28),
    ] {
        for rate in [1000.0, 100.0, 50.0, 10.0] {
            let (a, b, late, peak) = sampled_run(name, rate);
            println!(
                "{name:18} {rate:9.0}   {:>8} / {:>8}   {late:18.2e}   {peak:8.1}",
                fmt(a),
                fmt(b)
            );
            if rate == 1000.0 {
                let t = b.expect("settles at 1000 Hz");
                assert!(
                    (t - continuous).abs() < 0.1,
                    "{name} at 1000 Hz: {t} s vs {continuous} s"
                );
            }
        }
    }
}
