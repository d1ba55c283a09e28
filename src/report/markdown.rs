//! The report as Markdown: the claims beside their numbers, the runs, the
//! observers with their step dependence, the bounds and their sources, the
//! certificate, the sweeps, the variants and the derivation table.

use super::schema::{BeyondThePaper, RunSummary, StepConvergence, Summary};
use crate::control::UniformCondition;
use crate::decades::Growth;

/// A Markdown table cell: `|` escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// One row of a decade-sweep table: claim, threshold, times, bound, verdict, evidence.
fn growth_row(g: &Growth) -> String {
    let times: Vec<String> = g
        .scales
        .iter()
        .zip(&g.times)
        .map(|(r, t)| {
            format!(
                "{r:.0e}: {}",
                t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into())
            )
        })
        .collect();
    format!(
        "| {} | {:e} | {} | {} | **{}** | {} |\n",
        cell(&g.claim),
        g.threshold,
        times.join(", "),
        g.bound
            .map(|b| format!("{b:.2}"))
            .unwrap_or_else(|| "—".into()),
        g.verdict,
        cell(&g.evidence)
    )
}

/// "Beyond the paper": the uniform observer's reruns beside the paper's,
/// its condition per axis and the decade sweeps of both observers.
fn beyond_section(b: &BeyondThePaper, summary: &Summary) -> String {
    let o = |t: Option<f64>| t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into());
    let mut md = String::from(concat!(
        "\n## Beyond the paper: an observer built for uniform convergence\n\n",
        "The paper's observers (29)/(37) change their estimate at the bounded rate β, so their convergence time grows with the initial estimation error (the fixed-time claims above). ",
        "The uniform observer keeps their structure and replaces the two slots: ψ = k₁(μ₁⌈x⌋^(1/2) + μ₂⌈x⌋^(3/2)) and the estimate rate k₂((μ₁²/2) sign x + 2μ₁μ₂x + (3/2)μ₂²⌈x⌋²) ",
        "(Cruz-Zavala, Moreno and Fridman, IEEE TAC 56(11), 2011; `docs/uniform_observer.md`), with k₁ = λ₁, k₂ = 2β, μ₁ = μ₂ = 1, so that k₁μ₁ = λ₁, k₁μ₂ = λ₂ and the sign gain k₂μ₁²/2 = β are the paper's. ",
        "Everything else in each rerun is the paper's run.\n\n",
    ));
    md.push_str("| quantity | ");
    let names: Vec<&str> = b
        .pairs
        .iter()
        .flat_map(|p| [p.paper_run.as_str(), p.uniform_run.as_str()])
        .collect();
    md.push_str(&names.join(" | "));
    md.push_str(" |\n|---|");
    md.push_str(&"---|".repeat(names.len()));
    md.push('\n');
    let runs: Vec<Option<&RunSummary>> = names.iter().map(|n| summary.runs.get(*n)).collect();
    let row = |label: &str, f: &dyn Fn(&RunSummary) -> String| {
        let cells: Vec<String> = runs
            .iter()
            .map(|r| r.map(f).unwrap_or_else(|| "—".into()))
            .collect();
        format!("| {label} | {} |\n", cells.join(" | "))
    };
    let axes3 = |v: [f64; 3], digits: usize| {
        format!(
            "[{:.*}, {:.*}, {:.*}]",
            digits, v[0], digits, v[1], digits, v[2]
        )
    };
    for level in ["1e-2", "1e-3", "1e-4"] {
        md.push_str(&row(&format!("settle ‖η_e‖∞ {level} (s)"), &|r| {
            o(r.metrics.settling_time.eta.get(level).copied().flatten())
        }));
    }
    md.push_str(&row("settle ‖σ_e‖∞ 1e-3 (s)", &|r| {
        o(r.metrics.settling_time.sigma.get("1e-3").copied().flatten())
    }));
    md.push_str(&row("‖s‖∞ < 1e-3 from (s)", &|r| {
        o(r.metrics.surface_time)
    }));
    md.push_str(&row("observer band per axis (h = 1 ms)", &|r| {
        r.metrics
            .observer
            .as_ref()
            .map(|ob| axes3(ob.band, 4))
            .unwrap_or_default()
    }));
    md.push_str(&row("observer converged by (s)", &|r| {
        r.metrics
            .observer
            .as_ref()
            .map(|ob| {
                format!(
                    "[{}, {}, {}]",
                    o(ob.convergence_time[0]),
                    o(ob.convergence_time[1]),
                    o(ob.convergence_time[2])
                )
            })
            .unwrap_or_default()
    }));
    md.push_str(&row("peak \\|τ\\| (N, N, N m)", &|r| {
        axes3(r.metrics.peak_tau, 1)
    }));
    md.push_str(&row("chattering ratio", &|r| {
        axes3(r.metrics.chattering_ratio, 2)
    }));
    md.push_str("\nThe condition of `docs/uniform_observer.md` per axis, against the perturbation's rate bound L (|aᵢωᵢ| of (42) for the FTDO, exact; the measured sup|Φ̇ᵢ| along the paper's 5.3 run at h = 1 ms for the FTUO, step-dependent: see the Observers section), the same L as in the sweeps below: δ = 2L/μ₁², k₂ > δ and k₁ > √(k₂ + δ) − √(k₂ − δ). Beside it, the paper's Assumption (β > L).\n\n| section | axis | L | condition | paper's Assumption |\n|---|---|---|---|---|\n");
    for p in &b.pairs {
        for i in 0..3 {
            let c = match p.condition[i] {
                UniformCondition::Holds { k_1_min } => format!("holds (k₁ > {k_1_min:.3})"),
                UniformCondition::SwitchingGainTooSmall {
                    switching_gain,
                    rate_bound,
                } => format!("fails: k₂μ₁²/2 = {switching_gain} ≤ L = {rate_bound:.3}"),
                UniformCondition::CorrectionGainTooSmall { k_1, k_1_min } => {
                    format!("fails: k₁ = {k_1} ≤ {k_1_min:.3}")
                }
            };
            md.push_str(&format!(
                "| {} | {} | {:.3} | {c} | {} |\n",
                p.section,
                i + 1,
                p.rate_bound[i],
                if p.paper_assumption[i] {
                    "holds"
                } else {
                    "fails"
                }
            ));
        }
    }
    md.push_str(&supremum_table(b));
    md.push_str(&format!(
        concat!(
            "\nThe error dynamics of both observers over decades of initial estimation error χ₁(0) (χ₀(0) = 0, ḋ = κ cos ωt with the paper run's κ and ω), judged like the fixed-time claims (last three decade increments of the running maximum of the time shrinking by {} up to {} s; `—` = not settled). ",
            "Verdicts: the paper's observer over 1e0 … 1e4, axes where its Assumption holds: **{}**; the uniform observer over 1e0 … 1e4, axes where its condition holds: **{}**; the same over 1e0 … 1e8: **{}**. Figure 18 draws the times.\n\n",
            "| sweep | threshold | r → time (s) | bound (s) | verdict | evidence |\n|---|---|---|---|---|---|\n"
        ),
        summary.criteria.growth_shrink_factor,
        summary.criteria.growth_time_resolution,
        b.paper_verdict,
        b.uniform_verdict,
        b.uniform_extended_verdict
    ));
    for g in b.sweeps.iter().chain(&b.extended_sweeps) {
        md.push_str(&growth_row(&g.sweep));
    }
    md
}

