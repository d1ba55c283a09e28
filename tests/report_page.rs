//! `report.html` as `reproduce` writes it, read against what the same run
//! wrote beside it (`summary.json` and `traces/<run>.csv`, parsed here as
//! JSON and CSV, not through the crate's types) and against the paper's
//! figure captions. The browser test (`tests/browser`) checks the page as
//! drawn; this checks what the Rust writer put in it, so that a mutation
//! of the writer fails `cargo test`.

use std::path::Path;

use serde_json::Value;

use crate::study_page::{between, charts, unescape};

/// The paper's figures that show each claim, from their captions in
/// Section 5: Figures 4–5 "Position (Velocity) tracking errors on ISMC with
/// different conditions"; 10–11 the tracking errors "on ISMC and
/// FTDO-ISMC"; 12 "External disturbances and their estimations on
/// FTDO-ISMC"; 13 "Control input under FTDO-ISMC"; 15–16 "Position
/// (Velocity) tracking on FTUO-ISMC"; 17 "Unknown disturbance and its
/// estimation on FTUO-ISMC". No figure shows FTUO-ISMC's control input or
/// the decade sweeps. Then the runs those figures draw, whose numbers are
/// the evidence, and whether the decade sweeps are.
fn expected_links(claim: &str) -> (&'static [u32], &'static [&'static str], bool) {
    match claim {
        "ismc-reaching" | "ismc-fixed-time" | "initial-condition-independence" => {
            (&[4, 5], &["ismc-case1", "ismc-case2"], false)
        }
        "ftdo-estimation" | "ftdo-fixed-time-observer" | "ftdo-assumption-1" => {
            (&[12], &["ftdo-ismc"], false)
        }
        "ftdo-ismc-tracking" => (&[10, 11], &["ftdo-ismc", "ismc-disturbed"], false),
        "ftdo-chattering-free" => (&[13], &["ftdo-ismc"], false),
        "ftuo-estimation" | "ftuo-fixed-time-observer" | "ftuo-assumption-2" => {
            (&[17], &["ftuo-ismc"], false)
        }
        "ftuo-ismc-tracking" => (&[15, 16], &["ftuo-ismc", "ismc-disturbed"], false),
        "ftuo-chattering-free" => (&[], &["ftuo-ismc"], false),
        "laws-fixed-time" | "observers-fixed-time" | "printed-lemma1" => (&[], &[], true),
        other => panic!("a claim the test does not know: {other}"),
    }
}

/// The bound each claim is held against, from the statement it tests (Lemma
/// 2's T₀ for the reaching time, Theorem 1's T_f1 for the ISMC's settling,
/// Theorems 2–3's T_f for the observer laws) and the numbers of
/// `summary.json`.
fn expected_bound(claim: &str, summary: &Value) -> String {
    let bounds = |run: &str| &summary["runs"][run]["bounds"];
    let total = |run: &str| {
        bounds(run)["total"]
            .as_f64()
            .map_or("undefined".to_string(), |t| format!("{t:.3} s"))
    };
    let criteria = &summary["criteria"];
    match claim {
        "ismc-reaching" => format!(
            "T₀ = {:.3} s (Lemma 2)",
            bounds("ismc-case1")["reaching"].as_f64().unwrap()
        ),
        "ismc-fixed-time" | "initial-condition-independence" => {
            format!("T_f1 = {} (Theorem 1)", total("ismc-case1"))
        }
        "ftdo-ismc-tracking" => format!("T_f = {} (Theorem 2)", total("ftdo-ismc")),
        "ftuo-ismc-tracking" => format!("T_f = {} (Theorem 3)", total("ftuo-ismc")),
        "ftdo-fixed-time-observer" | "ftuo-fixed-time-observer" => "t_obs after (30)/(38)".into(),
        "ftdo-assumption-1" | "ftuo-assumption-2" => "sup|rate| < β per axis".into(),
        "ftdo-estimation" | "ftuo-estimation" => format!(
            "band < {} % of peak |x|",
            criteria["estimation_band_fraction"].as_f64().unwrap() * 100.0
        ),
        "ftdo-chattering-free" | "ftuo-chattering-free" => format!(
            "TV ratio < {}",
            criteria["chattering_ratio_limit"].as_f64().unwrap()
        ),
        _ => "bounded time over the decades".into(),
    }
}

/// Each claim's row: its verdict (attribute and badge), the bound, the
/// figure and run links of [`expected_links`] with each run's numbers as
/// `summary.json` holds them, and the count of its decade sweeps.
fn check_claims(html: &str, summary: &Value) {
    let claims = summary["claims"].as_array().unwrap();
    let rows = between(html, "<tr id=\"claim-", "</tr>");
    assert_eq!(rows.len(), claims.len(), "a row per claim");
    for (row, c) in rows.iter().zip(claims) {
        let (id, verdict) = (c["id"].as_str().unwrap(), c["verdict"].as_str().unwrap());
        assert!(
            row.starts_with(&format!(
                "{id}\" class=\"claim\" data-claim=\"{id}\" data-verdict=\"{verdict}\""
            )),
            "{id}: {}",
            &row[..row.len().min(120)]
        );
        let badge = format!(
            "<span class=\"verdict {}\">{verdict}</span>",
            verdict.replace(' ', "-")
        );
        assert!(row.contains(&badge), "{id}: no badge {badge}");
        let cells = between(row, "<td>", "</td>");
        assert_eq!(unescape(cells[3]), expected_bound(id, summary), "{id}");
        let (figures, runs, sweeps) = expected_links(id);
        let linked: Vec<u32> = between(row, "<a href=\"#fig-", "\"")
            .iter()
            .map(|n| n.parse().unwrap())
            .collect();
        assert_eq!(linked, figures, "{id}: figure links");
        assert_eq!(
            between(row, "<a href=\"#run-", "\""),
            runs,
            "{id}: run links"
        );
        let numbers = between(row, "<pre>", "</pre>");
        assert_eq!(
            numbers.len(),
            runs.len() + usize::from(sweeps),
            "{id}: a block of numbers per run (and one for the sweeps)"
        );
        for (run, pre) in runs.iter().zip(numbers) {
            let shown: Value = serde_json::from_str(&unescape(pre)).unwrap();
            assert_eq!(shown, summary["runs"][*run], "{id}: {run}'s numbers");
        }
        let n = summary["fixed_time"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["claim_id"] == id)
            .count();
        let link = format!("<a href=\"#fixed-time\">{n} sweeps</a>");
        assert_eq!(row.contains(&link), sweeps, "{id}: {link}");
        assert!(!sweeps || n > 0, "{id}: no sweep");
    }
}

/// The decade sweeps' table: a row per entry, its claim, verdict and bound.
fn check_fixed_time(html: &str, summary: &Value) {
    let section = between(html, "<section id=\"fixed-time\">", "</section>")[0];
    let rows = between(section, "<tr><td>", "</tr>");
    let entries = summary["fixed_time"].as_array().unwrap();
    assert_eq!(rows.len(), entries.len());
    for (row, e) in rows.iter().zip(entries) {
        let v = e["verdict"].as_str().unwrap();
        assert!(row.starts_with(&format!("{}</td>", e["claim_id"].as_str().unwrap())));
        assert!(row.contains(&format!(">{v}</span>")), "{row}");
        let bound = e["bound"]
            .as_f64()
            .map_or("—".to_string(), |b| format!("{b:.3} s"));
        assert!(row.contains(&format!("<td>{bound}</td>")), "{row}");
    }
}

/// The trace CSV's column `name` as (t, value) pairs.
fn column(csv: &str, name: &str) -> Vec<(f64, f64)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| {
            let cells: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            (cells[0], cells[k])
        })
        .collect()
}

