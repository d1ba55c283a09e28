//! Golden traces of the five Section 5 runs and the two uniform-observer
//! reruns beyond the paper, decimated to 0.1 s.
//!
//! - **What decides:** the full-precision CSV in `golden/`, compared per
//!   column group with the tolerances of `golden/tolerances.toml`, on every
//!   platform ([`golden_traces_match`]).
//! - **What is for review:** the insta snapshots of rounded values in
//!   `golden/snapshots/` (`cargo insta review`), written beside the CSV and
//!   never failing a test (`.config/insta.yaml` sets `force_pass`; CI fails
//!   on a pending `.snap.new` instead). A cell keeps its committed text
//!   wherever its value is within its group's deciding tolerance of the
//!   committed CSV ([`snapshot`]): a last-bit change rewrites nothing
//!   (`golden_sensitivity::golden_tolerances_are_measured` checks it for every one-ulp probe),
//!   a 1 % gain change the comparison catches rewrites the lines it moved
//!   (`golden_sensitivity::a_one_percent_change_of_every_gain_group_is_caught` checks that
//!   too and prints how many). The FTUO run, whose chattering τ no
//!   tolerance guards pointwise, shows τ's 0.1 s mean instead.
//! - **Where the tolerances come from:** `golden_sensitivity::golden_tolerances_are_measured`
//!   perturbs one input by one ulp and prints the largest differences it
//!   makes; each tolerance must lie above them and below what a 1 % change
//!   of every gain group makes against the committed files
//!   (`golden_sensitivity::a_one_percent_change_of_every_gain_group_is_caught`).
//!
//! Regenerate both: `UPDATE_GOLDEN=1 INSTA_UPDATE=always cargo test --test suite golden`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use asv_fixed_time::report::trace_csv;
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};
use asv_fixed_time::sim::Trace;
use serde::Deserialize;

use crate::common::{golden_rows, parse_golden, GoldenRow};

/// The runs with golden files: Section 5's and the uniform-observer reruns.
pub(crate) fn golden_runs() -> impl Iterator<Item = &'static str> {
    SECTION5_RUNS.into_iter().chain(UNIFORM_OBSERVER_RUNS)
}

/// Recorded every 0.01 s; golden keeps every 10th sample.
const GOLDEN_STRIDE: usize = 10;

/// The column groups compared.
pub(crate) const GROUPS: [&str; 5] = ["state", "surface", "thrust", "thrust_mean", "estimate"];

/// One run's tolerances: a number decides; `"unguarded"` means the group is
/// compared for the record only, with the reason in `golden/tolerances.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Tolerance {
    state: f64,
    surface: Option<f64>,
    thrust: Option<f64>,
    thrust_mean: Option<f64>,
    estimate: Option<f64>,
    /// Gain groups whose 1 % change this run cannot see, with why.
    #[serde(default)]
    pub(crate) blind_to: BTreeMap<String, String>,
}

impl Tolerance {
    pub(crate) fn of(&self, group: &str) -> Option<f64> {
        match group {
            "state" => Some(self.state),
            "surface" => self.surface,
            "thrust" => self.thrust,
            "thrust_mean" => self.thrust_mean,
            "estimate" => self.estimate,
            _ => unreachable!("group {group}"),
        }
    }
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden")
}

