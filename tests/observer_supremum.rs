//! The uniform observer's worst case: each run of the supremum is the error
//! system from its own phase and start, the grid is what its doc says, the
//! supremum is the grid's largest run, the odd symmetry the grid's halving
//! relies on holds, and the condition's margins are the documented ratios.

use asv_fixed_time::bounds::condition_margin;
use asv_fixed_time::control::{ObserverGains, ObserverLaw, UniformObserverGains};
use asv_fixed_time::decades::{
    observer_settling_time, observer_supremum, ObserverErrorSweep, SupremumGrid,
    OBSERVER_SETTLING_WINDOW,
};
use asv_fixed_time::sim::SimulationError;
use nalgebra::Vector2;
use proptest::prelude::*;

/// Gains of no symmetry: a swapped k₁/k₂ or μ₁/μ₂, or a lost square, moves
/// every number below.
fn lopsided() -> UniformObserverGains {
    UniformObserverGains {
        k_1: [5.0, 4.0, 7.0],
        k_2: [14.0, 9.0, 11.0],
        mu_1: [1.3, 1.1, 0.9],
        mu_2: [0.7, 0.4, 1.6],
    }
}

fn sweep(observer: ObserverLaw, axis: usize, threshold: f64, step: f64) -> ObserverErrorSweep {
    ObserverErrorSweep {
        observer,
        axis,
        kappa: 3.0,
        omega: 0.9,
        phase: 0.0,
        decades: (0, 0),
        threshold,
        step,
        bound: None,
    }
}

/// The uniform observer's error system written here from
/// docs/uniform_observer.md, not through the crate's law:
/// ẋ₀ = x₁ − k₁(μ₁⌈x₀⌋^½ + μ₂⌈x₀⌋^{3/2}),
/// ẋ₁ = −k₂((μ₁²/2) sign x₀ + 2μ₁μ₂x₀ + (3/2)μ₂²|x₀|x₀) + κ cos(ωt + φ),
/// by classical RK4 at step h, and the last time |x₁| ≥ threshold before a
/// window of [`OBSERVER_SETTLING_WINDOW`] s below it.
fn settling_written_here(
    g: &UniformObserverGains,
    axis: usize,
    s: &ObserverErrorSweep,
    start: [f64; 2],
) -> f64 {
    let (k1, k2, m1, m2) = (g.k_1[axis], g.k_2[axis], g.mu_1[axis], g.mu_2[axis]);
    let signed = |x: f64, p: f64| x.abs().powf(p) * x.signum();
    let f = |t: f64, x: Vector2<f64>| {
        let x0 = x[0];
        let sign = if x0 > 0.0 {
            1.0
        } else if x0 < 0.0 {
            -1.0
        } else {
            0.0
        };
        Vector2::new(
            x[1] - k1 * (m1 * signed(x0, 0.5) + m2 * signed(x0, 1.5)),
            -k2 * (0.5 * m1 * m1 * sign + 2.0 * m1 * m2 * x0 + 1.5 * m2 * m2 * x0.abs() * x0)
                + s.kappa * (s.omega * t + s.phase).cos(),
        )
    };
    let h = s.step;
    let (mut t, mut x, mut last_above) = (0.0, Vector2::new(start[0], start[1]), 0.0);
    while t - last_above < OBSERVER_SETTLING_WINDOW {
        assert!(t < 60.0, "not settled by {t} s from {start:?}");
        let a = f(t, x);
        let b = f(t + 0.5 * h, x + a * (0.5 * h));
        let c = f(t + 0.5 * h, x + b * (0.5 * h));
        let d = f(t + h, x + c * h);
        x += (a + b * 2.0 + c * 2.0 + d) * (h / 6.0);
        t += h;
        if x[1].abs() >= s.threshold {
            last_above = t;
        }
    }
    last_above
}

