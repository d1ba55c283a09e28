//! The Lyapunov inequalities of Theorems 1–3 as assertions that can fail,
//! with V and V̇ computed here, independently of the crate's monitor and of
//! the ṡ the simulator records (except in the one test along the observer
//! runs, which says so): Vᵢ = sᵢ²/2 with s = R(φ)ν − R(φ_d)ν_d + z of (22)
//! written out from the closed-loop state (its documented layout), and V̇ᵢ
//! by automatic differentiation (num-dual) of Vᵢ along the closed loop's own
//! right-hand side, V̇ᵢ = ∇Vᵢ · f(x). Theorem 1 (ISMC) and the corrected (27)
//! (errata: (27)'s exponents):
//!
//! V̇ᵢ ≤ −2^((α+1)/2) ξ₁ Vᵢ^((α+1)/2) − 2^((β+1)/2) ξ₂ Vᵢ^((β+1)/2),
//!
//! per component, the right-hand side written out here (not the library's
//! `lyapunov_rate`), at random states and random, unequal gains (so a
//! ξ₁ ↔ ξ₂ or α ↔ β swap, invisible with the paper's ξ₁ = ξ₂, fails), and
//! along the golden trace of the one run with a reaching phase (5.1 case
//! 2). Theorems 2 and 3 (FTDO-ISMC, FTUO-ISMC): (33)/(41), V̇ᵢ = (27)ᵢ +
//! sᵢ(xᵢ − x̂ᵢ), with x the FTDO's d of (42) written out here or the FTUO's
//! lumped Φ of (36) as the simulator records it from the plant's C and D;
//! at x̂ = x (the observer converged, the theorems' conclusion after t_obs)
//! that is (27) itself. The theorems' own premise for the FTUO, Assumption
//! 2, does not hold for the paper's 5.3 gains (the report's claims table);
//! the identity (33)/(41) holds whatever the gains.

use asv_fixed_time::bounds::exact_reaching_time;
use asv_fixed_time::control::ReachingGains;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::{ClosedLoopState, Sample, Sensor};
use nalgebra::{SVector, Vector3};
use num_dual::{Dual64, DualNum};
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

/// d(t) of (42), written out here: [9 sin(0.1πt − π/5), 6 sin(0.3πt + π/6),
/// 3 sin(0.2πt + π/3)].
fn disturbance_42(t: f64) -> Vector3<f64> {
    use std::f64::consts::PI;
    Vector3::new(
        9.0 * (0.1 * PI * t - PI / 5.0).sin(),
        6.0 * (0.3 * PI * t + PI / 6.0).sin(),
        3.0 * (0.2 * PI * t + PI / 3.0).sin(),
    )
}

/// s of (22) from the closed-loop state [η, ν, η_d, ν_d, z, …], over any
/// dual number: s = R(φ)ν − R(φ_d)ν_d + z (R of (8) written with cos, sin).
fn surface<D: DualNum + Copy>(x: &[D; 21]) -> [D; 3] {
    let (phi, u, v, r) = (x[2], x[3], x[4], x[5]);
    let (phi_d, u_d, v_d, r_d) = (x[8], x[9], x[10], x[11]);
    [
        phi.cos() * u - phi.sin() * v - (phi_d.cos() * u_d - phi_d.sin() * v_d) + x[12],
        phi.sin() * u + phi.cos() * v - (phi_d.sin() * u_d + phi_d.cos() * v_d) + x[13],
        r - r_d + x[14],
    ]
}

/// (Vᵢ, V̇ᵢ) per component at x: Vᵢ = sᵢ²/2 and its derivative along the
/// closed loop's right-hand side `f`, by a dual number in the direction f(x).
fn lyapunov_by_ad(x: &ClosedLoopState, f: &ClosedLoopState) -> [(f64, f64); 3] {
    let dual: [Dual64; 21] = core::array::from_fn(|k| Dual64::new(x.vector()[k], f.vector()[k]));
    surface(&dual).map(|s| {
        let v = s * s * 0.5;
        (v.re, v.eps)
    })
}

