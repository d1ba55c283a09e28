//! The closed loop of Sections 4–5: surface dynamics (25), observers,
//! Lemma 1 from many decades, step halving and RK4's order; the guards:
//! tests/sim_guards.rs; limits, noise and the reference: tests/sim_inputs.rs.

use asv_fixed_time::control::*;
use asv_fixed_time::ode::{rk4_step, rk4_step_with};
use asv_fixed_time::scenario::{DisturbanceSpec, Scenario};
use asv_fixed_time::sim::*;
use nalgebra::{SVector, Vector2, Vector3};

use crate::common::*;

/// The scalar reaching dynamics ṡ = −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β of (25), solved
/// independently by the adaptive pair at tight tolerance.
fn reaching_solution(law: &ReachingLaw, s0: f64, t1: f64, dt: f64) -> Vec<f64> {
    let f = |_t: f64, s: &SVector<f64, 1>| {
        -law.term(&Vector3::new(s[0], 0.0, 0.0))
            .fixed_rows::<1>(0)
            .into_owned()
    };
    // atol 1e-10: below it the non-Lipschitz |s|^α at s = 0 stalls the error control.
    let tol = AdaptiveTolerances {
        rtol: 1e-12,
        atol: 1e-10,
        max_step: 1e-3,
        ..AdaptiveTolerances::default()
    };
    integrate_adaptive(f, 0.0, t1, SVector::<f64, 1>::new(s0), dt, tol)
        .unwrap()
        .y
        .iter()
        .map(|y| y[0])
        .collect()
}

#[test]
fn surface_follows_eq_25_under_ismc() {
    // Case 2 starts off the surface (s(0) = σ_e(0) ≠ 0): each sᵢ(t) of the closed
    // loop must be the solution of the scalar ODE (25) from sᵢ(0).
    let sc = with_horizon(preset("ismc-case2"), 3.0);
    let trace = sc.run().unwrap();
    let law = ReachingLaw::new(sc.reaching).unwrap();
    let s0 = trace.samples[0].s;
    assert!(
        s0.amax() > 1.0,
        "case 2 starts off the surface: s(0) = {s0}"
    );
    let mut worst = 0.0_f64;
    for axis in 0..2 {
        let exact = reaching_solution(&law, s0[axis], 3.0, 0.01);
        for (p, e) in trace.samples.iter().zip(&exact) {
            worst = worst.max((p.s[axis] - e).abs());
        }
    }
    // RK4 at 1 ms on the non-Lipschitz |s|^0.5 term: measured 2.6e-7.
    assert!(worst < 1e-6, "max |s_closed_loop − s_exact| = {worst:e}");
    // And at every recorded point ṡ from the right-hand side is (25) to rounding.
    for p in &trace.samples {
        let expected = -law.term(&p.s);
        assert!(
            (p.s_dot - expected).amax() <= 1e-9 * (1.0 + expected.amax()),
            "t = {}: ṡ = {} vs {}",
            p.t,
            p.s_dot,
            expected
        );
    }
}

#[test]
fn surface_follows_eq_32_and_40_under_the_observer_laws() {
    // ṡ = (x − x̂) − ξ₁⌈s⌋^α − ξ₂⌈s⌋^β, eqs. (32) and (40), at every recorded
    // point of the paper's runs; the Lyapunov identity (33)/(41) with it.
    for name in ["ftdo-ismc", "ftuo-ismc"] {
        let sc = preset(name);
        let sc = with_horizon(sc, 10.0);
        let trace = sc.run().unwrap();
        let law = ReachingLaw::new(sc.reaching).unwrap();
        for p in &trace.samples {
            let error = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate();
            let expected = error - law.term(&p.s);
            assert!(
                (p.s_dot - expected).amax() <= 1e-9 * (1.0 + expected.amax()),
                "{name} t = {}: ṡ = {} vs {}",
                p.t,
                p.s_dot,
                expected
            );
        }
        for point in lyapunov_monitor(&trace, &law) {
            let rhs = point.reaching_rate + point.estimation_term;
            assert!(
                (point.v_dot - rhs).abs() <= 1e-9 * (1.0 + rhs.abs()),
                "{name}: {point:?}"
            );
        }
    }
}

