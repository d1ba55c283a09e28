//! A study's page, `DIR/STUDY-report.html` of `sweep`: every run's row is
//! the CSV's, the per-law counts are those of the CSV, the figure is
//! inline, the interactive chart's points are the CSV's (log₁₀ r, settling
//! time to 1e-3), the runs that never settled are dots without a line, and
//! the page names no URL. The expected values are read from the CSV the
//! same call wrote, by a parser of this file, not from the page's code. The
//! page in a real browser: tests/browser/test_study_page.py.

use std::collections::BTreeMap;

use asv_fixed_time::studies::{sweep, Study};

/// Decades 10¹ and 10² of initial error, one direction each, the three
/// laws of the fixed-time study: 6 runs.
fn study(horizon: f64) -> Study {
    Study::from_toml(&format!(
        "study = \"fixed-time\"\nseed = 3\ndecades = [1, 2]\nsamples_per_decade = 1\nhorizon = {horizon}\nlaws = [\"fixed-time\", \"finite-time\", \"exponential\"]\n"
    ))
    .unwrap()
}

/// What one sweep wrote: the CSV's cells (header first) and the page.
struct Written {
    /// The CSV, a `Vec` of cells per line.
    csv: Vec<Vec<String>>,
    /// The page's text.
    html: String,
}

/// Sweeps `study` into a fresh directory and reads what it wrote.
fn run(study: &Study) -> Written {
    let dir = tempfile::tempdir().unwrap();
    sweep(study, dir.path(), &|| {}).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("fixed-time.csv")).unwrap();
    let html = std::fs::read_to_string(dir.path().join("fixed-time-report.html")).unwrap();
    Written {
        csv: csv
            .lines()
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect(),
        html,
    }
}

/// The text between `open` and the next `close` after each `open`.
pub(crate) fn between<'a>(text: &'a str, open: &str, close: &str) -> Vec<&'a str> {
    text.split(open)
        .skip(1)
        .filter_map(|rest| rest.split_once(close).map(|(inside, _)| inside))
        .collect()
}

/// The text of HTML `s` (the escapes the page writes undone).
pub(crate) fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The cells of the rows table, header first.
fn table(html: &str) -> Vec<Vec<String>> {
    let table = between(html, "<table id=\"rows-table\">", "</table>")[0];
    let mut out = vec![between(table, "<th>", "</th>")
        .into_iter()
        .map(unescape)
        .collect::<Vec<_>>()];
    for row in between(table, "<tr>", "</tr>").into_iter().skip(1) {
        out.push(
            between(row, "<td>", "</td>")
                .into_iter()
                .map(unescape)
                .collect(),
        );
    }
    out
}

/// The index of the CSV column `name`.
fn column(csv: &[Vec<String>], name: &str) -> usize {
    csv[0].iter().position(|c| c == name).unwrap()
}

/// The page's chart data.
pub(crate) fn charts(html: &str) -> serde_json::Value {
    let data = between(
        html,
        "<script type=\"application/json\" id=\"trace-data\">",
        "</script>",
    )[0];
    serde_json::from_str(data).unwrap()
}

/// Catches a table that drops, reorders or rewrites a row or a column, a
/// per-law count taken from the wrong level or law, a figure left off and
/// a link or script fetched from outside.
#[test]
fn the_page_holds_every_row_of_the_csv_its_counts_and_its_figure() {
    let w = run(&study(20.0));
    assert_eq!(w.csv.len(), 7, "6 runs and a header");
    assert_eq!(table(&w.html), w.csv, "the rows table is not the CSV");
    let law = column(&w.csv, "law");
    let settle =
        ["1e-1", "1e-2", "1e-3"].map(|l| column(&w.csv, &format!("settle_max_eta_sigma_{l}")));
    let diverged = column(&w.csv, "diverged_at");
    let (bound, held) = (column(&w.csv, "bound"), column(&w.csv, "bound_held"));
    for name in ["fixed-time", "finite-time", "exponential"] {
        let rows: Vec<&Vec<String>> = w.csv[1..].iter().filter(|r| r[law] == name).collect();
        let tag = format!(
            "<tr class=\"law\" data-law=\"{name}\" data-runs=\"{}\" data-diverged=\"{}\">",
            rows.len(),
            rows.iter().filter(|r| !r[diverged].is_empty()).count()
        );
        let summary = between(&w.html, &tag, "</tr>");
        assert_eq!(summary.len(), 1, "no summary row {tag}");
        for (k, col) in settle.iter().enumerate() {
            let settled = rows.iter().filter(|r| !r[*col].is_empty()).count();
            assert!(
                summary[0].contains(&format!("<td data-level=\"{k}\">{settled}</td>")),
                "{name}: settled to level {k} should be {settled}: {}",
                summary[0]
            );
        }
        // The largest settling time to 1e-3, from the CSV's column.
        let largest = rows
            .iter()
            .filter_map(|r| r[settle[2]].parse::<f64>().ok())
            .reduce(f64::max)
            .map_or("—".to_string(), |t| format!("{t:.3}"));
        assert!(
            summary[0].contains(&format!("<td>{largest}</td><td>")),
            "{name}: the largest settling time should be {largest}: {}",
            summary[0]
        );
        // Theorem 1's bound where the law has one (the fixed-time law's
        // T₀ + t_f, one value for every run), with the runs within it.
        let bounds: Vec<f64> = rows.iter().filter_map(|r| r[bound].parse().ok()).collect();
        let cell = match bounds.first() {
            None => "no bound".to_string(),
            Some(b) => format!(
                "{} of {} (bound {b:.3} s)",
                rows.iter().filter(|r| r[held] == "true").count(),
                bounds.len()
            ),
        };
        assert!(
            summary[0].ends_with(&format!("<td>{cell}</td>")),
            "{name}: the bound's cell should be {cell}: {}",
            summary[0]
        );
    }
    assert!(
        w.html.contains("2 of 2 (bound "),
        "the fixed-time law's bound is not shown"
    );
    // The figure the sweep drew, inline, with its caption.
    let figure = between(
        &w.html,
        "<figure class=\"paper-figure\" id=\"fig-1\">",
        "</figure>",
    );
    assert_eq!(figure.len(), 1, "the figure is not on the page");
    assert!(figure[0].contains("<svg") && figure[0].contains("<figcaption>Study fixed-time"));
    // No URL but the SVG namespace's: nothing is fetched.
    let rest = w.html.replace("http://www.w3.org/2000/svg", "");
    assert!(!rest.contains("://"), "the page names a URL");
    assert!(!rest.contains(" src="), "the page loads a resource");
}