/// The uniform observer's condition margins and its settling time's
/// supremum over phases and initial states, per axis where the condition
/// holds.
fn supremum_table(b: &BeyondThePaper) -> String {
    let Some(first) = b
        .pairs
        .iter()
        .flat_map(|p| p.supremum.iter().flatten())
        .next()
    else {
        return String::new();
    };
    let magnitudes: Vec<String> = first
        .grid
        .exponents
        .iter()
        .map(|e| format!("±1e{e}"))
        .collect();
    let mut md = format!(
        concat!(
            "\nWhere the condition holds: its margins (k₂/δ − 1, k₁/(√(k₂ + δ) − √(k₂ − δ)) − 1), and the uniform observer's time to |χ₁| < {threshold} (held {window} s), supremum over {phases} phases φ of ḋ = κ cos(ωt + φ) and over the initial states (χ₀, χ₁) with each of 0, {magnitudes} (of x and −x one: the error system is odd, and −x at φ settles as x at φ + π), at h = {step} s; that run again at h/2, h/4 and at the decade sweeps' step; beside it the largest time of the decade sweep's own starts (φ = 0, χ₀ = 0, χ₁ > 0) in the same grid.\n\n",
            "| section | axis | margin k₂/δ − 1 | margin k₁ | supremum (s) | at φ (rad) | at (χ₀, χ₁) | h/2, h/4, sweep step (s) | φ = 0, χ₀ = 0 only (s) | unsettled |\n|---|---|---|---|---|---|---|---|---|---|\n"
        ),
        threshold = super::observer_comparison::SWEEP_THRESHOLD,
        window = crate::decades::OBSERVER_SETTLING_WINDOW,
        phases = first.grid.phases,
        magnitudes = magnitudes.join(", "),
        step = first.step,
    );
    for p in &b.pairs {
        for i in 0..3 {
            let (Some(m), Some(e)) = (p.margin[i], p.supremum[i].as_ref()) else {
                continue;
            };
            let s = &e.supremum;
            // 0 as 0, the grid's ±10^e as ±1e…
            let state = |x: f64| {
                if x == 0.0 {
                    "0".to_string()
                } else {
                    format!("{x:e}")
                }
            };
            let finer: Vec<String> = e
                .at_finer_steps
                .iter()
                .map(|(_, t)| t.map_or("—".to_string(), |v| format!("{v:.3}")))
                .collect();
            let (time, phase, start) = match s.worst {
                Some(w) => (
                    format!("{:.3}", w.time),
                    format!("{:.3}", w.phase),
                    format!("({}, {})", state(w.start[0]), state(w.start[1])),
                ),
                None => ("none settled".into(), "—".into(), "—".into()),
            };
            md.push_str(&format!(
                "| {} | {} | {:.1} % | {:.1} % | {time} | {phase} | {start} | {} | {:.3} | {} of {} |\n",
                p.section,
                i + 1,
                100.0 * m.switching,
                100.0 * m.correction,
                finer.join(", "),
                s.one_direction,
                s.unsettled.len(),
                s.runs
            ));
        }
    }
    md
}

