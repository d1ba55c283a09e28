//! `report.html`: one self-contained page of the reproduction — the claims
//! with their verdicts, the numbers and bounds behind each, the figures of
//! Section 5 (and Figure 18) inline, each run's traces as interactive
//! charts, the errata checks and the run's provenance. It works opened from
//! disk with the network off: the figures are inline SVG, the traces JSON
//! in the page, the charts a small script of this crate (`chart.js`, no
//! library: see `docs/report_html.md` for why).

mod claim_links;
mod traces;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::error::ReportError;
use super::schema::{RunOutcome, Summary};

const CSS: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("chart.js");

/// Where the page came from: the crate's version, the commit where known,
/// the command that wrote it.
#[derive(Debug, Clone)]
pub(crate) struct Provenance {
    /// `CARGO_PKG_VERSION`.
    pub version: &'static str,
    /// `git rev-parse --short HEAD` in the working directory, if it answers.
    pub commit: Option<String>,
    /// The process's command line.
    pub command: String,
}

impl Provenance {
    /// Of this process, now.
    pub(crate) fn of_this_process() -> Self {
        let commit = std::process::Command::new("git")
            .args(["rev-parse", "--short", "HEAD"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty());
        Self {
            version: env!("CARGO_PKG_VERSION"),
            commit,
            command: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join(" "),
        }
    }
}

/// A figure as the page inlines it.
pub(crate) struct PageFigure {
    /// Its number (the file `figNN.svg`).
    pub number: u8,
    /// Its caption, as the SVG's first text line (XML text, escaped already).
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// HTML text of `s` (the five characters that markup reads).
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The figures `figNN.svg` of `dir` whose numbers are in `numbers` (those
/// this run wrote: a folder used before may hold others), in number order,
/// with their captions.
pub(crate) fn read_figures(dir: &Path, numbers: &[u8]) -> Result<Vec<PageFigure>, ReportError> {
    let io = |e| ReportError::Io {
        path: dir.to_path_buf(),
        source: e,
    };
    let mut figures = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let Some(number) = name
            .strip_prefix("fig")
            .and_then(|n| n.strip_suffix(".svg"))
            .and_then(|n| n.parse::<u8>().ok())
        else {
            continue;
        };
        if !numbers.contains(&number) {
            continue;
        }
        let svg = std::fs::read_to_string(&path).map_err(|e| ReportError::Io {
            path: path.clone(),
            source: e,
        })?;
        let caption = svg
            .split_once("<text")
            .and_then(|(_, rest)| rest.split_once('>'))
            .and_then(|(_, rest)| rest.split_once("</text>"))
            .map(|(text, _)| text.trim().to_string())
            .unwrap_or_else(|| format!("Figure {number}"));
        figures.push(PageFigure {
            number,
            caption,
            svg,
        });
    }
    figures.sort_by_key(|f| f.number);
    Ok(figures)
}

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

fn figures_section(html: &mut String, figures: &[PageFigure]) {
    if figures.is_empty() {
        return;
    }
    html.push_str("<section id=\"figures\"><h2>Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            html,
            "<figure class=\"paper-figure\" id=\"fig-{n}\">{svg}<figcaption>{cap}</figcaption></figure>",
            n = f.number,
            svg = f.svg.trim_start_matches("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"),
            cap = f.caption,
        );
    }
    html.push_str("</section>\n");
}

fn traces_section(
    html: &mut String,
    charts: &[traces::Chart],
    runs: &BTreeMap<String, RunOutcome>,
) {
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
        for c in charts.iter().filter(|c| &c.run == name) {
            let _ = writeln!(
                html,
                "<div class=\"chart\"><h4>{}</h4><div id=\"{}\"></div></div>",
                escape(&c.title),
                escape(&c.id)
            );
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
        "<section id=\"provenance\"><h2>Provenance</h2><table><tbody><tr><th>version</th><td>asv-fixed-time {}</td></tr><tr><th>commit</th><td>{}</td></tr><tr><th>command</th><td><code>{}</code></td></tr><tr><th>integration</th><td>{}; h = {} s, horizon {} s, recorded every {} s</td></tr>",
        p.version,
        escape(p.commit.as_deref().unwrap_or("unknown")),
        escape(&p.command),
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
pub(crate) fn page(
    summary: &Summary,
    runs: &BTreeMap<String, RunOutcome>,
    figures: &[PageFigure],
    provenance: &Provenance,
) -> String {
    let charts = traces::all_charts(runs);
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>asv-fixed-time: Cui &amp; Sun (2020) reproduced</title><style>{CSS}</style></head><body>\n<h1>Fixed-time trajectory tracking of an ASV (Cui &amp; Sun, Complexity 2020), reproduced</h1>\n<nav><a href=\"#claims\">claims</a><a href=\"#fixed-time\">fixed time</a><a href=\"#figures\">figures</a><a href=\"#traces\">traces</a><a href=\"#errata\">errata</a><a href=\"#provenance\">provenance</a></nav>\n"
    );
    claims_section(&mut html, summary, figures);
    fixed_time_section(&mut html, summary);
    figures_section(&mut html, figures);
    traces_section(&mut html, &charts, runs);
    errata_section(&mut html, summary);
    provenance_section(&mut html, summary, provenance);
    // Every `<` as its JSON escape, so that no text of a run (a scenario's
    // name) can close the data's script element or open a comment in it.
    let data = serde_json::json!({ "charts": charts })
        .to_string()
        .replace('<', "\\u003c");
    let _ = write!(
        html,
        "<script type=\"application/json\" id=\"trace-data\">{data}</script>\n<script>{SCRIPT}</script>\n</body></html>\n"
    );
    html
}

/// Writes `out/report.html` from `summary`, the runs and the figures
/// `figure_numbers` that this run wrote to `out/figures`.
pub(crate) fn write_html(
    out: &Path,
    summary: &Summary,
    runs: &BTreeMap<String, RunOutcome>,
    figure_numbers: &[u8],
) -> Result<(), ReportError> {
    let figures = read_figures(&out.join("figures"), figure_numbers)?;
    let html = page(summary, runs, &figures, &Provenance::of_this_process());
    let path = out.join("report.html");
    std::fs::write(&path, html).map_err(|e| ReportError::Io { path, source: e })
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn the_five_markup_characters_are_escaped() {
        assert_eq!(
            escape(r#"<a href="x">T₀ & 'T*'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;T₀ &amp; &#39;T*&#39;&lt;/a&gt;"
        );
    }
}