/// The chart's lines are (log₁₀ r, settling time to 1e-3) of the CSV, a
/// line per law with a dot at each point. Catches swapped axes, a series
/// given another law's points, an input not taken in log₁₀, and dots lost.
#[test]
fn the_chart_draws_the_csvs_settling_times_against_the_decade() {
    let w = run(&study(20.0));
    let (law, r, t) = (
        column(&w.csv, "law"),
        column(&w.csv, "r"),
        column(&w.csv, "settle_max_eta_sigma_1e-3"),
    );
    let mut want: BTreeMap<String, Vec<[f64; 2]>> = BTreeMap::new();
    for row in &w.csv[1..] {
        let x = row[r].parse::<f64>().unwrap().log10();
        want.entry(row[law].clone())
            .or_default()
            .push([x, row[t].parse().unwrap()]);
    }
    let data = charts(&w.html);
    let chart = &data["charts"][0];
    assert_eq!(data["charts"].as_array().unwrap().len(), 1);
    assert!(chart["x_label"].as_str().unwrap().contains("log"));
    assert!(
        chart["note"].is_null(),
        "a note for dots that are not there"
    );
    assert!(
        !w.html.contains("Dots without a line, above the data"),
        "the page explains dots that are not there"
    );
    for (name, mut points) in want {
        points.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let series = chart["series"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| {
                s["label"]
                    .as_str()
                    .unwrap()
                    .starts_with(&format!("{name} ("))
            })
            .unwrap_or_else(|| panic!("no series for {name}"));
        let got: Vec<[f64; 2]> = serde_json::from_value(series["points"].clone()).unwrap();
        assert_eq!(got.len(), points.len(), "{name}");
        for (g, p) in got.iter().zip(&points) {
            assert!(
                (g[0] - p[0]).abs() < 1e-12 && g[1] == p[1],
                "{name}: {g:?} against the CSV's {p:?}"
            );
        }
        assert_eq!(series["line"], "solid", "{name}");
        assert_eq!(series["dots"], true, "{name}");
    }
}

/// With a horizon too short for the finite-time and exponential laws at
/// r = 100 to settle, their runs are dots without a line above the data,
/// at the CSV's inputs, and the per-law counts say so. Catches crosses
/// drawn as a line, lost, or placed at another input.
#[test]
fn runs_that_never_settled_are_dots_without_a_line() {
    let w = run(&study(6.0));
    let (law, r, t) = (
        column(&w.csv, "law"),
        column(&w.csv, "r"),
        column(&w.csv, "settle_max_eta_sigma_1e-3"),
    );
    let never: Vec<f64> = w.csv[1..]
        .iter()
        .filter(|row| row[t].is_empty())
        .map(|row| row[r].parse::<f64>().unwrap().log10())
        .collect();
    assert!(
        !never.is_empty(),
        "every run settled within 6 s: the test needs some that do not"
    );
    let data = charts(&w.html);
    let mut dotted: Vec<f64> = data["charts"][0]["series"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["line"] == "none")
        .inspect(|s| assert_eq!(s["dots"], true))
        .flat_map(|s| {
            s["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p[0].as_f64().unwrap())
        })
        .collect();
    // Above every settled point, and explained by the legend's note.
    let series = data["charts"][0]["series"].as_array().unwrap();
    let top = series
        .iter()
        .filter(|s| s["line"] != "none")
        .flat_map(|s| {
            s["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p[1].as_f64().unwrap())
        })
        .fold(f64::NEG_INFINITY, f64::max);
    for s in series.iter().filter(|s| s["line"] == "none") {
        for p in s["points"].as_array().unwrap() {
            assert!(
                p[1].as_f64().unwrap() > top,
                "a never-settled dot at {p} is not above {top}"
            );
        }
    }
    assert!(data["charts"][0]["note"]
        .as_str()
        .unwrap()
        .contains("did not settle"));
    assert!(w
        .html
        .contains("Dots without a line, above the data, are runs that never settled"));
    let mut never_sorted = never.clone();
    never_sorted.sort_by(f64::total_cmp);
    dotted.sort_by(f64::total_cmp);
    assert_eq!(
        dotted.len(),
        never_sorted.len(),
        "{dotted:?} against {never_sorted:?}"
    );
    for (d, n) in dotted.iter().zip(&never_sorted) {
        assert!((d - n).abs() < 1e-12);
    }
    let settled_fixed = w.csv[1..]
        .iter()
        .filter(|row| row[law] == "fixed-time" && !row[t].is_empty())
        .count();
    assert!(w.html.contains(
        "data-law=\"fixed-time\" data-runs=\"2\" data-diverged=\"0\"><td>fixed-time</td><td>2</td><td>0</td>"
    ));
    assert!(between(&w.html, "data-law=\"fixed-time\"", "</tr>")[0]
        .contains(&format!("<td data-level=\"2\">{settled_fixed}</td>")));
}