pub(crate) fn tolerances() -> BTreeMap<String, Tolerance> {
    let path = golden_dir().join("tolerances.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The values of one column group in a row.
fn group_values(row: &GoldenRow, group: &str) -> Vec<f64> {
    match group {
        "state" => vec![
            row.x, row.y, row.phi, row.u, row.v, row.r, row.x_d, row.y_d, row.phi_d, row.u_d,
            row.v_d, row.r_d,
        ],
        "surface" => vec![row.s_1, row.s_2, row.s_3],
        "thrust" => vec![row.tau_1, row.tau_2, row.tau_3],
        "thrust_mean" => row.tau_mean.to_vec(),
        "estimate" => [
            row.true_1, row.true_2, row.true_3, row.est_1, row.est_2, row.est_3,
        ]
        .iter()
        .flatten()
        .copied()
        .collect(),
        _ => unreachable!(),
    }
}

/// The golden file of a trace: the trace file's columns every 0.1 s, plus
/// the mean τ over each 0.1 s interval (τ at every RK4 step), written with
/// the csv crate; values keep their shortest round-trip decimal form.
fn golden_csv(trace: &Trace) -> String {
    let text = trace_csv(trace, GOLDEN_STRIDE).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header = reader.headers().unwrap().clone();
    header.extend(["tau_mean_1", "tau_mean_2", "tau_mean_3"]);
    writer.write_record(&header).unwrap();
    let per_row =
        GOLDEN_STRIDE * (trace.config.record_interval / trace.config.step).round() as usize;
    for (k, record) in reader.records().enumerate() {
        let mut record = record.unwrap();
        let window = if k == 0 {
            &trace.step_tau[..1]
        } else {
            &trace.step_tau[(k - 1) * per_row..k * per_row]
        };
        for i in 0..3 {
            let mean = window.iter().map(|v| v[i]).sum::<f64>() / window.len() as f64;
            record.push_field(&mean.to_string());
        }
        writer.write_record(&record).unwrap();
    }
    String::from_utf8(writer.into_inner().unwrap()).unwrap()
}

/// The rows of a fresh trace, through the same CSV writer and reader as the
/// committed files.
pub(crate) fn rows_of(trace: &Trace) -> Vec<GoldenRow> {
    parse_golden(golden_csv(trace).as_bytes(), "a fresh run")
}

/// Max |a − b| per group, with the time and column of the worst.
pub(crate) fn differences(a: &[GoldenRow], b: &[GoldenRow]) -> BTreeMap<&'static str, (f64, f64)> {
    assert_eq!(a.len(), b.len(), "row counts differ");
    let mut worst = BTreeMap::new();
    for (ra, rb) in a.iter().zip(b) {
        assert_eq!(ra.t, rb.t, "time columns differ");
        for group in GROUPS {
            let e = worst.entry(group).or_insert((0.0_f64, 0.0_f64));
            for (x, y) in group_values(ra, group).iter().zip(group_values(rb, group)) {
                if (x - y).abs() > e.0 {
                    *e = ((x - y).abs(), ra.t);
                }
            }
        }
    }
    worst
}

/// Largest |value| of a group over a trace: a tolerance at or above it could
/// never fail.
pub(crate) fn magnitude(rows: &[GoldenRow], group: &str) -> f64 {
    rows.iter()
        .flat_map(|r| group_values(r, group))
        .fold(0.0, |m, v| m.max(v.abs()))
}

pub(crate) fn run(sc: &Scenario) -> Trace {
    sc.run().unwrap()
}

/// The text of a snapshot file without insta's header.
pub(crate) fn committed_snapshot(name: &str) -> Option<String> {
    let path = golden_dir().join("snapshots").join(format!("{name}.snap"));
    let text = std::fs::read_to_string(path).ok()?;
    // insta's header: "---", its fields, "---", then the snapshot.
    text.splitn(3, "---\n").nth(2).map(str::to_string)
}

/// `v` with `d` decimals, a zero without its sign.
fn decimals(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// One snapshot line's cells: (value, decimals, tolerance of its group).
/// τ is the value at the sample where the run guards it pointwise, and the
/// mean over the 0.1 s before it where only the mean is stable (the FTUO's
/// chattering input: `thrust` unguarded in golden/tolerances.toml).
fn snapshot_cells(
    row: &GoldenRow,
    estimate: bool,
    tol: &Tolerance,
) -> Vec<(f64, usize, Option<f64>)> {
    let state = tol.of("state");
    let mut cells = vec![(row.t, 1, None)];
    for v in [
        row.x, row.y, row.phi, row.u, row.v, row.r, row.x_d, row.y_d, row.phi_d,
    ] {
        cells.push((v, 4, state));
    }
    for v in [row.s_1, row.s_2, row.s_3] {
        cells.push((v, 5, tol.of("surface")));
    }
    let (tau, t) = match tol.of("thrust") {
        Some(t) => ([row.tau_1, row.tau_2, row.tau_3], Some(t)),
        None => (row.tau_mean, tol.of("thrust_mean")),
    };
    cells.extend(tau.map(|v| (v, 2, t)));
    if estimate {
        let e = tol.of("estimate");
        for v in [row.est_1, row.est_2, row.est_3] {
            cells.push((v.unwrap_or(f64::NAN), 3, e));
        }
    }
    cells
}

/// The snapshot a reviewer reads: the run every 0.1 s, rounded. Each cell
/// keeps the committed snapshot's text wherever its value lies within the
/// run's deciding tolerance of that group (golden/tolerances.toml, 3–10×
/// the measured one-ulp noise) of the committed golden file's value: a cell
/// is rewritten exactly where the golden comparison sees it move. So a
/// last-bit change (another libm, a reordered sum) rewrites no cell, a
/// change the comparison catches rewrites what it moved, and `cargo insta
/// review` shows only what a change moved. `committed` (the snapshot text
/// and the golden rows it was written from) is `None` when the golden files
/// are regenerated.
pub(crate) fn snapshot(
    fresh: &[GoldenRow],
    estimate: bool,
    committed: Option<(&str, &[GoldenRow])>,
    tol: &Tolerance,
) -> String {
    let pointwise = tol.of("thrust").is_some();
    let tau = if pointwise {
        "   tau_1    tau_2   tau_3"
    } else {
        "  mean tau_1 mean tau_2 mean tau_3"
    };
    let mut out = format!(
        "   t |       x       y     phi |       u       v       r |     x_d     y_d   phi_d |      s_1      s_2      s_3 | {tau}{}\n",
        if estimate { " | est_1  est_2  est_3" } else { "" }
    );
    let old_text: Vec<Vec<&str>> = committed
        .map(|(text, _)| {
            text.lines()
                .skip(1)
                .map(|l| l.split(" |").flat_map(str::split_whitespace).collect())
                .collect()
        })
        .unwrap_or_default();
    let widths = [4, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 7, 6, 6, 6];
    let separators = [1, 4, 7, 10, 13, 16];
    for (k, row) in fresh.iter().enumerate() {
        let cells = snapshot_cells(row, estimate, tol);
        let golden = committed.and_then(|(_, rows)| rows.get(k));
        let golden_cells = golden.map(|g| snapshot_cells(g, estimate, tol));
        for (j, &(v, d, allowed)) in cells.iter().enumerate() {
            // The committed text counts only where it is the committed
            // golden value as this function writes it (a changed format,
            // header or decimals is written afresh).
            let old = old_text.get(k).and_then(|r| r.get(j)).filter(|o| {
                golden_cells
                    .as_ref()
                    .is_some_and(|g| **o == decimals(g[j].0, g[j].1))
            });
            let within = match (&golden_cells, allowed) {
                (Some(g), Some(a)) => (v - g[j].0).abs() <= a,
                // Time, and a group no tolerance decides: as written.
                (Some(g), None) => v == g[j].0,
                _ => false,
            };
            let text = match old {
                Some(o) if within => o.to_string(),
                _ => decimals(v, d),
            };
            if separators.contains(&j) {
                out.push_str(" |");
            }
            if j > 0 {
                out.push(' ');
            }
            let w = if pointwise || !(13..16).contains(&j) {
                widths[j]
            } else {
                10
            };
            out.push_str(&format!("{text:>w$}"));
        }
        out.push('\n');
    }
    out
}

/// The groups of `diff` that exceed their deciding tolerance.
pub(crate) fn exceeded(tol: &Tolerance, diff: &BTreeMap<&'static str, (f64, f64)>) -> Vec<String> {
    GROUPS
        .iter()
        .filter_map(|g| {
            let allowed = tol.of(g)?;
            let (d, t) = diff[g];
            (d > allowed).then(|| format!("{g} differs by {d:e} at t = {t} > {allowed:e}"))
        })
        .collect()
}

#[test]
fn golden_traces_match() {
    let tolerances = tolerances();
    let update = std::env::var("UPDATE_GOLDEN").as_deref() == Ok("1");
    let mut failures = Vec::new();
    for name in golden_runs() {
        let trace = run(&Scenario::preset(name).unwrap());
        let path = golden_dir().join(format!("{name}.csv"));
        if update {
            std::fs::write(&path, golden_csv(&trace)).unwrap();
        }
        let fresh = rows_of(&trace);
        let golden = golden_rows(name);
        assert_eq!(golden.len(), 501, "{name}: 0 to 50 s every 0.1 s");
        let tol = &tolerances[name];
        let diff = differences(&fresh, &golden);
        // `--nocapture` shows how far each group is from its committed file.
        eprintln!(
            "{name:17} against the committed file: {}",
            GROUPS
                .iter()
                .map(|g| format!("{g} {:.1e}", diff[g].0))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for f in exceeded(tol, &diff) {
            failures.push(format!("{name}: {f}"));
        }
        // For review (force_pass): `cargo insta review` shows what moved.
        let committed = if update {
            None
        } else {
            committed_snapshot(name)
        };
        let committed = committed.as_deref().map(|c| (c, golden.as_slice()));
        let text = snapshot(&fresh, trace.estimate_kind.is_some(), committed, tol);
        insta::with_settings!({ snapshot_path => "../golden/snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(name.to_string(), text);
        });
    }
    assert!(
        failures.is_empty(),
        "golden traces changed:\n{}",
        failures.join("\n")
    );
}

/// A second implementation that shares no code: `benches/numpy_rk4.py`,
/// written in NumPy from the paper's equations (6)–(7), (10)–(14), (17),
/// (22)–(24) and Lemma 1, wrote `golden/independent/ismc-case1-numpy.csv`
/// (its plant state every 0.1 s of the case-1 run). On the platform that
/// wrote the file (glibc on x86-64: NumPy and the crate call the same libm)
/// the crate's run must agree at the measured agreement, 5.1e-12 (the
/// largest |difference| of η, ν over the 501 rows; printed), with a factor
/// 10: 5e-11, where the golden state tolerance of ismc-case1 would let 1e-5
/// through. Elsewhere, at that tolerance: another libm moves this run by up
/// to 1.4e-6 (the one-ulp probes of golden/tolerances.toml; s(0) = 0 puts
/// it in the RK4 chatter of |s|^0.5 from the start), which the committed
/// file does not follow. Catches what the crate's own golden files cannot: an
/// error present since the files were first written (a sign in C(ν), a
/// swapped exponent of (3), R where Rᵀ belongs).
#[test]
fn an_independent_numpy_implementation_agrees() {
    let path = golden_dir()
        .join("independent")
        .join("ismc-case1-numpy.csv");
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 501, "0 to 50 s every 0.1 s");
    let trace = Scenario::preset("ismc-case1").unwrap().run().unwrap();
    let same_libm = cfg!(all(
        target_os = "linux",
        target_env = "gnu",
        target_arch = "x86_64"
    ));
    let tolerance = if same_libm {
        5e-11
    } else {
        tolerances()["ismc-case1"].state
    };
    let mut worst = 0.0_f64;
    for (k, row) in rows.iter().enumerate() {
        let p = &trace.samples[10 * k];
        assert!((p.t - row[0]).abs() < 1e-9);
        let ours = [p.eta[0], p.eta[1], p.eta[2], p.nu[0], p.nu[1], p.nu[2]];
        for (a, b) in ours.iter().zip(&row[1..]) {
            worst = worst.max((a - b).abs());
        }
    }
    println!("ismc-case1, crate vs NumPy: largest |difference| {worst:e}");
    assert!(
        worst <= tolerance,
        "crate vs NumPy: {worst:e} > tolerance {tolerance:e}"
    );
}