#[test]
fn ftdo_without_disturbance_stays_near_zero_and_surface_follows_eq_25() {
    // With d ≡ 0 the FTDO starts at its equilibrium (χ₀ = 0, d̂ = 0). In exact
    // arithmetic it stays there; in floating point σ_e − χ picks up rounding,
    // sign(χ₀) switches and d̂ random-walks in steps of βᵢh. Measured: |d̂| ≤ 1.5e-3
    // over 10 s at h = 1 ms, below one switching step β₁h = 9e-3.
    let sc = Scenario {
        law: asv_fixed_time::scenario::LawSpec::FtdoIsmc(ObserverLaw::Paper(
            ObserverGains::section_5_2(),
        )),
        disturbance: DisturbanceSpec::None,
        ..preset("ismc-case2")
    };
    let sc = with_horizon(sc, 10.0);
    let trace = sc.run().unwrap();
    let law = ReachingLaw::new(sc.reaching).unwrap();
    let switching_step = 9.0 * sc.sim.step;
    let worst_estimate = trace
        .samples
        .iter()
        .map(|p| p.controller.estimate().amax())
        .fold(0.0, f64::max);
    assert!(
        worst_estimate < switching_step,
        "d̂ drifted to {worst_estimate:e} with d = 0"
    );
    for p in &trace.samples {
        let expected = -law.term(&p.s);
        assert!(
            (p.s_dot - expected).amax() <= switching_step,
            "t = {}: ṡ = {} vs (25) {}",
            p.t,
            p.s_dot,
            expected
        );
    }
}

/// Per-axis post-convergence band of |x − x̂| over t ∈ [10 s, horizon].
fn estimation_band(trace: &Trace) -> [f64; 3] {
    let mut band = [0.0_f64; 3];
    for p in trace.samples.iter().filter(|p| p.t >= 10.0) {
        let err = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate();
        for i in 0..3 {
            band[i] = band[i].max(err[i].abs());
        }
    }
    band
}

#[test]
fn observers_converge_to_a_band_that_shrinks_with_the_step() {
    // Measured bands (|x − x̂| after 10 s, per axis) at h = 1 ms:
    // FTDO [0.167, 0.332, 0.0065], FTUO [0.163, 0.335, 0.0126]; on halving the step
    // axes 1–2 (γ = 0.3) shrink by ≈ 2^0.5, axis 3 (γ = 0.8 or 0.6) by ≈ 2.
    // The order is the mean log₂ ratio over h, h/2, h/4: the band is a maximum
    // of a chattering signal, so one ratio alone scatters by ±0.2 (FTUO axis 3:
    // 1.19 then 1.03 after the fast powers of `scalar` moved the last bits).
    for (name, stated) in [
        ("ftdo-ismc", [0.2, 0.4, 0.01]),
        ("ftuo-ismc", [0.2, 0.4, 0.02]),
    ] {
        let sc = preset(name);
        let runs: Vec<Trace> = [1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&step| {
                sc.run_with(&SimConfig {
                    step,
                    horizon: 30.0,
                    ..sc.sim
                })
                .unwrap()
            })
            .collect();
        let coarse = &runs[0];
        let bands: Vec<[f64; 3]> = runs.iter().map(estimation_band).collect();
        let (b1, b4) = (bands[0], bands[2]);
        for i in 0..3 {
            assert!(
                b1[i] < stated[i],
                "{name} axis {i}: band {} ≥ stated {}",
                b1[i],
                stated[i]
            );
            let order = (b1[i] / b4[i]).log2() / 2.0;
            let expected = if i < 2 { 0.5 } else { 1.0 };
            assert!(
                (order - expected).abs() < 0.15,
                "{name} axis {i}: band order {order} (bands {} → {} → {})",
                b1[i],
                bands[1][i],
                b4[i]
            );
        }
        // Before convergence the error is the full disturbance: d(0) or Φ(0).
        let first = &coarse.samples[0];
        assert!(
            (first.estimated_truth(coarse.estimate_kind).unwrap() - first.controller.estimate())
                .amax()
                > 2.0
        );
    }
}

