//! The theorems' time chains checked on the committed golden traces
//! (`golden/<run>.csv`, read by column name; nothing is re-run), for all
//! three simulation sections, with every bound computed by `bounds`.
//!
//! A bound T on "x stays below L from T on" is refuted by the record exactly
//! when some recorded |x| ≥ L at a time ≥ T ([`last_time_at_or_above`]), so
//! no slack for the 0.1 s spacing of the golden samples is needed.
//!
//! - 5.1 (Theorem 1): s into its band by T* (the least upper bound of the
//!   reaching time of (25), below the paper's T₀, which is asserted too);
//!   ‖η_e‖∞, ‖σ_e‖∞ below the certificate's 1e-4 by T* + t_f ≤ T_f1 = T₀ + t_f. Case 2 is the non-trivial one:
//!   case 1 starts on the surface (s(0) = 0), so its reaching phase is empty.
//! - 5.2 / 5.3 (Theorems 2, 3): the observer bound t₁ (t₂) after (30) is
//!   undefined for the paper's γ ≤ 1 (asserted, for that reason), so the
//!   observer time t_obs is measured on the trace and stated as the premise.
//!   With a residual estimation error |x − x̂| ≤ 2B after t_obs (not the
//!   exact estimate Theorems 2–3 assume), the comparison lemma gives: where
//!   ξ₁|s|^α + ξ₂|s|^β ≥ 4B, d|s|/dt ≤ −½(ξ₁|s|^α + ξ₂|s|^β), so s enters
//!   that band within the reaching time of the halved gains, at most their
//!   T* (= 2T*, sharp) ≤ 2T₁, and stays.
//!   The tracking part is a heuristic, not a consequence: with s only in a
//!   band, σ̇_e carries ṡ and Lemma 1's t_f does not strictly apply; it is
//!   checked at the report's observer tracking level with the theorems'
//!   chain t_obs + 2T₁ + t_f as the time. The premise |x − x̂| ≤ 2B is
//!   measured on the 0.1 s golden samples; on the 0.01 s record B is up to
//!   4 % larger, which the factor 2 covers.

use asv_fixed_time::bounds::{
    observer_time_bounds, reaching_time_bound, reaching_time_least_upper_bound,
    ObserverBoundUndefined,
};
use asv_fixed_time::control::ReachingGains;
use asv_fixed_time::scenario::Scenario;
use nalgebra::Vector3;

use crate::common::*;

/// The level at which RK4 at step h chatters around s = 0 under
/// ṡ = −ξ₁⌈s⌋^α − …: one step of ξ₁|s|^α overshoots |s| once
/// hξ₁|s|^α ≳ |s|, i.e. |s| ≲ (ξ₁h)^(1/(1−α)); twice that as the band floor.
/// An a-priori number of the discretisation, not read off a run.
fn chatter_floor(g: &ReachingGains, h: f64) -> f64 {
    2.0 * (g.xi_1 * h).powf(1.0 / (1.0 - g.alpha))
}

