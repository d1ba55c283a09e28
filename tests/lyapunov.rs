//! The Lyapunov inequality (27), corrected (errata: (27)'s exponents), as an
//! assertion that can fail:
//!
//! V̇ᵢ ≤ −2^((α+1)/2) ξ₁ Vᵢ^((α+1)/2) − 2^((β+1)/2) ξ₂ Vᵢ^((β+1)/2),  Vᵢ = sᵢ²/2,
//!
//! per component, with the right-hand side written out here (not the
//! library's `lyapunov_rate`), V̇ᵢ = sᵢṡᵢ from the closed-loop right-hand
//! side at random states and random, unequal gains (so a ξ₁ ↔ ξ₂ or α ↔ β
//! swap, invisible with the paper's ξ₁ = ξ₂, fails), and along the golden
//! trace of the one run with a reaching phase (5.1 case 2). For the observer
//! laws, (33)/(41): V̇ᵢ = sᵢ(xᵢ − x̂ᵢ) − (the same), with x − x̂ taken from the
//! plant's own d or Φ, so V̇ᵢ ≤ −(27)ᵢ + |sᵢ||xᵢ − x̂ᵢ| pointwise.

use asv_fixed_time::bounds::exact_reaching_time;
use asv_fixed_time::control::ReachingGains;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::{ClosedLoopState, Sample};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::*;

/// −2^((α+1)/2) ξ₁ V^((α+1)/2) − 2^((β+1)/2) ξ₂ V^((β+1)/2), the corrected (27).
fn corrected_27(g: &ReachingGains, v: f64) -> f64 {
    let p = (g.alpha + 1.0) / 2.0;
    let q = (g.beta + 1.0) / 2.0;
    -(2f64.powf(p) * g.xi_1 * v.powf(p)) - 2f64.powf(q) * g.xi_2 * v.powf(q)
}

/// (27) as printed: −2^(α+½) ξ₁ V^(α+½) − 2^(β+½) ξ₂ V^(β+1).
fn printed_27(g: &ReachingGains, v: f64) -> f64 {
    -(2f64.powf(g.alpha + 0.5) * g.xi_1 * v.powf(g.alpha + 0.5))
        - 2f64.powf(g.beta + 0.5) * g.xi_2 * v.powf(g.beta + 1.0)
}

fn reaching_gains() -> impl Strategy<Value = ReachingGains> {
    (0.2_f64..8.0, 0.2_f64..8.0, 0.05_f64..0.95, 1.1_f64..3.5).prop_map(
        |(xi_1, xi_2, alpha, beta)| ReachingGains {
            xi_1,
            xi_2,
            alpha,
            beta,
        },
    )
}

/// A component of s with magnitude log-uniform in [1e-3, 1e2], either sign.
fn surface_component() -> impl Strategy<Value = f64> {
    (-3.0_f64..2.0, any::<bool>()).prop_map(|(e, neg)| if neg { -1.0 } else { 1.0 } * 10f64.powf(e))
}

/// The closed loop of `run` with reaching gains `g`, sampled at a state with
/// η, ν, η_d, ν_d drawn by the caller and z chosen so that s = `s`;
/// `observer` sets the observer state and estimate (observer laws only).
fn sample_at(
    run: &str,
    g: ReachingGains,
    state: [Vector3<f64>; 4],
    s: Vector3<f64>,
    observer: [Vector3<f64>; 2],
    t: f64,
) -> Sample {
    let mut sc = Scenario::preset(run).unwrap();
    sc.reaching = g;
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let mut x = ClosedLoopState::zeros();
    for (k, v) in state.iter().enumerate() {
        x.fixed_rows_mut::<3>(3 * k).copy_from(v);
    }
    // s = σ_e + z: pick z from the wanted s (σ_e written out with cos/sin).
    let earth = |phi: f64, nu: &Vector3<f64>| {
        Vector3::new(
            phi.cos() * nu[0] - phi.sin() * nu[1],
            phi.sin() * nu[0] + phi.cos() * nu[1],
            nu[2],
        )
    };
    let sigma_e = earth(state[0][2], &state[1]) - earth(state[2][2], &state[3]);
    x.fixed_rows_mut::<3>(12).copy_from(&(s - sigma_e));
    x.fixed_rows_mut::<3>(15).copy_from(&observer[0]);
    x.fixed_rows_mut::<3>(18).copy_from(&observer[1]);
    let p = cl.sample(t, &x);
    assert!(
        (p.s - s).amax() <= 1e-12 * (1.0 + s.amax()),
        "s = {} vs {s}",
        p.s
    );
    p
}