/// The report as Markdown.
pub fn markdown(summary: &Summary) -> String {
    let mut md = String::new();
    md.push_str("# Section 5 of Cui & Sun (2020), reproduced\n\n");
    md.push_str(&format!(
        "Integration: {}, step {} s (step-halving check at {} s), horizon {} s, one record every {} s.\n\n",
        summary.integration.method,
        summary.integration.step,
        summary.integration.step / 2.0,
        summary.integration.horizon,
        summary.integration.record_interval
    ));
    md.push_str("## Claims\n\n| claim | source | verdict | evidence |\n|---|---|---|---|\n");
    for c in &summary.claims {
        md.push_str(&format!(
            "| {} | {} | **{}** | {} |\n",
            cell(&c.claim),
            cell(&c.source),
            c.verdict,
            cell(&c.evidence)
        ));
    }
    md.push_str("\n## Runs\n\n| run | law | settle ‖η_e‖∞ 1e-2 / 1e-3 / 1e-4 (s) | settle ‖σ_e‖∞ 1e-3 (s) | ‖s‖∞ < 1e-3 from (s) | T₀ / T* / measured sup (s) | t_f (s) | T_f (s) | peak \\|τ\\| | step-halving Δ |\n|---|---|---|---|---|---|---|---|---|---|\n");
    let o = |t: Option<f64>| t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into());
    for (name, r) in &summary.runs {
        let e = &r.metrics.settling_time.eta;
        md.push_str(&format!(
            "| {name} | {:?} | {} / {} / {} | {} | {} | {:.3} / {:.4} / {:.4} | {:.2} | {} | [{:.0}, {:.0}, {:.1}] | {:.1e} |\n",
            r.law,
            o(e.get("1e-2").copied().flatten()), o(e.get("1e-3").copied().flatten()), o(e.get("1e-4").copied().flatten()),
            o(r.metrics.settling_time.sigma.get("1e-3").copied().flatten()),
            o(r.metrics.surface_time),
            r.bounds.reaching,
            r.bounds.reaching_least_upper_bound,
            r.bounds.reaching_measured_supremum,
            r.bounds.lemma1,
            r.bounds.total.map(|t| format!("{t:.2}")).unwrap_or_else(|| format!("undefined: {}", r.bounds.total_undefined.clone().unwrap_or_default())),
            r.metrics.peak_tau[0], r.metrics.peak_tau[1], r.metrics.peak_tau[2],
            r.step_halving.max_state_difference
        ));
    }
    md.push_str("\n## Observers\n\n| run | estimates | band per axis | converged by (s) | observer bound per axis | sup rate vs β |\n|---|---|---|---|---|---|\n");
    for (name, r) in &summary.runs {
        if let (Some(ob), Some(a), Some(bounds), Some(why)) = (
            &r.metrics.observer,
            &r.metrics.assumption,
            &r.bounds.observer,
            &r.bounds.observer_undefined,
        ) {
            let b: Vec<String> = (0..3)
                .map(|i| {
                    bounds[i].map(|v| format!("{v:.3} s")).unwrap_or_else(|| {
                        format!("undefined ({})", why[i].clone().unwrap_or_default())
                    })
                })
                .collect();
            md.push_str(&format!(
                "| {name} | {} | [{:.3}, {:.3}, {:.4}] | [{}, {}, {}] | {} | [{:.2}, {:.2}, {:.2}] vs [{}, {}, {}] |\n",
                ob.estimates, ob.band[0], ob.band[1], ob.band[2],
                o(ob.convergence_time[0]), o(ob.convergence_time[1]), o(ob.convergence_time[2]),
                b.join("; "),
                a.sup_rate[0], a.sup_rate[1], a.sup_rate[2], a.beta[0], a.beta[1], a.beta[2]
            ));
        }
    }
    let convergence: Vec<(&String, &StepConvergence)> = summary
        .runs
        .iter()
        .filter_map(|(n, r)| r.step_convergence.as_ref().map(|c| (n, c)))
        .collect();
    if !convergence.is_empty() {
        let finest = convergence
            .iter()
            .map(|(_, c)| c.steps.len())
            .max()
            .map_or(1, |n| 1usize << (n.max(1) - 1));
        md.push_str(&format!("\nBoth the band and the sup rate depend on the step (the sign() switching acts at step level). At h, h/2, …, h/{finest}, with the observed orders p = log₂ of the ratios of successive differences; an h → 0 (Richardson) estimate is given only where the differences keep one sign and shrink at every halving and the last two orders agree within ½ (`—`: not in the asymptotic range). The Assumption verdicts use it, and the exact |rate(0)| (the same at every step), a lower bound of every sup. The bands tend to 0: a small negative estimate is 0 within the extrapolation's error.\n\n| run | quantity | axis | h … h/{finest} | orders | h → 0 |\n|---|---|---|---|---|---|\n"));
        for (name, c) in convergence {
            for (what, series) in [("band", &c.band), ("sup rate", &c.sup_rate)] {
                for (i, x) in series.iter().enumerate() {
                    let values: Vec<String> = x.values.iter().map(|v| format!("{v:.4}")).collect();
                    let orders: Vec<String> = x
                        .orders
                        .iter()
                        .map(|p| {
                            if p.is_finite() {
                                format!("{p:.2}")
                            } else {
                                "—".into()
                            }
                        })
                        .collect();
                    md.push_str(&format!(
                        "| {name} | {what} | {} | {} | {} | {} |\n",
                        i + 1,
                        values.join(", "),
                        orders.join(", "),
                        x.extrapolated
                            .map_or("—".to_string(), |v| format!("{v:.4}")),
                    ));
                }
            }
        }
    }
    md.push_str(concat!(
        "\n## Bounds and their sources\n\n",
        "- T₀ (= T₁ of Theorem 2, T₂ of Theorem 3): Lemma 2 (ref. [34]) applied per component to V = sᵢ²/2 with (27) as corrected in errata E6: ",
        "T₀ = 1/(2^((α−1)/2) ξ₁(1−α)) + 1/(2^((β−1)/2) ξ₂(β−1)) (`bounds::reaching_time_bound`).\n",
        "- T*: the least upper bound of the reaching time of (25) over every s(0), Γ(m)Γ(1−m) ξ₁^(m−1) ξ₂^(−m)/(β−α), m = (1−α)/(β−α) (Aldana-López, Gómez-Gutiérrez, Jiménez-Rodríguez, Sánchez-Torres and Defoort, Int. J. Robust Nonlinear Control 2019; `bounds::reaching_time_least_upper_bound`); the measured supremum is (25) integrated from s(0) = 1e6. T₀ overestimates T* by the ratio in the Runs table.\n",
        "- t_f: the paper names it (Lemma 1, ref. [33]) without a formula (errata E15); here a numerical certificate (`certificate::lemma1_settling_certificate`), below.\n",
        "- T_f1 = T₀ + t_f (Theorem 1); not defined for the ISMC under a disturbance (Theorem 1 assumes d = 0).\n",
        "- t₁, t₂: the formula printed after (30) and (38) (refs. [36], [37]) with M = β − κ, m = β + κ (errata E9), minimised over ε (`bounds::observer_time_bound`); ",
        "undefined for γ ≤ 1 (the paper's own runs, errata E8), for β ≤ κ, or where 1/M − h(λ₁)/λ₁ ≤ 0. κ is |aᵢωᵢ| of (42) for the FTDO (Assumption 1) and the measured sup|Φ̇ᵢ| for the FTUO (Assumption 2).\n",
        "- T_f2 = t₁ + T₁ + t_f, T_f3 = t₂ + T₂ + t_f (Theorems 2, 3): defined only where every axis' observer bound is.\n",
    ));
    md.push_str("\n## Lemma 1 settling time t_f (numerical certificate)\n\n");
    for (rho, c) in &summary.lemma1 {
        md.push_str(&format!(
            "- ϱ = {rho}: t_f ≤ {:.3} s to |x|∞ < {:e}: grid supremum {:.3} s at x(0) = ({:.3e}, {:.3e}), far-field increment ratio per decade {:.3}; times per decade along that direction: {}\n",
            c.bound, c.tolerance, c.grid_supremum, c.argmax.0, c.argmax.1, c.tail_ratio,
            c.decade_times.iter().map(|(r, t)| format!("{r:e}: {t:.2}")).collect::<Vec<_>>().join(", ")
        ));
    }
    if !summary.fixed_time.is_empty() {
        md.push_str("\n## Fixed-time claims over decades of initial error\n\nThe definition of fixed-time stability: the convergence time stays below one bound however large the initial error. Times are to the threshold given; `—` = not converged.\n\n| claim | threshold | r → time (s) | bound (s) | verdict | evidence |\n|---|---|---|---|---|---|\n");
        for g in &summary.fixed_time {
            md.push_str(&growth_row(&g.sweep));
        }
    }
    if !summary.observer_variants.is_empty() {
        md.push_str("\n## Observer time bound after (30)/(38) on γ = 1.5 variants\n\nThe paper's own γ (0.3–0.8) leave the bound undefined; with γ = 1.5 on every axis it is defined, and the measured convergence (|x − x̂| ≤ 2 × post-convergence band) is compared with it.\n\n| run | axis | bound (s) | measured (s) | verdict |\n|---|---|---|---|---|\n");
        for v in &summary.observer_variants {
            for i in 0..3 {
                let b = match &v.bound[i] {
                    Ok(b) => format!("{b:.3}"),
                    Err(e) => format!("undefined: {e}"),
                };
                md.push_str(&format!(
                    "| {} | {} | {} | {} | **{}** |\n",
                    v.run,
                    i + 1,
                    b,
                    o(v.measured[i]),
                    v.verdict[i]
                ));
            }
        }
    }
    if let Some(b) = &summary.beyond {
        md.push_str(&beyond_section(b, summary));
    }
    md.push_str("\n## Derivations (SymPy, `verification/`)\n\n| equation | check | printed | corrected |\n|---|---|---|---|\n");
    for d in &summary.derivations {
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            d.equation,
            d.statement.replace('|', "\\|"),
            d.printed.clone().unwrap_or_else(|| "—".into()),
            d.corrected
        ));
    }
    md
}
