//! The Lemma 1 t_f certificate against a second implementation that shares
//! no code with it: `verification/lemma1_settling.py` (SciPy DOP853 at rtol
//! 1e-11, the settling time as the exact last crossing of |x|∞ = 1e-4,
//! committed as `verification/lemma1_settling.json`; CI regenerates it).
//!
//! The Rust settling time is the first output sample (every 1 ms) after
//! the last one at or above the threshold. It can be late by up to one
//! spacing, and early by up to one where |x|∞ rises above the threshold for
//! less than a spacing between two samples below it (with a 0.01 s spacing
//! this was measured 7e-3 s early at ϱ = 0.3, x0 = 1e-3(cos π/6, sin π/6)):
//! [`AGREEMENT`] states that window.

use asv_fixed_time::certificate::{lemma1_settling_time, SETTLING_RESOLUTION};
use asv_fixed_time::certificate::{CERTIFICATE_DIRECTIONS, CERTIFICATE_TOLERANCE};
use asv_fixed_time::control::{FixedTimeGains, FixedTimeLaw};
use nalgebra::Vector2;
use serde::Deserialize;

use crate::common::section5_certificate;

/// t_rust − t_independent must lie in this window (s): one output spacing
/// ([`SETTLING_RESOLUTION`]) of the Rust record either way, plus 1e-4 s for
/// its rtol 1e-8.
const AGREEMENT: (f64, f64) = (-SETTLING_RESOLUTION - 1e-4, SETTLING_RESOLUTION + 1e-4);

#[derive(Deserialize)]
struct Independent {
    grid: Grid,
    laws: Vec<Law>,
}

#[derive(Deserialize)]
struct Grid {
    directions: usize,
    decades: Vec<i32>,
    tolerance: f64,
    horizon: f64,
}

#[derive(Deserialize)]
struct Law {
    gains: FixedTimeGains,
    settling_times: Vec<Vec<Option<f64>>>,
    grid_supremum: f64,
    argmax: (f64, f64),
    tail_ratio: f64,
    decade_times: Vec<(f64, f64)>,
}

fn independent() -> Independent {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/verification/lemma1_settling.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn every_grid_settling_time_agrees_with_the_independent_implementation() {
    let data = independent();
    // The same grid as the report's certificate.
    assert_eq!(data.grid.directions, CERTIFICATE_DIRECTIONS);
    assert_eq!(data.grid.decades, (-3..=6).collect::<Vec<_>>());
    assert_eq!(data.grid.tolerance, CERTIFICATE_TOLERANCE);
    assert_eq!(data.laws.len(), 2);
    for law in &data.laws {
        let rust = FixedTimeLaw::new(law.gains).unwrap();
        let mut worst = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, row) in law.settling_times.iter().enumerate() {
            let angle = std::f64::consts::PI * k as f64 / data.grid.directions as f64;
            for (j, expected) in row.iter().enumerate() {
                let r = 10f64.powi(data.grid.decades[j]);
                let x0 = Vector2::new(r * angle.cos(), r * angle.sin());
                let got = lemma1_settling_time(&rust, x0, data.grid.tolerance, data.grid.horizon)
                    .unwrap();
                let (got, expected) = match (got, expected) {
                    (Some(a), Some(b)) => (a, *b),
                    (a, b) => panic!(
                        "rho {}: x0 = {x0:?}: Rust {a:?}, independent {b:?}",
                        law.gains.rho
                    ),
                };
                let d = got - expected;
                worst = (worst.0.min(d), worst.1.max(d));
                assert!(
                    d >= AGREEMENT.0 && d <= AGREEMENT.1,
                    "rho {}: x0 = ({:e}, {:e}): Rust {got} vs independent {expected}",
                    law.gains.rho,
                    x0[0],
                    x0[1]
                );
            }
        }
        println!(
            "rho {}: t_rust − t_independent in [{:.2e}, {:.2e}] over {} states",
            law.gains.rho,
            worst.0,
            worst.1,
            law.settling_times.len() * data.grid.decades.len()
        );
    }
}