/// A chart series against its CSV column: every sample up to t = 2 s to
/// four significant digits, and after it the same largest and smallest
/// value (the decimation keeps each bucket's extremes).
fn check_series(points: &Value, truth: &[(f64, f64)], what: &str) {
    let points: Vec<(f64, f64)> = points
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let close = |a: f64, b: f64| (a - b).abs() <= 5e-4 * b.abs() + 1e-12;
    let early: Vec<_> = truth.iter().filter(|p| p.0 <= 2.0).collect();
    assert!(
        points.len() > early.len(),
        "{what}: {} points",
        points.len()
    );
    for (p, q) in points.iter().zip(&early) {
        assert!(
            close(p.0, q.0) && close(p.1, q.1),
            "{what}: {p:?} against {q:?}"
        );
    }
    let extreme = |pts: &mut dyn Iterator<Item = f64>| {
        pts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        })
    };
    let (lo, hi) = extreme(&mut points.iter().filter(|p| p.0 > 2.0).map(|p| p.1));
    let (tlo, thi) = extreme(&mut truth.iter().filter(|p| p.0 > 2.0).map(|p| p.1));
    assert!(
        close(lo, tlo) && close(hi, thi),
        "{what}: [{lo}, {hi}] against [{tlo}, {thi}]"
    );
}

