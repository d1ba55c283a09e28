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
                        (Mark::Crosses, _) => Line::None,
                        (_, Stroke::Solid) => Line::Solid,
                        (_, Stroke::Dashed) => Line::Dashed,
                        (_, Stroke::Dotted) => Line::Dotted,
                    },
                    dots: s.mark != Mark::Line || s.points.len() == 1,
                    points: s.points.iter().map(|p| [p.0, p.1]).collect(),
                })
                .collect();
            let positive = series.iter().flat_map(|s| &s.points).all(|p| p[1] > 0.0);
            Chart {
                id: format!("chart-study-{k}"),
                group: study.name().to_string(),
                title: panel.y_label.clone() + " against " + &panel.x_label,
                x_label: panel.x_label.clone(),
                y_label: panel.y_label.clone(),
                log_allowed: positive,
                series,
                markers: Vec::new(),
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
            (Some(lo), Some(hi)) if !judged.is_empty() => format!(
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

/// Every row, its cells those of the CSV.
fn rows_section(html: &mut String, csv: &str) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap_or("");
    let _ = write!(
        html,
        "<section id=\"rows\"><h2>Every run</h2><p>The cells of the study's CSV (an empty cell: not settled, no bound, not diverged).</p><div class=\"wide\"><table id=\"rows-table\"><thead><tr>"
    );
    for name in header.split(',') {
        let _ = write!(html, "<th>{}</th>", escape(name));
    }
    html.push_str("</tr></thead><tbody>\n");
    for line in lines {
        html.push_str("<tr>");
        for cell in line.split(',') {
            let _ = write!(html, "<td>{}</td>", escape(cell));
        }
        html.push_str("</tr>\n");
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
        escape(study.kind().question()),
        rows.len(),
        escape(name)
    );
    summary_section(&mut body, rows);
    figures_section(&mut body, svg);
    body.push_str("<section id=\"charts\"><h2>The figure's data</h2><p>Wheel over the chart zooms its x axis, dragging pans it, a double click (or <i>reset zoom</i>) shows it whole.</p>\n");
    for c in &charts {
        let _ = writeln!(
            body,
            "<div class=\"chart\"><h4>{}</h4><div id=\"{}\"></div></div>",
            escape(&c.title),
            escape(&c.id)
        );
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
