//! `report.html`: one self-contained page of the reproduction — the claims
//! with their verdicts, the numbers and bounds behind each, the figures of
//! Section 5 (and Figure 18) inline, each run's traces as interactive
//! charts, the errata checks and the run's provenance. It works opened from
//! disk with the network off: the figures are inline SVG, the traces JSON
//! in the page, the charts a small script of this crate (`chart.js`, no
//! library: see `docs/report_html.md` for why). The frame, the escaping,
//! the inlined figures and the charts' data are [`crate::page`]'s.

mod claim_links;
mod traces;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::error::ReportError;
use super::schema::{RunOutcome, Summary};
use crate::page::{self, escape, figures_section, Chart, PageFigure, Provenance};

/// The verdict's word as `summary.json` writes it.
fn verdict_word<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn json<T: Serialize>(v: &T) -> String {
    serde_json::to_string_pretty(v).unwrap_or_default()
}

fn claims_section(html: &mut String, summary: &Summary, figures: &[PageFigure]) {
    html.push_str("<section id=\"claims\"><h2>Claims and verdicts</h2>\n");
    html.push_str("<table id=\"claims-table\"><thead><tr><th>claim</th><th>verdict</th><th>key numbers</th><th>held against</th><th>evidence</th></tr></thead><tbody>\n");
    for c in &summary.claims {
        let verdict = verdict_word(&c.verdict);
        let links = claim_links::links(&c.id);
        let mut evidence = String::new();
        for n in links.figures {
            if figures.iter().any(|f| f.number == *n) {
                let _ = write!(evidence, "<a href=\"#fig-{n}\">Figure {n}</a> ");
            }
        }
        for r in links.runs {
            if let Some(run) = summary.runs.get(*r) {
                let _ = write!(
                    evidence,
                    "<details><summary><a href=\"#run-{r}\">{r}</a>: numbers</summary><pre>{}</pre></details>",
                    escape(&json(run))
                );
            }
        }
        if links.sweeps {
            let picked: Vec<_> = summary
                .fixed_time
                .iter()
                .filter(|e| e.claim_id.id() == c.id)
                .collect();
            let _ = write!(
                evidence,
                "<details><summary><a href=\"#fixed-time\">{} sweeps</a>: numbers</summary><pre>{}</pre></details>",
                picked.len(),
                escape(&json(&picked))
            );
        }
        let _ = writeln!(
            html,
            "<tr id=\"claim-{id}\" class=\"claim\" data-claim=\"{id}\" data-verdict=\"{v}\"><td><b>{id}</b><br>{claim}<br><small>{source}</small></td><td><span class=\"verdict {cls}\">{v}</span></td><td>{ev}</td><td>{bound}</td><td>{evidence}</td></tr>",
            id = escape(&c.id),
            claim = escape(&c.claim),
            source = escape(&c.source),
            v = escape(&verdict),
            cls = verdict.replace(' ', "-"),
            ev = escape(&c.evidence),
            bound = escape(&claim_links::bound_text(&c.id, summary)),
        );
    }
    html.push_str("</tbody></table></section>\n");
}

fn fixed_time_section(html: &mut String, summary: &Summary) {
    if summary.fixed_time.is_empty() {
        return;
    }
    html.push_str("<section id=\"fixed-time\"><h2>Fixed time over decades of initial error</h2>\n<table><thead><tr><th>claim</th><th>sweep</th><th>verdict</th><th>bound</th><th>evidence</th></tr></thead><tbody>\n");
    for e in &summary.fixed_time {
        let g = &e.sweep;
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td><span class=\"verdict {cls}\">{v}</span></td><td>{}</td><td>{}</td></tr>",
            e.claim_id.id(),
            escape(&g.claim),
            g.bound.map_or("—".to_string(), |b| format!("{b:.3} s")),
            escape(&g.evidence),
            v = verdict_word(&g.verdict),
            cls = verdict_word(&g.verdict).replace(' ', "-"),
        );
    }
    html.push_str("</tbody></table></section>\n");
}