/// Per run of `summary.json`: its block holds its own charts (three, four
/// with an observer), each marked with the run's T*, T₀, t_obs and whole-time
/// bound, and s, τ and the estimate against the truth are the trace CSV's.
fn check_traces(html: &str, summary: &Value, out: &Path) {
    let data = charts(html);
    let all = data["charts"].as_array().unwrap();
    for (name, run) in summary["runs"].as_object().unwrap() {
        let observer = !run["observer"].is_null();
        // From the run's heading to the next run's, or the section's end.
        let open = format!("<div class=\"run\" id=\"run-{name}\">");
        let rest = &html[html
            .find(&open)
            .unwrap_or_else(|| panic!("no block for {name}"))
            + open.len()..];
        let block = &rest[..["<div class=\"run\"", "</section>"]
            .iter()
            .filter_map(|end| rest.find(end))
            .min()
            .unwrap()];
        let mut keys = vec!["errors", "surface", "tau"];
        if observer {
            keys.push("estimate");
        }
        let ids: Vec<String> = keys.iter().map(|k| format!("chart-{name}-{k}")).collect();
        assert_eq!(between(block, "<div id=\"", "\""), ids, "{name}'s block");
        let b = &run["bounds"];
        let f = |k: &str| b[k].as_f64().unwrap();
        let mut markers = vec![
            (
                f("reaching_least_upper_bound"),
                format!("T* = {:.2} s", f("reaching_least_upper_bound")),
            ),
            (f("reaching"), format!("T₀ = {:.2} s", f("reaching"))),
        ];
        let t_obs = b["observer"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_f64)
            .reduce(f64::max);
        if let Some(t) = t_obs {
            markers.push((t, format!("t_obs = {t:.2} s")));
        }
        if let Some(total) = b["total"].as_f64() {
            let which = if observer {
                "T_f = t_obs + T₀ + t_f"
            } else {
                "T_f1 = T₀ + t_f"
            };
            markers.push((
                total,
                format!("{which} = {total:.2} s (t_f = {:.2} s)", f("lemma1")),
            ));
        }
        let csv = std::fs::read_to_string(out.join("traces").join(format!("{name}.csv"))).unwrap();
        for id in &ids {
            let chart = all
                .iter()
                .find(|c| c["id"] == id.as_str())
                .unwrap_or_else(|| panic!("no {id}"));
            let shown: Vec<(f64, String)> = chart["markers"]
                .as_array()
                .unwrap()
                .iter()
                .map(|m| {
                    (
                        m["t"].as_f64().unwrap(),
                        m["label"].as_str().unwrap().to_string(),
                    )
                })
                .collect();
            assert_eq!(shown, markers, "{id}'s marked times");
            assert_eq!(chart["log_allowed"], id.ends_with("errors"), "{id}");
            let series = chart["series"].as_array().unwrap();
            let labels: Vec<&str> = series
                .iter()
                .map(|s| s["label"].as_str().unwrap())
                .collect();
            let (truth, hat) = if run["observer"]["estimates"] == "Phi" {
                ("Φ", "Φ̂")
            } else {
                ("d", "d̂")
            };
            let columns: Vec<(String, String)> = match id.rsplit('-').next().unwrap() {
                "errors" => {
                    assert_eq!(labels, ["‖η_e‖", "‖σ_e‖"]);
                    continue;
                }
                "surface" => (1..=3)
                    .map(|i| (format!("s{i}"), format!("s_{i}")))
                    .collect(),
                "tau" => (1..=3)
                    .map(|i| (format!("τ{i}"), format!("tau_{i}")))
                    .collect(),
                _ => (1..=3)
                    .flat_map(|i| {
                        [
                            (format!("{truth}{i}"), format!("true_{i}")),
                            (format!("{hat}{i}"), format!("est_{i}")),
                        ]
                    })
                    .collect(),
            };
            assert_eq!(
                labels,
                columns.iter().map(|c| c.0.as_str()).collect::<Vec<_>>(),
                "{id}"
            );
            for (s, (label, col)) in series.iter().zip(&columns) {
                check_series(&s["points"], &column(&csv, col), &format!("{id} {label}"));
            }
        }
    }
}

/// The errata table (the derivations with a printed form, in order) and the
/// provenance's step levels per run.
fn check_errata_and_provenance(html: &str, summary: &Value) {
    let table = between(html, "<table id=\"errata-table\">", "</table>")[0];
    let shown: Vec<String> = between(table, "<tr><td>", "</td>")
        .into_iter()
        .map(unescape)
        .collect();
    let printed: Vec<&str> = summary["derivations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| !d["printed"].is_null())
        .map(|d| d["id"].as_str().unwrap())
        .collect();
    assert!(!printed.is_empty());
    assert_eq!(shown, printed, "errata rows");
    let provenance = between(html, "<section id=\"provenance\">", "</section>")[0];
    for (name, run) in summary["runs"].as_object().unwrap() {
        let row = format!("<tr><th>step levels, {name}</th>");
        match run["step_convergence"]["steps"].as_array() {
            Some(steps) => {
                let levels: Vec<String> = steps
                    .iter()
                    .map(|h| format!("{:e}", h.as_f64().unwrap()))
                    .collect();
                assert!(
                    provenance.contains(&format!("{row}<td>{}</td></tr>", levels.join(", "))),
                    "{name}: {row}"
                );
            }
            None => assert!(!provenance.contains(&row), "{name} has no step study"),
        }
    }
    let h = summary["integration"]["step"].as_f64().unwrap();
    assert!(provenance.contains(&format!("; h = {h} s,")), "the step");
}

/// Every check above on the page `reproduce` wrote to `out`.
pub(crate) fn check_report_page(out: &Path) {
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    check_claims(&html, &summary);
    check_fixed_time(&html, &summary);
    check_traces(&html, &summary, out);
    check_errata_and_provenance(&html, &summary);
}
