//! A study's page, `DIR/STUDY-report.html` of `sweep`: the question the
//! study asks, a summary per law, its figure inline and as an interactive
//! chart (zoom and pan on the study's input), every run's row (the cells of
//! `STUDY.csv`, so the page and the file cannot disagree), the study as run
//! and the provenance. The frame, escaping and charts are
//! [`crate::page`]'s, shared with the Section 5 report's `report.html`.
//!
//! A study keeps no traces (a run is a CSV row, [`Row`]), so the page's
//! chart is the study's figure data, not a run's signals.

use std::fmt::Write as _;

use crate::page::{self, escape, figures_section, Chart, ChartSeries, Line, PageFigure};
use crate::plot::{Figure, Mark, Stroke};

use super::*;

/// The CSS colour of a figure's RGB.
fn css(c: crate::plot::Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// The figure's panels as charts, series for series: its lines (solid,
/// dashed, dotted) with their dots, and the crosses of the runs that never
/// settled as dots alone.
pub(super) fn figure_charts(study: &Study, figure: &Figure) -> Vec<Chart> {
    figure
        .panels
        .iter()
        .enumerate()
        .map(|(k, panel)| {
            let series: Vec<ChartSeries> = panel
                .series
                .iter()
                .map(|s| ChartSeries {
                    label: s.label.clone(),
                    color: css(s.color),
                    line: match (s.mark, s.stroke) {
                        (Mark::Crosses, _) => Line::DotsOnly,
                        (_, Stroke::Solid) => Line::Solid,
                        (_, Stroke::Dashed) => Line::Dashed,
                        (_, Stroke::Dotted) => Line::Dotted,
                    },
                    dots: s.mark != Mark::Line || s.points.len() == 1,
                    points: s.points.iter().map(|p| [p.0, p.1]).collect(),
                })
                .collect();
            let positive = series.iter().flat_map(|s| &s.points).all(|p| p[1] > 0.0);
            // The note says what the dots without a line are: only where
            // there are some.
            let crosses = series.iter().any(|s| s.line == Line::DotsOnly);
            Chart {
                id: format!("chart-study-{k}"),
                group: study.name().to_string(),
                title: panel.y_label.clone() + " against " + &panel.x_label,
                x_label: panel.x_label.clone(),
                y_label: panel.y_label.clone(),
                log_allowed: positive,
                series,
                markers: Vec::new(),
                note: panel.note.clone().filter(|_| crosses),
            }
        })
        .collect()
}

/// Per law, in the order of first appearance: runs, diverged, settled to
/// each level of [`LEVELS`], the largest 1e-3 settling time, and the bound
/// held where the law has one.
fn summary_section(html: &mut String, rows: &[Row]) {
    let mut laws: Vec<&str> = Vec::new();
    for r in rows {
        if !laws.contains(&r.law.as_str()) {
            laws.push(&r.law);
        }
    }
    html.push_str("<section id=\"summary\"><h2>Per law</h2><table id=\"summary-table\"><thead><tr><th>law</th><th>runs</th><th>diverged</th>");
    for level in LEVELS {
        let _ = write!(html, "<th>settled to {level:e}</th>");
    }
    html.push_str(
        "<th>largest settling time to 1e-3 (s)</th><th>within the bound</th></tr></thead><tbody>\n",
    );
    for law in laws {
        let of: Vec<&Row> = rows.iter().filter(|r| r.law == law).collect();
        let diverged = of.iter().filter(|r| r.diverged_at.is_some()).count();
        let _ = write!(
            html,
            "<tr class=\"law\" data-law=\"{l}\" data-runs=\"{n}\" data-diverged=\"{diverged}\"><td>{l}</td><td>{n}</td><td>{diverged}</td>",
            l = escape(law),
            n = of.len(),
        );
        for k in 0..LEVELS.len() {
            let settled = of.iter().filter(|r| r.settling[k].is_some()).count();
            let _ = write!(html, "<td data-level=\"{k}\">{settled}</td>");
        }
        let largest = of
            .iter()
            .filter_map(|r| r.settling[2])
            .reduce(f64::max)
            .map_or("—".to_string(), |t| format!("{t:.3}"));
        let judged: Vec<bool> = of.iter().filter_map(|r| r.bound_held).collect();
        let bounds = of.iter().filter_map(|r| r.bound);
        let held = match (bounds.clone().reduce(f64::min), bounds.reduce(f64::max)) {
            (Some(lo), Some(hi)) => format!(
                "{} of {} (bound {})",
                judged.iter().filter(|h| **h).count(),
                judged.len(),
                if lo == hi {
                    format!("{hi:.3} s")
                } else {
                    format!("{lo:.3}–{hi:.3} s")
                }
            ),
            _ => "no bound".to_string(),
        };
        let _ = writeln!(html, "<td>{largest}</td><td>{held}</td></tr>");
    }
    html.push_str("</tbody></table></section>\n");
}

/// Every row, its cells those of the CSV (read back with the `csv` crate,
/// so a quoted cell would stay one cell).
fn rows_section(html: &mut String, csv: &str) {
    let mut reader = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(csv.as_bytes());
    html.push_str("<section id=\"rows\"><h2>Every run</h2><p>The cells of the study's CSV (an empty cell: not settled, no bound, not diverged).</p><div class=\"wide\"><table id=\"rows-table\">");
    for (k, record) in reader.records().enumerate() {
        // The CSV is this crate's own, so a record that does not parse is
        // not expected; if one did, the page says so in its place.
        let record = match record {
            Ok(record) => record,
            Err(e) => {
                let _ = writeln!(
                    html,
                    "<tr><td>unreadable CSV record: {}</td></tr>",
                    escape(&e.to_string())
                );
                continue;
            }
        };
        let cell = if k == 0 { "th" } else { "td" };
        html.push_str(if k == 0 { "<thead><tr>" } else { "<tr>" });
        for value in &record {
            let _ = write!(html, "<{cell}>{}</{cell}>", escape(value));
        }
        html.push_str(if k == 0 {
            "</tr></thead><tbody>\n"
        } else {
            "</tr>\n"
        });
    }
    html.push_str("</tbody></table></div></section>\n");
}

/// The page of `study`, its `rows`, its figure (data and, where written,
/// the SVG) and `provenance`.
pub(super) fn study_page(
    study: &Study,
    rows: &[Row],
    figure: &Figure,
    svg: &[PageFigure],
    provenance: &page::Provenance,
) -> String {
    let name = study.name();
    let charts = figure_charts(study, figure);
    let mut body = String::new();
    let _ = writeln!(
        body,
        "<p class=\"question\">{}</p><p>{} runs; a run is one row of <code>{}.csv</code>. Settling is max(‖η_e‖∞, ‖σ_e‖∞) of (20) sampled every 10 ms.</p>",
        escape(study.question()),
        rows.len(),
        escape(name)
    );
    summary_section(&mut body, rows);
    figures_section(&mut body, svg);
    body.push_str("<section id=\"charts\"><h2>The figure's data</h2><p>Wheel over the chart zooms its x axis, dragging pans it, a double click (or <i>reset zoom</i>) shows it whole.");
    if charts.iter().any(|c| c.note.is_some()) {
        body.push_str(" Dots without a line, above the data, are runs that never settled, a row per line in its colour (the figure's crosses).");
    }
    body.push_str("</p>\n");
    for c in &charts {
        page::chart_host(&mut body, c);
    }
    body.push_str("</section>\n");
    rows_section(&mut body, &rows_csv(study, rows));
    let _ = writeln!(
        body,
        "<section id=\"study\"><h2>The study as run</h2><pre>{}</pre></section>",
        escape(&serde_json::to_string_pretty(study).unwrap_or_default())
    );
    let _ = writeln!(
        body,
        "<section id=\"provenance\"><h2>Provenance</h2><table><tbody>{}</tbody></table></section>",
        provenance.rows()
    );
    page::document(
        &format!("asv-fixed-time: study {name}"),
        &format!(
            "Study <code>{}</code>, beyond Cui &amp; Sun (2020)",
            escape(name)
        ),
        &[
            ("summary", "per law"),
            ("figures", "figure"),
            ("charts", "chart"),
            ("rows", "every run"),
            ("study", "the study"),
            ("provenance", "provenance"),
        ],
        &body,
        &charts,
    )
}

#[cfg(test)]
mod tests {
    use super::{figure_charts, summary_section};
    use crate::plot::{Figure, Mark, Panel, Rgb, Series, Stroke};
    use crate::studies::{Integrator, Row, Study};

    fn row(law: &str, settling: [Option<f64>; 3], bound: Option<f64>, diverged: bool) -> Row {
        Row {
            index: 0,
            law: law.into(),
            inputs: vec![1.0],
            step: 1e-3,
            settling,
            surface_time: None,
            peak_tau: 1.0,
            chattering_ratio: 1.0,
            bound,
            bound_held: bound.map(|b| settling[2].is_some_and(|t| t <= b)),
            diverged_at: diverged.then_some(2.0),
            extra: Vec::new(),
            integrator: Integrator::Rk4,
            steps: 1,
            rejected_steps: 0,
        }
    }

    /// The per-law row, written out for four runs of one law and two of
    /// another: counts per level, the largest 1e-3 time (not the 1e-2
    /// one), the runs within the bound and the bounds' range. Catches a
    /// level off by one, min for max, a bound range shown as one value,
    /// and a law's runs counted under another.
    #[test]
    fn the_per_law_row_counts_each_level_and_shows_the_bounds_range() {
        let rows = vec![
            row("a", [Some(1.0), Some(2.0), Some(3.0)], Some(5.0), false),
            row("a", [Some(1.0), Some(2.0), Some(7.0)], Some(6.0), false),
            row("a", [Some(1.0), Some(9.5), None], Some(6.0), false),
            row("a", [None, None, None], Some(5.5), true),
            row("b", [Some(0.5), None, None], None, false),
            row("b", [Some(0.25), Some(0.75), Some(1.5)], None, false),
        ];
        let mut html = String::new();
        summary_section(&mut html, &rows);
        assert!(html.contains(
            "<tr class=\"law\" data-law=\"a\" data-runs=\"4\" data-diverged=\"1\"><td>a</td><td>4</td><td>1</td><td data-level=\"0\">3</td><td data-level=\"1\">3</td><td data-level=\"2\">2</td><td>7.000</td><td>1 of 4 (bound 5.000–6.000 s)</td></tr>"
        ), "{html}");
        assert!(html.contains(
            "<tr class=\"law\" data-law=\"b\" data-runs=\"2\" data-diverged=\"0\"><td>b</td><td>2</td><td>0</td><td data-level=\"0\">2</td><td data-level=\"1\">1</td><td data-level=\"2\">1</td><td>1.500</td><td>no bound</td></tr>"
        ), "{html}");
        assert!(html.find("data-law=\"a\"") < html.find("data-law=\"b\""));
    }

    fn series(label: &str, stroke: Stroke, mark: Mark, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            color: Rgb(0, 114, 178),
            stroke,
            mark,
        }
    }

    /// The figure's styles as the chart script reads them, written out:
    /// solid, dashed and dotted lines keep their stroke, crosses become dots
    /// without a line, a lone point of a plain line gets its dot. Catches a
    /// stroke mapped to another, crosses drawn as a line, lost dots, and a
    /// log scale offered over a value ≤ 0 or refused over positive ones.
    #[test]
    fn each_figure_style_maps_to_its_chart_style() {
        let study = Study::preset("fixed-time").unwrap();
        let panel = |series: Vec<Series>| Panel {
            x_label: "x".into(),
            y_label: "y".into(),
            series,
            vertical_lines: Vec::new(),
            x_range: None,
            equal_aspect: false,
            note: None,
        };
        let figure = Figure {
            number: 1,
            heading: "h".into(),
            title: "t".into(),
            panels: vec![
                panel(vec![
                    series(
                        "a",
                        Stroke::Solid,
                        Mark::LineAndDots,
                        vec![(1.0, 2.0), (2.0, 3.0)],
                    ),
                    series("b", Stroke::Dashed, Mark::LineAndDots, vec![(1.0, 1.0)]),
                    series(
                        "c",
                        Stroke::Dotted,
                        Mark::Line,
                        vec![(1.0, 4.0), (2.0, 5.0)],
                    ),
                    series("d", Stroke::Solid, Mark::Crosses, vec![(3.0, 6.0)]),
                    series("e", Stroke::Solid, Mark::Line, vec![(2.0, 7.0)]),
                ]),
                panel(vec![series(
                    "f",
                    Stroke::Solid,
                    Mark::Line,
                    vec![(1.0, 0.0), (2.0, 1.0)],
                )]),
            ],
        };
        let charts = figure_charts(&study, &figure);
        assert_eq!(charts.len(), 2);
        let got: Vec<serde_json::Value> = charts[0]
            .series
            .iter()
            .map(|s| serde_json::json!([s.label, s.line, s.dots, s.points, s.color]))
            .collect();
        let want = serde_json::json!([
            ["a", "solid", true, [[1.0, 2.0], [2.0, 3.0]], "#0072b2"],
            ["b", "dashed", true, [[1.0, 1.0]], "#0072b2"],
            ["c", "dotted", false, [[1.0, 4.0], [2.0, 5.0]], "#0072b2"],
            ["d", "none", true, [[3.0, 6.0]], "#0072b2"],
            ["e", "solid", true, [[2.0, 7.0]], "#0072b2"],
        ]);
        assert_eq!(serde_json::Value::Array(got), want);
        assert!(charts[0].log_allowed, "every value is positive");
        assert!(!charts[1].log_allowed, "a value is 0");
        assert_eq!(
            (charts[0].id.as_str(), charts[1].id.as_str()),
            ("chart-study-0", "chart-study-1")
        );
        assert_eq!(charts[0].x_label, "x");
        assert_eq!(charts[0].y_label, "y");
    }
}