fn traces_section(html: &mut String, charts: &[Chart], runs: &BTreeMap<String, RunOutcome>) {
    html.push_str("<section id=\"traces\"><h2>Traces</h2>\n<p>Wheel over a chart zooms its time axis, dragging pans it, a double click (or <i>reset zoom</i>) shows the whole run. Dotted lines mark the run's theoretical times. ");
    let _ = writeln!(
        html,
        "Every recorded sample is drawn up to t = {} s; after it, each {} samples give their smallest and largest value.</p>",
        traces::FULL_RESOLUTION_UNTIL,
        traces::BUCKET
    );
    for (name, run) in runs {
        let _ = writeln!(
            html,
            "<div class=\"run\" id=\"run-{n}\"><h3>{n} <small>({law}, Section {sec})</small></h3><div class=\"charts\">",
            n = escape(name),
            law = escape(run.summary.law.name()),
            sec = escape(&run.summary.section),
        );
        for c in charts.iter().filter(|c| &c.group == name) {
            page::chart_host(html, c);
        }
        html.push_str("</div></div>\n");
    }
    html.push_str("</section>\n");
}

fn errata_section(html: &mut String, summary: &Summary) {
    let errata: Vec<_> = summary
        .derivations
        .iter()
        .filter(|d| d.printed.is_some())
        .collect();
    let _ = writeln!(
        html,
        "<section id=\"errata\"><h2>Errata: the printed forms and their readings</h2><p>{} of the {} SymPy checks of <code>verification/</code> compare a printed equation with its reading (<code>docs/errata.md</code>).</p>",
        errata.len(),
        summary.derivations.len()
    );
    html.push_str("<table id=\"errata-table\"><thead><tr><th>check</th><th>equation</th><th>statement</th><th>as printed</th><th>as read</th><th>detail</th></tr></thead><tbody>\n");
    for d in errata {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&d.id),
            escape(&d.equation),
            escape(&d.statement),
            escape(d.printed.as_deref().unwrap_or("")),
            escape(&d.corrected),
            escape(&d.detail),
        );
    }
    html.push_str("</tbody></table></section>\n");
}

fn provenance_section(html: &mut String, summary: &Summary, p: &Provenance) {
    let i = &summary.integration;
    let _ = writeln!(
        html,
        "<section id=\"provenance\"><h2>Provenance</h2><table><tbody>{}<tr><th>integration</th><td>{}; h = {} s, horizon {} s, recorded every {} s</td></tr>",
        p.rows(),
        escape(&i.method),
        i.step,
        i.horizon,
        i.record_interval,
    );
    for (name, r) in &summary.runs {
        if let Some(sc) = &r.step_convergence {
            let steps: Vec<String> = sc.steps.iter().map(|h| format!("{h:e}")).collect();
            let _ = writeln!(
                html,
                "<tr><th>step levels, {}</th><td>{}</td></tr>",
                escape(name),
                steps.join(", ")
            );
        }
    }
    html.push_str("</tbody></table></section>\n");
}

/// The page of `summary`, the runs' traces and `figures`.
pub(crate) fn report_page(
    summary: &Summary,
    runs: &BTreeMap<String, RunOutcome>,
    figures: &[PageFigure],
    provenance: &Provenance,
) -> String {
    let charts = traces::all_charts(runs);
    let mut body = String::new();
    claims_section(&mut body, summary, figures);
    fixed_time_section(&mut body, summary);
    figures_section(&mut body, figures);
    traces_section(&mut body, &charts, runs);
    errata_section(&mut body, summary);
    provenance_section(&mut body, summary, provenance);
    page::document(
        "asv-fixed-time: Cui & Sun (2020) reproduced",
        "Fixed-time trajectory tracking of an ASV (Cui &amp; Sun, Complexity 2020), reproduced",
        &[
            ("claims", "claims"),
            ("fixed-time", "fixed time"),
            ("figures", "figures"),
            ("traces", "traces"),
            ("errata", "errata"),
            ("provenance", "provenance"),
        ],
        &body,
        &charts,
    )
}

/// Writes `out/report.html` from `summary`, the runs and the figures
/// `figure_numbers` that this run wrote to `out/figures`.
pub(crate) fn write_html(
    out: &Path,
    summary: &Summary,
    runs: &BTreeMap<String, RunOutcome>,
    figure_numbers: &[u8],
) -> Result<(), ReportError> {
    let figures =
        page::read_figures(&out.join("figures"), figure_numbers).map_err(|e| ReportError::Io {
            path: e.path,
            source: e.source,
        })?;
    let html = report_page(summary, runs, &figures, &Provenance::of_this_process());
    let path = out.join("report.html");
    std::fs::write(&path, html).map_err(|e| ReportError::Io { path, source: e })
}
