//! Golden traces of the five Section 5 runs, decimated to 0.1 s, kept twice:
//! full-precision CSV in `golden/` compared with the tolerances of
//! `golden/tolerances.toml`, and insta snapshots of rounded values in
//! `golden/snapshots/` for review (`cargo insta review`).
//!
//! Regenerate both: `UPDATE_GOLDEN=1 INSTA_UPDATE=always cargo test --test suite golden`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use asv_fixed_time::report::csv::trace_csv;
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS};
use asv_fixed_time::sim::Trace;
use serde::Deserialize;

/// Recorded every 0.01 s; golden keeps every 10th sample.
const GOLDEN_STRIDE: usize = 10;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Tolerance {
    state: f64,
    surface: f64,
    thrust: f64,
    estimate: Option<f64>,
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden")
}

fn tolerances() -> BTreeMap<String, Tolerance> {
    toml::from_str(&std::fs::read_to_string(golden_dir().join("tolerances.toml")).unwrap())
        .expect("golden/tolerances.toml parses")
}

fn parse(text: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    (
        header,
        lines
            .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
            .collect(),
    )
}

/// Column groups: 0 = t, 1..=12 state, 13..=15 surface, 16..=18 thrust, 19.. estimate.
fn group(column: usize) -> &'static str {
    match column {
        0 => "t",
        1..=12 => "state",
        13..=15 => "surface",
        16..=18 => "thrust",
        _ => "estimate",
    }
}

/// Max |a − b| per group.
fn differences(a: &[Vec<f64>], b: &[Vec<f64>]) -> BTreeMap<&'static str, (f64, f64, usize)> {
    let mut worst: BTreeMap<&'static str, (f64, f64, usize)> = BTreeMap::new();
    for (ra, rb) in a.iter().zip(b) {
        for (c, (x, y)) in ra.iter().zip(rb).enumerate() {
            let e = worst.entry(group(c)).or_insert((0.0, 0.0, c));
            if (x - y).abs() > e.0 {
                *e = ((x - y).abs(), ra[0], c);
            }
        }
    }
    worst
}

fn allowed(tol: &Tolerance, group: &str) -> f64 {
    match group {
        "t" => 1e-12,
        "state" => tol.state,
        "surface" => tol.surface,
        "thrust" => tol.thrust,
        _ => tol
            .estimate
            .expect("estimate tolerance for an observer run"),
    }
}

fn run(name: &str) -> Trace {
    Scenario::preset(name).unwrap().run().unwrap()
}

/// Rounded values for the insta snapshot: what a reviewer reads.
fn rounded(trace: &Trace) -> String {
    let mut out = String::from("   t |       x       y     phi |       u       v       r |     x_d     y_d   phi_d |      s_1      s_2      s_3 |    tau_1    tau_2   tau_3 | est_1  est_2  est_3\n");
    let clean = |v: f64, d: usize| {
        let s = format!("{v:.d$}");
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    };
    for p in trace.samples.iter().step_by(GOLDEN_STRIDE) {
        let est = if trace.estimate_kind.is_some() {
            format!(
                " | {:>6} {:>6} {:>6}",
                clean(p.controller.estimate[0], 3),
                clean(p.controller.estimate[1], 3),
                clean(p.controller.estimate[2], 3)
            )
        } else {
            String::new()
        };
        out.push_str(&format!(
            "{:>4} | {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} | {:>8} {:>8} {:>8} | {:>8} {:>8} {:>7}{est}\n",
            clean(p.t, 1),
            clean(p.eta[0], 4), clean(p.eta[1], 4), clean(p.eta[2], 4),
            clean(p.nu[0], 4), clean(p.nu[1], 4), clean(p.nu[2], 4),
            clean(p.eta_d[0], 4), clean(p.eta_d[1], 4), clean(p.eta_d[2], 4),
            clean(p.s[0], 5), clean(p.s[1], 5), clean(p.s[2], 5),
            clean(p.tau[0], 2), clean(p.tau[1], 2), clean(p.tau[2], 2),
        ));
    }
    out
}

#[test]
fn golden_traces_match() {
    let tolerances = tolerances();
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    for name in SECTION5_RUNS {
        let trace = run(name);
        let csv = trace_csv(&trace, GOLDEN_STRIDE);
        let path = golden_dir().join(format!("{name}.csv"));
        if update {
            std::fs::write(&path, &csv).unwrap();
        }
        let golden = std::fs::read_to_string(&path).unwrap_or_else(|_| {
            panic!(
                "{} missing: regenerate with UPDATE_GOLDEN=1",
                path.display()
            )
        });
        let (h_new, rows_new) = parse(&csv);
        let (h_old, rows_old) = parse(&golden);
        assert_eq!(h_new, h_old, "{name}: header changed");
        assert_eq!(rows_new.len(), rows_old.len(), "{name}: row count changed");
        assert_eq!(rows_new.len(), 501, "{name}: 0 to 50 s every 0.1 s");
        let tol = &tolerances[name];
        for (group, (diff, t, column)) in differences(&rows_new, &rows_old) {
            if diff > allowed(tol, group) {
                failures.push(format!(
                    "{name}: {group} differs by {diff:e} (column {column}, t = {t}) > {:e}",
                    allowed(tol, group)
                ));
            }
        }
        insta::with_settings!({ snapshot_path => "../golden/snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(name.to_string(), rounded(&trace));
        });
    }
    assert!(
        failures.is_empty(),
        "golden traces changed:\n{}",
        failures.join("\n")
    );
}

#[test]
fn golden_tolerances_catch_a_one_percent_gain_change() {
    // A real change: k1 × 1.01 moves the state of every run past its tolerance
    // (compared with the unchanged run computed here, so that this test does not
    // depend on the golden files being current).
    let tolerances = tolerances();
    for name in SECTION5_RUNS {
        let mut sc = Scenario::preset(name).unwrap();
        sc.fixed_time.k1 *= 1.01;
        let changed = parse(&trace_csv(&sc.run().unwrap(), GOLDEN_STRIDE)).1;
        let golden = parse(&trace_csv(&run(name), GOLDEN_STRIDE)).1;
        let state = differences(&changed, &golden)["state"].0;
        assert!(
            state > tolerances[name].state,
            "{name}: k1 × 1.01 changes the state by only {state:e}"
        );
    }
}
