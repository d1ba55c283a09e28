//! What each claim of the report is held against on the page: the figures
//! of Section 5 that show it, the runs whose numbers are its evidence, and
//! the bound of the paper it is judged by.

use crate::report::schema::Summary;

/// Where a claim's evidence is on the page.
pub(crate) struct ClaimLinks {
    /// The paper's figures (numbers) that show it.
    pub figures: &'static [u8],
    /// The runs whose `summary.json` entries hold its numbers.
    pub runs: &'static [&'static str],
    /// Whether its evidence is the decade sweeps of the fixed-time section.
    pub sweeps: bool,
}

/// The figures and runs of each claim id, from Section 5's layout: 5.1 is
/// Figures 1–6 (ISMC, cases 1 and 2), 5.2 Figures 7–13 (ISMC beside
/// FTDO-ISMC under d(t)), 5.3 Figures 14–17 (FTUO-ISMC).
pub(crate) fn links(claim_id: &str) -> ClaimLinks {
    let (figures, runs, sweeps): (&'static [u8], &'static [&'static str], bool) = match claim_id {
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
        _ => (&[], &[], false),
    };
    ClaimLinks {
        figures,
        runs,
        sweeps,
    }
}

/// The bound of the paper a claim is held against, as the page shows it
/// beside the verdict (from the runs' theoretical times and the criteria).
pub(crate) fn bound_text(claim_id: &str, summary: &Summary) -> String {
    let run = |name: &str| summary.runs.get(name);
    let c = &summary.criteria;
    let total = |name: &str| {
        run(name)
            .and_then(|r| r.bounds.total)
            .map_or("undefined".to_string(), |t| format!("{t:.3} s"))
    };
    match claim_id {
        "ismc-reaching" => run("ismc-case1").map_or(String::new(), |r| {
            format!("T₀ = {:.3} s (Lemma 2)", r.bounds.reaching)
        }),
        "ismc-fixed-time" | "initial-condition-independence" => {
            format!("T_f1 = {} (Theorem 1)", total("ismc-case1"))
        }
        "ftdo-ismc-tracking" => format!("T_f = {} (Theorem 2)", total("ftdo-ismc")),
        "ftuo-ismc-tracking" => format!("T_f = {} (Theorem 3)", total("ftuo-ismc")),
        "ftdo-fixed-time-observer" | "ftuo-fixed-time-observer" => {
            "t_obs after (30)/(38)".to_string()
        }
        "ftdo-assumption-1" | "ftuo-assumption-2" => "sup|rate| < β per axis".to_string(),
        "ftdo-estimation" | "ftuo-estimation" => {
            format!("band < {} of peak |x|", percent(c.estimation_band_fraction))
        }
        "ftdo-chattering-free" | "ftuo-chattering-free" => {
            format!("TV ratio < {}", c.chattering_ratio_limit)
        }
        "laws-fixed-time" | "observers-fixed-time" | "printed-lemma1" => {
            "bounded time over the decades".to_string()
        }
        _ => String::new(),
    }
}

fn percent(f: f64) -> String {
    format!("{} %", f * 100.0)
}