#[test]
fn each_run_is_the_error_system_from_its_phase_and_start() {
    // Starts inside 4× the threshold, so the crate's run takes fixed RK4
    // steps from t = 0 as the integration written here does; the two then
    // differ only by rounding, which the sign() switching can move by a step
    // or two. Catches ḋ's phase entering with the wrong sign or not at all,
    // and the start's two states swapped or a sign of one lost.
    let g = lopsided();
    let (threshold, h) = (0.05, 1e-4);
    for (axis, phase, start) in [
        (0, 0.7, [0.3, -0.15]),
        (1, 2.9, [-0.2, 0.12]),
        (2, 4.4, [0.05, 0.18]),
        (0, 5.8, [-0.35, -0.1]),
    ] {
        let s = ObserverErrorSweep {
            phase,
            ..sweep(ObserverLaw::Uniform(g), axis, threshold, h)
        };
        let crate_time = observer_settling_time(&s, start).unwrap().unwrap();
        let here = settling_written_here(&g, axis, &s, start);
        assert!(
            (crate_time - here).abs() <= 2.0 * h + 1e-12,
            "axis {axis}, phase {phase}, start {start:?}: {crate_time} vs {here}"
        );
        // The same start at φ + 1 rad and with the states swapped settles
        // elsewhere, so the comparison above can tell a wrong phase or a
        // swapped start apart.
        let moved = settling_written_here(
            &g,
            axis,
            &ObserverErrorSweep {
                phase: phase + 1.0,
                ..s
            },
            start,
        );
        let swapped = settling_written_here(&g, axis, &s, [start[1], start[0]]);
        assert!((moved - here).abs() > 4.0 * h, "{moved} vs {here}");
        assert!((swapped - here).abs() > 4.0 * h, "{swapped} vs {here}");
    }
}