#[test]
fn the_certificate_agrees_with_the_independent_supremum() {
    for law in independent().laws {
        let cert = section5_certificate(law.gains.rho);
        assert_eq!(cert.gains, law.gains);
        assert_eq!(cert.argmax, law.argmax, "rho {}", law.gains.rho);
        let d = cert.grid_supremum - law.grid_supremum;
        assert!(
            d >= AGREEMENT.0 && d <= AGREEMENT.1,
            "rho {}: grid supremum {} vs independent {}",
            law.gains.rho,
            cert.grid_supremum,
            law.grid_supremum
        );
        // The bound adds the far-field tail to the supremum: it must cover the
        // independent supremum, and the measured tail ratios agree.
        assert!(cert.bound >= law.grid_supremum);
        assert!(
            (cert.tail_ratio - law.tail_ratio).abs() < 0.02,
            "rho {}: tail ratio {} vs independent {}",
            law.gains.rho,
            cert.tail_ratio,
            law.tail_ratio
        );
    }
}

#[test]
fn the_bound_t_f_agrees_with_the_one_the_independent_times_give() {
    // The certificate's formula, t_f = sup + Δ₂q/(1 − q) + resolution with
    // q = Δ₂/Δ₁ from the last three decade times, applied to the independent
    // times moved anywhere in the agreement window: the Rust t_f must lie in
    // the range that gives (so an error in the tail or the resolution term
    // fails here, not only one in the supremum).
    let formula = |sup: f64, t: [f64; 3]| {
        let (d1, d2) = (t[1] - t[0], t[2] - t[1]);
        let q = (d2 / d1).clamp(0.0, 1.0);
        sup + d2.max(0.0) * q / (1.0 - q) + SETTLING_RESOLUTION
    };
    for law in independent().laws {
        let cert = section5_certificate(law.gains.rho);
        let n = law.decade_times.len();
        let last = [
            law.decade_times[n - 3].1,
            law.decade_times[n - 2].1,
            law.decade_times[n - 1].1,
        ];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for mask in 0..16u32 {
            let shift = |bit: u32| {
                if mask & (1 << bit) != 0 {
                    AGREEMENT.1
                } else {
                    AGREEMENT.0
                }
            };
            let t = [last[0] + shift(0), last[1] + shift(1), last[2] + shift(2)];
            let b = formula(law.grid_supremum + shift(3), t);
            lo = lo.min(b);
            hi = hi.max(b);
        }
        let exact = formula(law.grid_supremum, last);
        println!(
            "rho {}: t_f = {:.4}; from the independent times {exact:.4}, range [{lo:.4}, {hi:.4}]",
            law.gains.rho, cert.bound
        );
        assert!(
            cert.bound >= lo && cert.bound <= hi,
            "rho {}: t_f = {} outside [{lo}, {hi}]",
            law.gains.rho,
            cert.bound
        );
        // The bound covers every independent settling time on the grid.
        let worst = law
            .settling_times
            .iter()
            .flatten()
            .flatten()
            .fold(0.0_f64, |m, &t| m.max(t));
        assert!(cert.bound >= worst + SETTLING_RESOLUTION - 1e-9);
    }
}

/// A run that gets below the threshold but not to the early stop
/// (threshold × 1e-3) before the horizon is not certified settled: `None`,
/// not the time it crossed the threshold, since |x| could still rise above
/// it again. The horizon is put between the two times, each measured by the
/// function itself with a long horizon. Catches the acceptance test of the
/// stop loosened (cargo-mutants: `stop * 1.01` → `stop + 1.01` survived).
#[test]
fn a_run_stopped_between_the_threshold_and_the_early_stop_is_not_settled() {
    let law = FixedTimeLaw::new(FixedTimeGains::uniform(0.7, 5.0)).unwrap();
    let x0 = Vector2::new(1.0, -0.5);
    let crossed = lemma1_settling_time(&law, x0, 1e-3, 100.0)
        .unwrap()
        .unwrap();
    let stopped = lemma1_settling_time(&law, x0, 1e-6, 100.0)
        .unwrap()
        .unwrap();
    assert!(stopped > crossed + 0.1, "{crossed} vs {stopped}");
    let between = 0.5 * (crossed + stopped);
    assert_eq!(lemma1_settling_time(&law, x0, 1e-3, between).unwrap(), None);
}