/// The |s| at which ξ₁|s|^α + ξ₂|s|^β = `rate` (bisection; the left side is increasing).
fn level_where_reaching_rate_is(g: &ReachingGains, rate: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1e3_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g.xi_1 * mid.powf(g.alpha) + g.xi_2 * mid.powf(g.beta) < rate {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

struct Record {
    t: Vec<f64>,
    s: [Vec<f64>; 3],
    s_norm: Vec<f64>,
    tracking: Vec<f64>,
    estimation_error: Option<[Vec<f64>; 3]>,
}

fn record(run: &str) -> Record {
    let rows = golden_rows(run);
    assert_eq!(rows.len(), 501, "{run}: 0 to 50 s every 0.1 s");
    Record {
        t: rows.iter().map(|r| r.t).collect(),
        s: core::array::from_fn(|i| rows.iter().map(|r| r.s()[i]).collect()),
        s_norm: rows.iter().map(|r| r.s().amax()).collect(),
        tracking: rows
            .iter()
            .map(|r| r.eta_e().amax().max(r.sigma_e().amax()))
            .collect(),
        estimation_error: rows[0].estimation_error().map(|_| {
            core::array::from_fn(|i| {
                rows.iter()
                    .map(|r| r.estimation_error().unwrap()[i])
                    .collect()
            })
        }),
    }
}

#[test]
fn section_5_1_reaches_the_surface_by_t0_and_settles_by_tf1() {
    let t_f = section5_certificate(0.7).bound;
    for run in ["ismc-case1", "ismc-case2"] {
        let sc = Scenario::preset(run).unwrap();
        let rec = record(run);
        let t0 = reaching_time_bound(&sc.reaching);
        let sharp = reaching_time_least_upper_bound(&sc.reaching);
        assert!(sharp < t0);
        let floor = chatter_floor(&sc.reaching, sc.sim.step);
        let off_surface = last_time_at_or_above(&rec.t, &rec.s_norm, floor);
        let level = section5_certificate(0.7).tolerance;
        let unsettled = last_time_at_or_above(&rec.t, &rec.tracking, level);
        println!(
            "{run}: |s(0)| = {:.3}, |s| >= {floor:.1e} last at {off_surface:?} (T0 = {t0:.3}); \
             tracking >= {level:e} last at {unsettled:?} (T_f1 = {:.3})",
            rec.s_norm[0],
            t0 + t_f
        );
        if run == "ismc-case1" {
            // Case 1 starts on the surface: σ_e(0) = 0 (ν = ν_d = 0) and z(0) = 0,
            // so "s reaches 0 by T₀" holds at t = 0 and says nothing; the run
            // checks the sliding phase instead: s stays in its band throughout.
            assert_eq!(rec.s_norm[0], 0.0);
            assert_eq!(off_surface, None, "{run}: s left its band {floor:e}");
        } else {
            // The non-trivial reaching phase: s(0) is far from the surface.
            assert!(rec.s_norm[0] > 0.1, "{run}: s(0) = {}", rec.s_norm[0]);
            let t = off_surface.expect("case 2 starts off the surface");
            assert!(
                t < sharp,
                "{run}: |s| >= {floor:e} at t = {t} >= T* = {sharp}"
            );
        }
        // Not vacuous: the errors are above the threshold well after T₀.
        let t = unsettled.expect("the errors start above the level");
        assert!(t > t0, "{run}: settled before T0, the check would be empty");
        assert!(
            t < sharp + t_f,
            "{run}: ‖η_e‖∞ or ‖σ_e‖∞ >= {level:e} at t = {t} >= T* + t_f = {}",
            sharp + t_f
        );
    }
}

#[test]
fn section_5_2_and_5_3_follow_the_chain_from_the_measured_observer_time() {
    for (run, rho) in [("ftdo-ismc", 0.7), ("ftuo-ismc", 0.3)] {
        let sc = Scenario::preset(run).unwrap();
        let gains = sc.law.paper_observer().unwrap();
        // The theorem's own t₁ (t₂) is undefined for the paper's γ: asserted,
        // for that reason (κ does not matter: γ ≤ 1 is decisive).
        let kappa = Vector3::new(1.0, 1.0, 1.0);
        for (i, b) in observer_time_bounds(&gains, &kappa).iter().enumerate() {
            assert_eq!(
                b,
                &Err(ObserverBoundUndefined::GammaNotAboveOne(gains.gamma[i])),
                "{run} axis {i}"
            );
        }
        let rec = record(run);
        let e = rec.estimation_error.as_ref().expect("observer columns");
        // The measured premise: the residual band B of |x − x̂| over the second
        // half, and the time from which |x − x̂| ≤ 2B on every axis.
        let half = rec.t.len() / 2;
        let band: [f64; 3] =
            core::array::from_fn(|i| e[i][half..].iter().fold(0.0_f64, |m, v| m.max(v.abs())));
        let t_obs = (0..3)
            .map(|i| {
                let last = last_time_at_or_above(&rec.t, &e[i], 2.0 * band[i] * (1.0 + 1e-12));
                last.map_or(0.0, |t| t + 0.1)
            })
            .fold(0.0, f64::max);
        let halved = ReachingGains {
            xi_1: sc.reaching.xi_1 / 2.0,
            xi_2: sc.reaching.xi_2 / 2.0,
            ..sc.reaching
        };
        let t1 = reaching_time_least_upper_bound(&sc.reaching);
        let t1_halved = reaching_time_least_upper_bound(&halved);
        assert!((t1_halved - 2.0 * t1).abs() < 1e-12 * t1);
        assert!(t1_halved < reaching_time_bound(&halved));
        let t_f = section5_certificate(rho).bound;
        let floor = chatter_floor(&sc.reaching, sc.sim.step);
        for (i, (b, s)) in band.iter().zip(&rec.s).enumerate() {
            let level = level_where_reaching_rate_is(&sc.reaching, 4.0 * b).max(floor);
            let last = last_time_at_or_above(&rec.t, s, level);
            println!(
                "{run} axis {i}: band {:.4}, t_obs {t_obs:.1} s; |s| >= {level:.2e} last at {last:?} \
                 (bound t_obs + 2T* = {:.3})",
                b,
                t_obs + t1_halved
            );
            // Not vacuous: the residual leaves s off the surface at some time.
            assert!(last.is_some(), "{run} axis {i}: s never reached {level:e}");
            assert!(
                last.unwrap() < t_obs + t1_halved,
                "{run} axis {i}: |s| >= {level:e} at {last:?} >= t_obs + 2T* = {}",
                t_obs + t1_halved
            );
        }
        // Heuristic (see the module doc): the report's observer tracking level.
        let threshold = asv_fixed_time::verdict::Criteria::REPORT.observer_tracking_level;
        let unsettled = last_time_at_or_above(&rec.t, &rec.tracking, threshold);
        let bound = t_obs + t1_halved + t_f;
        println!("{run}: tracking >= {threshold} last at {unsettled:?} (bound {bound:.3})");
        let t = unsettled.expect("the errors start above the threshold");
        assert!(
            t < bound,
            "{run}: ‖η_e‖∞ or ‖σ_e‖∞ >= {threshold} at {t} >= t_obs + 2T* + t_f = {bound}"
        );
    }
}

#[test]
fn the_undisturbed_law_has_no_bound_under_the_disturbance() {
    // Theorem 1 assumes d = 0: for the ISMC of 5.2 under (42) no bound is
    // claimed, and the golden trace shows why: the errors never settle to 1e-3.
    let rec = record("ismc-disturbed");
    let last = last_time_at_or_above(&rec.t, &rec.tracking, 1e-3).unwrap();
    assert!(last >= 49.0, "ismc-disturbed settled to 1e-3 at {last}");
}