/// The closed loop of `run` with reaching gains `g` at a state with η, ν,
/// η_d, ν_d drawn by the caller, z chosen so that s = `s`, and `observer`
/// (observer state and estimate) set: `check` gets the state, f(x), τ and
/// the recorded sample there.
fn at_state<R>(
    run: &str,
    g: ReachingGains,
    state: [Vector3<f64>; 4],
    s: Vector3<f64>,
    observer: [Vector3<f64>; 2],
    t: f64,
    check: impl FnOnce(&ClosedLoopState, &ClosedLoopState, Vector3<f64>, &Sample) -> R,
) -> R {
    let mut sc = Scenario::preset(run).unwrap();
    sc.reaching = g;
    let built = sc.build().unwrap();
    let cl = built.closed_loop();
    let mut x = SVector::<f64, 21>::zeros();
    for (k, v) in state.iter().enumerate() {
        x.fixed_rows_mut::<3>(3 * k).copy_from(v);
    }
    let mut plain = [0.0; 21];
    plain.copy_from_slice(x.as_slice());
    let sigma_e = Vector3::from(surface(&plain));
    x.fixed_rows_mut::<3>(12).copy_from(&(s - sigma_e));
    x.fixed_rows_mut::<3>(15).copy_from(&observer[0]);
    x.fixed_rows_mut::<3>(18).copy_from(&observer[1]);
    plain.copy_from_slice(x.as_slice());
    assert!(
        (Vector3::from(surface(&plain)) - s).amax() <= 1e-12 * (1.0 + s.amax()),
        "s is not the one asked for"
    );
    let x = ClosedLoopState::from_vector(x);
    let (f, tau) = cl.rhs(t, &x, &Sensor::Exact);
    check(&x, &f, tau, &cl.sample(t, &x, &Sensor::Exact))
}

/// The rounding allowance on V̇ᵢ: ṡ is a sum of terms of size ‖M⁻¹τ‖ ≲ |τ|/25
/// that cancel: 1e-11 (1 + |τ|/10) absolute on ṡ, about 1e4 × the rounding
/// of those terms.
fn allowance(s: f64, tau: &Vector3<f64>) -> f64 {
    1e-11 * s.abs() * (1.0 + tau.amax() / 10.0)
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
        let none = [Vector3::zeros(); 2];
        let failures = at_state("ismc-case2", g, state, s, none, t, |x, f, tau, _| {
            let mut failures = Vec::new();
            for (i, (v, v_dot)) in lyapunov_by_ad(x, f).into_iter().enumerate() {
                // Theorem 1: an equality in exact arithmetic (ṡ = (25)).
                let rhs = corrected_27(&g, v);
                let tol = allowance(s[i], &tau);
                if v_dot > rhs + tol || (v_dot - rhs).abs() > tol {
                    failures.push(format!("axis {i}: V̇ = {v_dot:e} vs (27) = {rhs:e}"));
                }
            }
            failures
        });
        prop_assert!(failures.is_empty(), "{}", failures.join("; "));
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
        // x: the FTDO's d(t) of (42), written out here; the FTUO's Φ of (36)
        // from the plant's C and D (its law knows only M), as recorded.
        let truth = |p: &Sample| if ftuo { p.lumped_disturbance } else { disturbance_42(t) };
        // The premise of Theorems 2 and 3 at this state: the observer has
        // converged, x̂ = x (found from the state with the estimate 0, which
        // x does not depend on), and an estimate off by `estimate`.
        let converged = at_state(run, g, state, s, [chi, Vector3::zeros()], t, |_, _, _, p| truth(p));
        for (x_hat, premise) in [(converged, true), (converged + estimate, false)] {
            let failures = at_state(run, g, state, s, [chi, x_hat], t, |x, f, tau, p| {
                let e = truth(p) - x_hat;
                let mut failures = Vec::new();
                for (i, (v, v_dot)) in lyapunov_by_ad(x, f).into_iter().enumerate() {
                    let tol = allowance(s[i], &tau);
                    // (33)/(41): V̇ᵢ = (27)ᵢ + sᵢeᵢ, and so at most (27)ᵢ + |sᵢ||eᵢ|.
                    let rhs = corrected_27(&g, v) + s[i] * e[i];
                    if (v_dot - rhs).abs() > tol || v_dot > corrected_27(&g, v) + s[i].abs() * e[i].abs() + tol {
                        failures.push(format!("{run} axis {i}: V̇ = {v_dot:e} vs (33)/(41) = {rhs:e}"));
                    }
                    // Theorems 2, 3: with x̂ = x, (27) itself.
                    if premise && v_dot > corrected_27(&g, v) + tol {
                        failures.push(format!("{run} axis {i}: converged, V̇ = {v_dot:e} > (27)"));
                    }
                }
                failures
            });
            prop_assert!(failures.is_empty(), "{}", failures.join("; "));
        }
    }
}