#[test]
fn the_grid_holds_its_phases_and_one_of_each_pair_of_opposite_starts() {
    let grid = SupremumGrid {
        phases: 4,
        exponents: vec![0, 1],
    };
    let tau = std::f64::consts::TAU;
    assert_eq!(
        grid.phase_values(),
        vec![0.0, tau / 4.0, tau / 2.0, 3.0 * tau / 4.0]
    );
    // {0, ±1, ±10}², less (0, 0), is 24 states; of x and −x one: 12.
    let expected: Vec<[f64; 2]> = vec![
        [0.0, 1.0],
        [0.0, 10.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [1.0, 10.0],
        [-1.0, 1.0],
        [-1.0, 10.0],
        [10.0, 0.0],
        [10.0, 1.0],
        [10.0, 10.0],
        [-10.0, 1.0],
        [-10.0, 10.0],
    ];
    assert_eq!(grid.starts(), expected);
    assert_eq!(SupremumGrid::report().starts().len(), 24);
}

/// Every run of `grid` recomputed one by one: (time, phase, start) in the
/// grid's order, over its halved starts, or over every start of
/// {0, ±10^e}² but (0, 0) when `full`.
fn runs_one_by_one(
    s: &ObserverErrorSweep,
    grid: &SupremumGrid,
    full: bool,
) -> Vec<(f64, f64, [f64; 2])> {
    let starts = if full {
        let mut values = vec![0.0];
        for &e in &grid.exponents {
            values.extend([10f64.powi(e), -(10f64.powi(e))]);
        }
        let mut all = Vec::new();
        for &a in &values {
            for &b in &values {
                if a != 0.0 || b != 0.0 {
                    all.push([a, b]);
                }
            }
        }
        all
    } else {
        grid.starts()
    };
    let mut runs = Vec::new();
    for phase in grid.phase_values() {
        for &start in &starts {
            let t = observer_settling_time(&ObserverErrorSweep { phase, ..*s }, start)
                .unwrap()
                .unwrap();
            runs.push((t, phase, start));
        }
    }
    runs
}

/// The first largest of `runs`.
fn first_largest(runs: &[(f64, f64, [f64; 2])]) -> (f64, f64, [f64; 2]) {
    let mut best = runs[0];
    for &r in &runs[1..] {
        if r.0 > best.0 {
            best = r;
        }
    }
    best
}

#[test]
fn the_supremum_is_the_largest_run_of_its_grid_with_its_phase_and_start() {
    let gains = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
    // The template's own phase, 1 rad, is not one of the grid's: the grid
    // replaces it (a run that kept it would settle elsewhere).
    let s = ObserverErrorSweep {
        kappa: 0.9 * std::f64::consts::PI,
        omega: 0.1 * std::f64::consts::PI,
        phase: 1.0,
        ..sweep(ObserverLaw::Uniform(gains), 0, 0.2, 1e-3)
    };
    let grid = SupremumGrid {
        phases: 4,
        exponents: vec![0, 3],
    };
    let sup = observer_supremum(&s, &grid).unwrap();
    let runs = runs_one_by_one(&s, &grid, false);
    assert_eq!(sup.runs, runs.len());
    assert!(sup.unsettled.is_empty(), "{:?}", sup.unsettled);
    let w = sup.worst.unwrap();
    assert_eq!((w.time, w.phase, w.start), first_largest(&runs));
    let one_direction = runs
        .iter()
        .filter(|(_, phase, start)| *phase == 0.0 && start[0] == 0.0 && start[1] > 0.0)
        .map(|r| r.0)
        .fold(0.0, f64::max);
    assert_eq!(sup.one_direction, one_direction);
    // On this grid the worst case lies off the decade sweep's direction:
    // a supremum that looked at φ = 0, χ₀ = 0 only would fail here.
    assert!(w.time > one_direction, "{} vs {one_direction}", w.time);
    // The halving loses nothing: the largest run over every start, x and
    // −x, is the halved grid's, to the cosine's rounding (2 steps).
    let full = first_largest(&runs_one_by_one(&s, &grid, true));
    assert!((full.0 - w.time).abs() <= 2.0 * s.step, "{full:?} vs {w:?}");
}

#[test]
fn among_equal_times_the_first_run_in_grid_order_is_the_worst() {
    // With κ = 0 the phase changes nothing, so every start ties across the
    // four phases bit for bit: the worst run must be at φ = 0 (a `>=` in
    // place of `>` would report the last phase).
    let s = ObserverErrorSweep {
        kappa: 0.0,
        ..sweep(ObserverLaw::Uniform(lopsided()), 1, 0.2, 1e-3)
    };
    let grid = SupremumGrid {
        phases: 4,
        exponents: vec![0, 2],
    };
    let sup = observer_supremum(&s, &grid).unwrap();
    let w = sup.worst.unwrap();
    assert_eq!(w.phase, 0.0);
    let at_zero: Vec<_> = runs_one_by_one(&s, &grid, false)
        .into_iter()
        .filter(|r| r.1 == 0.0)
        .collect();
    assert_eq!((w.time, w.phase, w.start), first_largest(&at_zero));
}

#[test]
fn the_error_system_is_odd_so_minus_x_at_phi_plus_pi_settles_as_x_at_phi() {
    // What the grid's halving relies on; with the lopsided gains, at the
    // report's step. A correction or rate that is not odd (an |x| for a
    // ⌈x⌋, a sign term that is a constant) breaks it.
    let g = lopsided();
    let pi = std::f64::consts::PI;
    for (axis, phase, start) in [
        (0, 0.0, [1e4, 1e8]),
        (1, 0.25 * pi, [-1.0, 1e4]),
        (2, 1.5 * pi, [1e8, 0.0]),
    ] {
        let s = ObserverErrorSweep {
            phase,
            ..sweep(ObserverLaw::Uniform(g), axis, 0.2, 1e-3)
        };
        let t = observer_settling_time(&s, start).unwrap().unwrap();
        let mirrored = observer_settling_time(
            &ObserverErrorSweep {
                phase: phase + pi,
                ..s
            },
            [-start[0], -start[1]],
        )
        .unwrap()
        .unwrap();
        assert!(
            (t - mirrored).abs() <= 2e-3,
            "axis {axis}: {t} vs {mirrored}"
        );
    }
}

#[test]
fn a_grid_or_start_outside_its_domain_is_refused_by_name() {
    let s = sweep(ObserverLaw::Uniform(lopsided()), 0, 0.2, 1e-3);
    fn field<T: std::fmt::Debug>(r: Result<T, SimulationError>) -> String {
        match r {
            Err(SimulationError::Parameter(p)) => p.field.to_string(),
            other => panic!("{other:?}"),
        }
    }
    let grid = |phases, exponents: Vec<i32>| SupremumGrid { phases, exponents };
    assert_eq!(field(observer_supremum(&s, &grid(7, vec![0]))), "phases");
    assert_eq!(field(observer_supremum(&s, &grid(0, vec![0]))), "phases");
    assert_eq!(field(observer_supremum(&s, &grid(2, vec![]))), "exponents");
    assert_eq!(
        field(observer_supremum(&s, &grid(2, vec![0, 0]))),
        "exponents"
    );
    assert_eq!(
        field(observer_supremum(&s, &grid(2, vec![101]))),
        "exponents"
    );
    assert_eq!(
        field(observer_supremum(&s, &grid(2, vec![-101]))),
        "exponents"
    );
    assert_eq!(
        field(observer_settling_time(&s, [f64::NAN, 1.0])),
        "start[0]"
    );
    assert_eq!(
        field(observer_settling_time(&s, [1.0, f64::INFINITY])),
        "start[1]"
    );
    let bad_phase = ObserverErrorSweep {
        phase: f64::NAN,
        ..s
    };
    assert_eq!(
        field(observer_settling_time(&bad_phase, [0.0, 1.0])),
        "phase"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_margins_are_the_two_ratios_of_the_condition(
        k_1 in 0.5_f64..20.0, k_2 in 1.0_f64..40.0, mu_1 in 0.3_f64..3.0,
        mu_2 in 0.1_f64..3.0, rate in 0.01_f64..10.0, axis in 0usize..3,
    ) {
        // Written from docs/uniform_observer.md: δ = 2L/μ₁², the condition
        // k₂ > δ and k₁ > √(k₂ + δ) − √(k₂ − δ); the margins are k₂/δ − 1 and
        // k₁/(√(k₂ + δ) − √(k₂ − δ)) − 1. Random μ₁ ≠ 1 catches a lost square.
        let mut g = lopsided();
        g.k_1[axis] = k_1;
        g.k_2[axis] = k_2;
        g.mu_1[axis] = mu_1;
        g.mu_2[axis] = mu_2;
        let delta = 2.0 * rate / (mu_1 * mu_1);
        let m = condition_margin(&g, axis, rate).unwrap();
        let holds = k_2 > delta && k_1 > (k_2 + delta).sqrt() - (k_2 - delta).sqrt();
        prop_assert_eq!(m.is_some(), holds);
        if let Some(m) = m {
            let switching = k_2 / delta - 1.0;
            let correction = k_1 / ((k_2 + delta).sqrt() - (k_2 - delta).sqrt()) - 1.0;
            prop_assert!((m.switching - switching).abs() <= 1e-12 * switching.abs().max(1.0));
            prop_assert!((m.correction - correction).abs() <= 1e-9 * correction.abs().max(1.0));
        }
    }
}

/// The uniform observer's error system, as in [`settling_written_here`],
/// by RK4 at the fine step `h` (stable where the crate's step is not).
fn settling_at_fine_step(
    g: &UniformObserverGains,
    s: &ObserverErrorSweep,
    start: [f64; 2],
    h: f64,
) -> f64 {
    settling_written_here(g, s.axis, &ObserverErrorSweep { step: h, ..*s }, start)
}

#[test]
fn a_large_initial_correction_state_is_integrated_stably() {
    // From (χ₀, χ₁) = (1e8, 0), 5.2 axis 3's gains (k₁ = k₂ = 6): the
    // linearisation's eigenvalues are about −3e4 and −6e4, so a fixed RK4
    // step of 0.1 ms (hλ ≈ −3 … −6) is unstable and one of 1 ms more so; a
    // run that starts fixed-step because |χ₁(0)| is small integrates
    // garbage (one step at 1 ms: (7e19, 5e27)). Against the error system at
    // 10 µs (hλ ≈ −0.6), written here, within one crate step plus one
    // reference step (each time is read on its own step grid): measured
    // 6e-5 … 9e-5 s; with the fixed steps starting at (1e8, 0) it was 2.5e-4.
    let gains = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
    let s = ObserverErrorSweep {
        kappa: 0.6 * std::f64::consts::PI,
        omega: 0.2 * std::f64::consts::PI,
        phase: 0.5 * std::f64::consts::PI,
        ..sweep(ObserverLaw::Uniform(gains), 2, 0.2, 1e-4)
    };
    for start in [[1e8, 0.0], [1e6, 0.0], [-1e8, 0.5]] {
        let crate_time = observer_settling_time(&s, start).unwrap().unwrap();
        let reference = settling_at_fine_step(&gains, &s, start, 1e-5);
        assert!(
            (crate_time - reference).abs() <= s.step + 1e-5,
            "start {start:?}: {crate_time} vs {reference} at 10 µs"
        );
    }
}