/// The certificate's decade times are the independent implementation's
/// along the argmax direction, decade by decade, within the agreement
/// window (the Section 5 argmax lies at angle 0). And its bookkeeping on a
/// law whose slowest state lies off angle 0: the argmax is the grid state
/// of the largest settling time (found here by `lemma1_settling_time` over
/// the same grid, the function the SciPy test checks), and the decade times
/// are those along its direction. Catches the argmax or the decade times
/// taken at another angle or radius (cargo-mutants: with the argmax at
/// angle 0, `r * c` → `r / c` and the angle's `/` → `*` or `%` are
/// equivalent, and the decade times' start `r * c` → `r + c` passed the
/// tail-ratio check).
#[test]
fn the_decade_times_and_argmax_are_those_of_the_grid() {
    use asv_fixed_time::certificate::lemma1_settling_certificate;
    for law in independent().laws {
        let cert = section5_certificate(law.gains.rho);
        assert_eq!(cert.decade_times.len(), law.decade_times.len());
        for (a, b) in cert.decade_times.iter().zip(&law.decade_times) {
            assert_eq!(a.0, b.0);
            let d = a.1 - b.1;
            assert!(
                d >= AGREEMENT.0 && d <= AGREEMENT.1,
                "rho {}: decade {:e}: {} vs independent {}",
                law.gains.rho,
                a.0,
                a.1,
                b.1
            );
        }
    }
    // Its slowest grid state lies at angle 3π/7 (found by a scan of gain
    // sets; the paper's and four others have theirs at angle 0).
    let gains = FixedTimeGains {
        rho: 0.6,
        k1: 2.0,
        k1_prime: 0.2,
        k1_double_prime: 2.0,
        k2: 0.2,
        k2_prime: 6.0,
        k2_double_prime: 0.2,
    };
    let law = FixedTimeLaw::new(gains).unwrap();
    let (directions, decades, tolerance, horizon) = (7, (-1, 2), 1e-3, 100.0);
    let cert =
        lemma1_settling_certificate(&law, directions, decades.0, decades.1, tolerance, horizon)
            .unwrap();
    let mut best = (f64::NEG_INFINITY, 0usize, (0.0, 0.0));
    for k in 0..directions {
        let angle = std::f64::consts::PI * k as f64 / directions as f64;
        for d in decades.0..=decades.1 {
            let r = 10f64.powi(d);
            let x0 = Vector2::new(r * angle.cos(), r * angle.sin());
            let t = lemma1_settling_time(&law, x0, tolerance, horizon)
                .unwrap()
                .unwrap();
            if t > best.0 {
                best = (t, k, (x0[0], x0[1]));
            }
        }
    }
    assert_ne!(
        best.1, 0,
        "the slowest state must lie off angle 0 for this check"
    );
    assert_eq!(cert.argmax, best.2);
    assert_eq!(cert.grid_supremum, best.0);
    let angle = std::f64::consts::PI * best.1 as f64 / directions as f64;
    for (d, (r, t)) in (decades.0..=decades.1).zip(&cert.decade_times) {
        let radius = 10f64.powi(d);
        let x0 = Vector2::new(radius * angle.cos(), radius * angle.sin());
        assert_eq!(*r, radius);
        assert_eq!(
            Some(*t),
            lemma1_settling_time(&law, x0, tolerance, horizon).unwrap()
        );
    }
    // t_f by the documented formula from those times: sup + Δ₂q/(1 − q) +
    // the resolution, q = Δ₂/Δ₁ of the last three (catches a term's sign).
    let n = cert.decade_times.len();
    let (d1, d2) = (
        cert.decade_times[n - 2].1 - cert.decade_times[n - 3].1,
        cert.decade_times[n - 1].1 - cert.decade_times[n - 2].1,
    );
    let q = (d2 / d1).clamp(0.0, 1.0);
    let expected = best.0 + d2.max(0.0) * q / (1.0 - q) + SETTLING_RESOLUTION;
    assert!(q < 1.0, "q = {q}");
    assert!(
        (cert.bound - expected).abs() <= 1e-12 * expected,
        "{} vs {expected}",
        cert.bound
    );
}