#[test]
fn printed_27_and_its_vector_form_fail_where_the_corrected_form_holds() {
    // Errata (27): the printed exponents. The ISMC closed loop of 5.1 at
    // s = (c, c, c), c from 1e-3 to 1e2, V̇ by automatic differentiation
    // along its right-hand side: the corrected (27) holds per component (as
    // an equality), the printed (27) fails for some c; and the bound on
    // V = ½sᵀs of the whole vector (errata (27), vector form) fails at
    // c = 10, where V̇'s β term is 3c^(β+1) but the bound asks 3^((β+1)/2)
    // c^(β+1).
    let g = Scenario::preset("ismc-case2").unwrap().reaching;
    let state = [
        Vector3::new(1.0, -0.5, 0.3),
        Vector3::new(0.2, 0.1, -0.05),
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(0.1, 0.0, 0.02),
    ];
    let none = [Vector3::zeros(); 2];
    let mut printed_fails = 0;
    for k in -30..=20 {
        let c = 10f64.powf(k as f64 / 10.0);
        let s = Vector3::new(c, -c, c);
        let (per_axis, tau) = at_state("ismc-case2", g, state, s, none, 1.0, |x, f, tau, _| {
            (lyapunov_by_ad(x, f), tau)
        });
        for (i, (v, v_dot)) in per_axis.into_iter().enumerate() {
            let tol = allowance(c, &tau);
            assert!(
                (v_dot - corrected_27(&g, v)).abs() <= tol,
                "corrected (27) at c = {c}, axis {i}: V̇ = {v_dot:e}"
            );
            if v_dot > printed_27(&g, v) + tol {
                printed_fails += 1;
            }
        }
        if k == 10 {
            let v: f64 = per_axis.iter().map(|p| p.0).sum();
            let v_dot: f64 = per_axis.iter().map(|p| p.1).sum();
            assert!(
                v_dot > corrected_27(&g, v),
                "vector V̇ = {v_dot} ≤ {}",
                corrected_27(&g, v)
            );
        }
    }
    assert!(printed_fails > 0, "the printed (27) never fails");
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
            let e = p.estimated_truth(trace.estimate_kind).unwrap() - p.controller.estimate();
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
    // The public monitor of (26)–(27), (33), (41), field by field against
    // what this file computes from the closed-loop state itself: the same
    // run integrated step by step beside it (`ClosedLoop::step` is the
    // simulator's RK4, bit for bit), V and V̇ by automatic differentiation
    // of V along the right-hand side, the rate written out, and the
    // estimation term from d of (42) written out here and the estimate in
    // the state. Catches a monitor that reads another sample's s or ṡ, an
    // ṡ recorded without ż, or an estimation term with the wrong truth.
    use asv_fixed_time::control::ReachingLaw;
    use asv_fixed_time::sim::lyapunov_monitor;
    for run in ["ismc-case2", "ftdo-ismc"] {
        let sc = Scenario::preset(run).unwrap();
        let g = sc.reaching;
        let config = asv_fixed_time::sim::SimConfig {
            horizon: 2.0,
            ..sc.sim
        };
        let trace = sc.run_with(&config).unwrap();
        let points = lyapunov_monitor(&trace, &ReachingLaw::new(g).unwrap());
        assert_eq!(points.len(), trace.samples.len());
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let mut x = cl.initial_state(&sc.initial, &Sensor::Exact);
        let stride = (config.record_interval / config.step).round() as usize;
        for (k, m) in points.iter().enumerate() {
            let t = k as f64 * config.record_interval;
            let (f, tau) = cl.rhs(t, &x, &Sensor::Exact);
            let per_axis = lyapunov_by_ad(&x, &f);
            let v: f64 = per_axis.iter().map(|p| p.0).sum();
            let v_dot: f64 = per_axis.iter().map(|p| p.1).sum();
            let mut plain = [0.0; 21];
            plain.copy_from_slice(x.vector().as_slice());
            let s = Vector3::from(surface(&plain));
            let rate: f64 = (0..3)
                .map(|i| {
                    -g.xi_1 * s[i].abs().powf(g.alpha + 1.0)
                        - g.xi_2 * s[i].abs().powf(g.beta + 1.0)
                })
                .sum();
            let d = disturbance_42(t);
            let estimate = x.controller().estimate();
            // The ISMC of 5.1 runs undisturbed, where the unmatched term is
            // d = 0; the FTDO's is d − d̂.
            let unmatched = if run == "ftdo-ismc" {
                d - estimate
            } else {
                Vector3::zeros()
            };
            let scale = 1e-12 * (1.0 + v + rate.abs());
            let tol = scale + (0..3).map(|i| allowance(s[i], &tau)).sum::<f64>();
            assert_eq!(m.t, t);
            assert!(
                (m.v - v).abs() <= scale,
                "{run} t = {t}: V = {} vs {v}",
                m.v
            );
            assert!(
                (m.v_dot - v_dot).abs() <= tol,
                "{run} t = {t}: V̇ = {} vs {v_dot}",
                m.v_dot
            );
            assert!(
                (m.reaching_rate - rate).abs() <= scale,
                "{run}: rate {} vs {rate}",
                m.reaching_rate
            );
            assert!(
                // The rounding of d (two sin orders) and of the dot product.
                (m.estimation_term - s.dot(&unmatched)).abs()
                    <= 1e-12 * (1.0 + s.amax() * (d.amax() + estimate.amax())),
                "{run} t = {t}: estimation term {} vs {}",
                m.estimation_term,
                s.dot(&unmatched)
            );
            for j in 0..stride {
                x = cl.step(t + j as f64 * config.step, &x, config.step);
            }
        }
        // Not vacuous: V is not identically 0 along these runs.
        assert!(points.iter().any(|m| m.v > 1e-6), "{run}");
    }
}