fn states() -> impl Strategy<Value = [Vector3<f64>; 4]> {
    (vector(5.0), velocity(), vector(5.0), vector(1.5))
        .prop_map(|(eta, nu, eta_d, nu_d)| [eta, nu, eta_d, nu_d])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn ismc_satisfies_27_per_component_at_random_states_and_gains(
        g in reaching_gains(),
        state in states(),
        s in (surface_component(), surface_component(), surface_component()),
        t in 0.0_f64..50.0,
    ) {
        let s = Vector3::new(s.0, s.1, s.2);
        let p = sample_at("ismc-case2", g, state, s, [Vector3::zeros(); 2], t);
        for i in 0..3 {
            let v = s[i] * s[i] / 2.0;
            let v_dot = s[i] * p.s_dot[i];
            let rhs = corrected_27(&g, v);
            // Equality in exact arithmetic (ṡ = (25)); the closed loop computes
            // ṡ as a sum of terms of size ‖M⁻¹τ‖ ≲ |τ|/25 that cancel: 1e-11
            // (1 + |τ|/10) absolute on ṡ, about 1e4 × the rounding of those terms.
            let tol = 1e-11 * s[i].abs() * (1.0 + p.tau.amax() / 10.0);
            prop_assert!(v_dot <= rhs + tol, "axis {i}: V̇ = {v_dot:e} > (27) = {rhs:e}");
            prop_assert!((v_dot - rhs).abs() <= tol, "axis {i}: V̇ = {v_dot:e} vs (27) = {rhs:e}");
        }
    }

    #[test]
    fn observer_laws_satisfy_33_and_41_per_component(
        g in reaching_gains(),
        state in states(),
        s in (surface_component(), surface_component(), surface_component()),
        chi in vector(3.0),
        estimate in vector(10.0),
        t in 0.0_f64..50.0,
        ftuo in any::<bool>(),
    ) {
        let run = if ftuo { "ftuo-ismc" } else { "ftdo-ismc" };
        let s = Vector3::new(s.0, s.1, s.2);
        let p = sample_at(run, g, state, s, [chi, estimate], t);
        // x − x̂: the plant's own d(t) (FTDO) or Φ of (36) from the plant's C, D
        // (FTUO, whose law knows only M), minus the law's estimate.
        let truth = if ftuo { p.lumped_disturbance } else { p.disturbance };
        let e = truth - estimate;
        for i in 0..3 {
            let v = s[i] * s[i] / 2.0;
            let v_dot = s[i] * p.s_dot[i];
            let rhs = corrected_27(&g, v) + s[i] * e[i];
            let tol = 1e-11 * s[i].abs() * (1.0 + p.tau.amax() / 10.0);
            prop_assert!((v_dot - rhs).abs() <= tol, "{run} axis {i}: V̇ = {v_dot:e} vs (33)/(41) = {rhs:e}");
            prop_assert!(v_dot <= corrected_27(&g, v) + s[i].abs() * e[i].abs() + tol);
        }
    }
}

#[test]
fn printed_27_and_its_vector_form_fail_where_the_corrected_form_holds() {
    // Errata (27): the printed exponents. At |s| = 10 with the 5.1 gains the
    // law's V̇ = −ξ₁|s|^(α+1) − ξ₂|s|^(β+1) is far above the printed bound.
    let g = Scenario::preset("ismc-case2").unwrap().reaching;
    let v_dot =
        |s: f64| -(g.xi_1 * s.abs().powf(g.alpha + 1.0)) - g.xi_2 * s.abs().powf(g.beta + 1.0);
    let mut printed_fails = 0;
    for k in -30..=20 {
        let s = 10f64.powf(k as f64 / 10.0);
        let v = s * s / 2.0;
        assert!(
            (v_dot(s) - corrected_27(&g, v)).abs() <= 1e-12 * v_dot(s).abs(),
            "corrected (27) at s = {s}"
        );
        if v_dot(s) > printed_27(&g, v) {
            printed_fails += 1;
        }
    }
    assert!(printed_fails > 0, "the printed (27) never fails");
    // The bound on V = ½sᵀs of the whole vector (errata (27), vector form):
    // at s = c(1, 1, 1) the β term of V̇ is 3c^(β+1) but the bound asks
    // 3^((β+1)/2) c^(β+1): it fails for β > 1 and large c.
    let c = 10.0;
    let v = 1.5 * c * c;
    let v_dot_vector = 3.0 * v_dot(c);
    assert!(
        v_dot_vector > corrected_27(&g, v),
        "vector V̇ = {v_dot_vector} ≤ {}",
        corrected_27(&g, v)
    );
}