#[test]
fn lemma1_converges_from_many_decades_with_the_adaptive_pair() {
    // ẋ₁ = x₂, ẋ₂ = −u(x₁, x₂) from |x(0)| = 1e-3 … 1e4 along four directions.
    // Measured settling times to |x|∞ < 1e-6 (direction (1, 0)): 0.83 s at 1e-3,
    // 5.1 s at 1, 8.05 s at 1e2, 8.93 s at 1e4; each decade adds less than the
    // one before (ratio ≈ 0.55 ≈ 10^(−κ∞), κ∞ = (1−ϱ)/(2−ϱ)), so the time stays
    // bounded as the initial state grows: fixed time, as Lemma 1 claims.
    let law = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    let tolerances = AdaptiveTolerances {
        rtol: 1e-8,
        atol: 1e-12,
        max_step: 0.01,
        ..AdaptiveTolerances::default()
    };
    let mut worst: f64 = 0.0;
    for dir in [
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(1.0, -1.0),
        Vector2::new(-1.0, -1.0),
    ] {
        let mut times = Vec::new();
        for decade in -3..=4 {
            let x0 = dir * 10f64.powi(decade);
            let f = |_t: f64, x: &SVector<f64, 2>| Vector2::new(x[1], -law.scalar(x[0], x[1]));
            let sol = integrate_adaptive(f, 0.0, 12.0, x0, 0.01, tolerances).unwrap();
            let norms: Vec<f64> = sol.y.iter().map(|y| y.amax()).collect();
            let t = settling_time(&sol.t, &norms, 1e-6).unwrap_or_else(|| {
                panic!(
                    "x0 = {:?}: not settled by 12 s (final {:e})",
                    x0.as_slice(),
                    norms.last().unwrap()
                )
            });
            times.push(t);
            worst = worst.max(t);
        }
        let increments: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // From |x0| = 10 on, every decade adds less than the last (for x0 along
        // (0, 1) the increments still grow up to |x0| = 10: 0.34, 0.71, 1.40, 2.06, 1.89, 1.16, 0.63 s).
        for w in increments[4..].windows(2) {
            assert!(
                w[1] < 0.8 * w[0],
                "direction {:?}: increments {increments:?} do not shrink",
                dir.as_slice()
            );
        }
    }
    assert!(worst < 9.5, "worst settling time {worst}");
}

