//! Self-contained HTML pages of Section 5's results and of the studies
//! beyond it: what `report.html` (of `reproduce` and `simulate`) and a
//! study's page (of `sweep`) share. The page's frame with its style sheet
//! and chart script inline ([`document`]), HTML escaping ([`escape`]), the
//! figures inlined as SVG ([`read_figures`], [`figures_section`]), the
//! interactive charts' data ([`Chart`]) and the provenance of the process
//! that wrote the page ([`Provenance`]). A page works opened from disk with
//! the network off.
//!
//! A leaf like `plot`: it knows nothing of the vessel, the laws or the
//! runs (`tests/architecture.rs` checks that it imports nothing of this
//! crate), so that the report and the studies, siblings on the top layer,
//! can both use it. The charts are a small script of this crate
//! (`chart.js`, no library: `docs/report_html.md` says why).

mod chart;

pub(crate) use chart::{Chart, ChartSeries, Line, Marker};

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The style sheet every page inlines (screen and print).
const CSS: &str = include_str!("page.css");
/// The chart script every page inlines.
const SCRIPT: &str = include_str!("chart.js");

/// A file of a page that could not be read.
#[derive(Debug)]
pub(crate) struct ReadError {
    /// The file or directory.
    pub path: PathBuf,
    /// What went wrong.
    pub source: std::io::Error,
}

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
    /// Of this process, now (the commit of the working directory).
    pub(crate) fn of_this_process() -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION"),
            commit: commit_of(Path::new(".")),
            command: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join(" "),
        }
    }

    /// The version, commit and command as three rows of a table.
    pub(crate) fn rows(&self) -> String {
        format!(
            "<tr><th>version</th><td>asv-fixed-time {}</td></tr><tr><th>commit</th><td>{}</td></tr><tr><th>command</th><td><code>{}</code></td></tr>",
            self.version,
            escape(self.commit.as_deref().unwrap_or("unknown")),
            escape(&self.command),
        )
    }
}

/// `git rev-parse --short HEAD` run in `dir`: `None` where git is missing,
/// `dir` is not in a repository or the repository has no commit.
pub(crate) fn commit_of(dir: &Path) -> Option<String> {
    std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(dir)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
}

/// A figure as a page inlines it.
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
pub(crate) fn read_figures(dir: &Path, numbers: &[u8]) -> Result<Vec<PageFigure>, ReadError> {
    let io = |e| ReadError {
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
        let svg = std::fs::read_to_string(&path).map_err(|e| ReadError {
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

/// A chart's place on the page: its title and the element `chart.js`
/// draws it into.
pub(crate) fn chart_host(html: &mut String, chart: &Chart) {
    let _ = writeln!(
        html,
        "<div class=\"chart\"><h4>{}</h4><div id=\"{}\"></div></div>",
        escape(&chart.title),
        escape(&chart.id)
    );
}

/// The figures inline, each a `figure.paper-figure` with id `fig-N` (a
/// printed page each); nothing for none.
pub(crate) fn figures_section(html: &mut String, figures: &[PageFigure]) {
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

/// A whole page: `title` (plain text), the heading `heading` (HTML), the
/// navigation links `(anchor, text)`, the sections `body` (HTML) and the
/// data of `charts`, drawn by the chart script into the elements of their
/// ids.
pub(crate) fn document(
    title: &str,
    heading: &str,
    nav: &[(&str, &str)],
    body: &str,
    charts: &[Chart],
) -> String {
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body>\n<h1>{heading}</h1>\n<nav>",
        escape(title)
    );
    for (anchor, text) in nav {
        let _ = write!(html, "<a href=\"#{anchor}\">{}</a>", escape(text));
    }
    html.push_str("</nav>\n");
    html.push_str(body);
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

#[cfg(test)]
mod tests {
    use crate::page::{commit_of, escape, Provenance};

    /// The version, the commit (or "unknown") and the command, escaped.
    /// Catches a row left out, a commit shown when there is none, and a
    /// command that reaches the page unescaped.
    #[test]
    fn the_provenance_rows_name_version_commit_and_command() {
        let p = Provenance {
            version: "9.8.7",
            commit: Some("abc1234".into()),
            command: "asv-fixed-time sweep <x> & y".into(),
        };
        assert_eq!(
            p.rows(),
            "<tr><th>version</th><td>asv-fixed-time 9.8.7</td></tr><tr><th>commit</th><td>abc1234</td></tr><tr><th>command</th><td><code>asv-fixed-time sweep &lt;x&gt; &amp; y</code></td></tr>"
        );
        let none = Provenance { commit: None, ..p };
        assert!(none.rows().contains("<td>unknown</td>"));
    }

    /// In a repository made here with one commit, the commit is that
    /// commit's short hash (read back with `git log`); in a repository with
    /// no commit, or a directory outside any, there is none. Catches a
    /// commit dropped when git answers, and a failed `rev-parse`'s output
    /// taken for one. Skipped where git is not installed.
    #[test]
    fn the_commit_is_the_repositorys_where_git_answers() {
        let git = |dir: &std::path::Path, args: &[&str]| {
            std::process::Command::new("git")
                .args([
                    "-c",
                    "user.name=t",
                    "-c",
                    "user.email=t@t",
                    "-c",
                    "commit.gpgsign=false",
                ])
                .args(args)
                .current_dir(dir)
                .output()
        };
        let dir = std::env::temp_dir().join(format!("asv-page-commit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let Ok(init) = git(&dir, &["init", "-q"]) else {
            return; // no git here
        };
        assert!(init.status.success());
        assert_eq!(commit_of(&dir), None, "a repository without a commit");
        git(&dir, &["commit", "-q", "--allow-empty", "-m", "one"]).unwrap();
        let logged = git(&dir, &["log", "-1", "--format=%h"]).unwrap();
        let hash = String::from_utf8(logged.stdout).unwrap().trim().to_string();
        assert!(hash.len() >= 7, "{hash:?}");
        assert_eq!(commit_of(&dir), Some(hash));
        std::fs::remove_dir_all(&dir).unwrap();
        let outside = std::env::temp_dir().join(format!("asv-page-none-{}", std::process::id()));
        std::fs::create_dir_all(&outside).unwrap();
        // The temporary directory is in no repository where CI runs; where it
        // is, the check says nothing.
        if git(&outside, &["rev-parse", "--git-dir"]).is_ok_and(|o| !o.status.success()) {
            assert_eq!(commit_of(&outside), None);
        }
        std::fs::remove_dir_all(&outside).unwrap();
        assert_eq!(
            Provenance::of_this_process().version,
            env!("CARGO_PKG_VERSION")
        );
    }

    #[test]
    fn the_five_markup_characters_are_escaped() {
        assert_eq!(
            escape(r#"<a href="x">T₀ & 'T*'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;T₀ &amp; &#39;T*&#39;&lt;/a&gt;"
        );
    }
}