#[test]
fn the_golden_reaching_phase_follows_the_comparison_system() {
    // Along 5.1 case 2, the only run with a reaching phase: under (27) the
    // time-to-go T(|sᵢ|) = ∫₀^|sᵢ| ds/(ξ₁s^α + ξ₂s^β) (quadrature,
    // `bounds::exact_reaching_time`) falls at least at rate 1; the ISMC makes
    // (27) an equality, so it falls at rate exactly 1. Checked between
    // consecutive golden samples while |sᵢ| is above 1e-3 at both.
    let sc = Scenario::preset("ismc-case2").unwrap();
    let g = sc.reaching;
    let rows = golden_rows("ismc-case2");
    let mut checked = 0;
    let mut worst = 0.0_f64;
    for w in rows.windows(2) {
        for i in 0..3 {
            let (a, b) = (w[0].s()[i].abs(), w[1].s()[i].abs());
            if a < 1e-3 || b < 1e-3 {
                continue;
            }
            let fall = exact_reaching_time(&g, a) - exact_reaching_time(&g, b);
            let dt = w[1].t - w[0].t;
            // (27) as an inequality: the time-to-go falls by at least dt.
            assert!(
                fall >= dt - 1e-6,
                "axis {i}, t = {}: time-to-go fell {fall} < {dt}",
                w[0].t
            );
            worst = worst.max((fall - dt).abs());
            checked += 1;
        }
    }
    println!("ismc-case2: {checked} intervals, max |fall − Δt| = {worst:e}");
    assert!(
        checked >= 5,
        "only {checked} intervals in the reaching phase"
    );
    assert!(worst < 1e-8, "max |fall − Δt| = {worst:e}");
}

#[test]
fn the_observer_runs_satisfy_the_identity_with_the_recorded_estimation_error() {
    // Along the paper's 5.2 and 5.3 runs (full resolution): V̇ᵢ = sᵢeᵢ − ξ₁|sᵢ|^(α+1)
    // − ξ₂|sᵢ|^(β+1) with eᵢ = xᵢ − x̂ᵢ recorded, and the pointwise inequality.
    // Nothing here uses the band or t_obs: the bound is the recorded |eᵢ| itself.
    for run in ["ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(run).unwrap();
        let g = sc.reaching;
        let trace = sc
            .run_with(&asv_fixed_time::sim::SimConfig {
                horizon: 20.0,
                ..sc.sim
            })
            .unwrap();
        for p in &trace.samples {
            let e = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate;
            for i in 0..3 {
                let s = p.s[i];
                let v_dot = s * p.s_dot[i];
                let base = corrected_27(&g, s * s / 2.0);
                let tol = 1e-11 * s.abs() * (1.0 + p.tau.amax() / 10.0);
                assert!(
                    (v_dot - (base + s * e[i])).abs() <= tol,
                    "{run} t = {} axis {i}: V̇ = {v_dot:e}, (33)/(41) = {:e}",
                    p.t,
                    base + s * e[i]
                );
                assert!(v_dot <= base + s.abs() * e[i].abs() + tol);
            }
        }
    }
}

#[test]
fn the_lyapunov_monitor_reports_v_its_rate_and_the_estimation_term() {
    // The public monitor of (26)–(27), (33), (41), field by field against the
    // recorded samples, with the formulas written out here.
    use asv_fixed_time::control::ReachingLaw;
    use asv_fixed_time::sim::lyapunov_monitor;
    for run in ["ismc-case2", "ftdo-ismc"] {
        let sc = Scenario::preset(run).unwrap();
        let g = sc.reaching;
        let trace = sc
            .run_with(&asv_fixed_time::sim::SimConfig {
                horizon: 2.0,
                ..sc.sim
            })
            .unwrap();
        let points = lyapunov_monitor(&trace, &ReachingLaw::new(g).unwrap());
        assert_eq!(points.len(), trace.samples.len());
        for (m, p) in points.iter().zip(&trace.samples) {
            let v = 0.5 * (p.s[0] * p.s[0] + p.s[1] * p.s[1] + p.s[2] * p.s[2]);
            let rate: f64 = (0..3)
                .map(|i| {
                    -g.xi_1 * p.s[i].abs().powf(g.alpha + 1.0)
                        - g.xi_2 * p.s[i].abs().powf(g.beta + 1.0)
                })
                .sum();
            let unmatched = match p.estimated_truth(trace.estimate_kind) {
                Some(truth) => truth - p.controller.estimate,
                None => p.disturbance,
            };
            let scale = 1e-12 * (1.0 + v + rate.abs());
            assert_eq!(m.t, p.t);
            assert!(
                (m.v - v).abs() <= scale,
                "{run} t = {}: V = {} vs {v}",
                p.t,
                m.v
            );
            assert!((m.v_dot - p.s.dot(&p.s_dot)).abs() <= scale);
            assert!(
                (m.reaching_rate - rate).abs() <= scale,
                "{run}: rate {} vs {rate}",
                m.reaching_rate
            );
            assert!((m.estimation_term - p.s.dot(&unmatched)).abs() <= scale);
        }
        // Not vacuous: V is not identically 0 along these runs.
        assert!(points.iter().any(|m| m.v > 1e-6), "{run}");
    }
}