#[test]
fn step_halving_traces_agree() {
    // Max |Δη|, |Δν| between runs at h and h/2 over 50 s. Measured at 1 ms:
    // ISMC case 2: 5.7e-6 (observed order ≈ 1.6–1.9, not 4: |·|^a with a < 1
    // is not smooth at 0); FTDO-ISMC: 1.7e-3 (order ≈ 0.7: the sign switching).
    for (name, tolerance) in [("ismc-case2", 2e-5), ("ftdo-ismc", 5e-3)] {
        let sc = preset(name);
        let runs: Vec<Trace> = [1e-3, 5e-4, 2.5e-4]
            .iter()
            .map(|&h| sc.run_with(&SimConfig { step: h, ..sc.sim }).unwrap())
            .collect();
        let diff = |a: &Trace, b: &Trace| {
            a.samples
                .iter()
                .zip(&b.samples)
                .map(|(p, q)| (p.eta - q.eta).amax().max((p.nu - q.nu).amax()))
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (diff(&runs[0], &runs[1]), diff(&runs[1], &runs[2]));
        let order = (e1 / e2).log2();
        println!(
            "{name}: |x_h − x_h/2| = {e1:e}, |x_h/2 − x_h/4| = {e2:e}, observed order {order:.2}"
        );
        assert!(
            e1 < tolerance,
            "{name}: step-halving difference {e1:e} ≥ {tolerance:e}"
        );
        assert!(
            e2 < e1,
            "{name}: halving the step again did not reduce the difference ({e1:e} → {e2:e})"
        );
        // The observed order, asserted: RK4's 4 is not reachable here (|·|^a,
        // a < 1, and sign() are not smooth at 0), but convergence must stay above
        // first order for the ISMC (Hölder-continuous right-hand side, measured
        // 1.6–1.9) and above ½ for the sign() observers (measured ≈ 0.7), the
        // order of a first-order method at a discontinuity. These are floors
        // the measured orders clear, not predictions; RK4's own order is
        // asserted on a smooth problem below.
        let minimum = if name.starts_with("ismc") { 1.0 } else { 0.5 };
        assert!(
            order > minimum,
            "{name}: observed order {order:.2} <= {minimum}"
        );
    }
}

#[test]
fn the_stage_memo_gives_the_plain_values_twice_a_step() {
    // ẋ = −x + cos(3t) over 1000 steps of t += h, once with cos at every
    // stage and once through the memo: the same state bit for bit, with
    // 2 evaluations a step (+1 for the first), not 4. Catches a memo that
    // answers for a nearby time, keeps a stale value, or misses the stage-4
    // to next-step reuse.
    use asv_fixed_time::ode::StageMemo;
    let calls = std::cell::Cell::new(0usize);
    let memo = StageMemo::new(|t: f64| {
        calls.set(calls.get() + 1);
        (3.0 * t).cos()
    });
    let plain = |t: f64, x: &SVector<f64, 1>| -x + SVector::<f64, 1>::new((3.0 * t).cos());
    let cached = |t: f64, x: &SVector<f64, 1>| -x + SVector::<f64, 1>::new(memo.at(t));
    let (h, n) = (0.01, 1000);
    let (mut t, mut a, mut b) = (
        0.0_f64,
        SVector::<f64, 1>::new(1.0),
        SVector::<f64, 1>::new(1.0),
    );
    for _ in 0..n {
        a = rk4_step(plain, t, &a, h);
        b = rk4_step(cached, t, &b, h);
        assert_eq!(a[0].to_bits(), b[0].to_bits(), "t = {t}");
        t += h;
    }
    assert_eq!(calls.get(), 2 * n + 1);
    // A time one ulp away is another time: it is evaluated, and so is the
    // way back (cos may round both to one value, so the count decides).
    memo.at(t);
    let before = calls.get();
    memo.at(f64::from_bits(t.to_bits() + 1));
    memo.at(t);
    assert_eq!(calls.get(), before + 2);
}

#[test]
fn rk4_has_order_four_on_a_smooth_problem() {
    // ẋ = cos(t)·x, x(0) = 1: x(t) = exp(sin t), smooth and non-autonomous, so
    // a stage evaluated at the wrong time loses the order. Steps 0.2/2^k over
    // [0, 4]; observed order = mean log2 of successive error ratios
    // (DiffEqDevTools-style), asserted within 0.2 of 4.
    let f = |t: f64, x: &SVector<f64, 1>| x * t.cos();
    let errors: Vec<f64> = (0..5)
        .map(|k| {
            let h = 0.2 / 2f64.powi(k);
            let n = (4.0 / h).round() as usize;
            let mut x = SVector::<f64, 1>::new(1.0);
            for i in 0..n {
                x = rk4_step(f, i as f64 * h, &x, h);
            }
            (x[0] - 4f64.sin().exp()).abs()
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    let mean = orders.iter().sum::<f64>() / orders.len() as f64;
    println!("rk4: errors {errors:?}, orders {orders:.3?}, mean {mean:.3}");
    assert!(
        (mean - 4.0).abs() < 0.2,
        "observed order {mean} (errors {errors:?})"
    );
    // The first-stage output is f at (t, x) itself, not at a later stage.
    let g = |t: f64, x: &SVector<f64, 1>| (x * t.cos(), t);
    let (_, first) = rk4_step_with(g, 0.3, &SVector::<f64, 1>::new(1.0), 0.1);
    assert_eq!(first, 0.3);
}

#[test]
fn three_laws_track_case_1() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let trace = preset(name).run().unwrap();
        let late = trace.samples.iter().filter(|p| p.t >= 10.0);
        let worst = late.map(|p| p.eta_e.amax()).fold(0.0, f64::max);
        assert!(worst < 1e-4, "{name}: max |η_e| after 10 s = {worst:e}");
    }
}

/// `ClosedLoop::step` evaluates τ_d and d once for RK4's two mid stages;
/// it must equal plain RK4 over `rhs` bit for bit on a run where both vary
/// with t (FTDO-ISMC of 5.2): catches a cache that hands a stage the forcing
/// of another time.
#[test]
fn the_shared_mid_stage_forcing_changes_no_bit() {
    let sc = Scenario::preset("ftdo-ismc").unwrap();
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let mut x = cl.initial_state(&sc.initial, &Sensor::Exact);
    let mut y = x;
    let h = 1e-3;
    for k in 0..2000 {
        let t = 0.37 + k as f64 * h;
        x = cl.step(t, &x, h);
        y = rk4_step(|t, x| cl.rhs(t, x, &Sensor::Exact).0, t, &y, h);
        assert_eq!(x, y, "step {k}");
    }
}
