//! The reproduce and simulate commands end to end (library calls): every
//! file, the CSV header, the summary keys, and figures that are real images.

use asv_fixed_time::report;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::verdict::Verdict;

use crate::common::fresh_dir;

#[test]
fn reproduce_writes_every_file() {
    let guard = fresh_dir("reproduce");
    let out = guard.path();
    let mut messages = Vec::new();
    let summary = report::reproduce(out, &Default::default(), &mut |m| {
        messages.push(m.to_string())
    })
    .unwrap();
    assert!(messages.len() >= 6, "progress: {messages:?}");
    // report.html: a row per claim, Figures 1-18 inline, the trace data, and
    // nothing that would reach the network (the browser test in tests/browser
    // checks the page itself).
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(
        html.matches("<tr id=\"claim-").count(),
        summary.claims.len()
    );
    crate::report_page::check_report_page(out);
    for n in 1..=18 {
        assert!(
            html.contains(&format!("id=\"fig-{n}\"")),
            "Figure {n} not on the page"
        );
    }
    assert!(html.contains("id=\"trace-data\""));
    // The only URL on the page is the SVG namespace's.
    let without_namespace = html.replace("http://www.w3.org/2000/svg", "");
    assert!(
        !without_namespace.contains("://"),
        "report.html names a URL"
    );
    for run in [
        "ismc-case1",
        "ismc-case2",
        "ismc-disturbed",
        "ftdo-ismc",
        "ftuo-ismc",
        "ftdo-ismc-uniform",
        "ftuo-ismc-uniform",
    ] {
        let csv = std::fs::read_to_string(out.join("traces").join(format!("{run}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        let observer = run.starts_with("ft");
        let expected = if observer {
            format!("{},{}", report::TRACE_HEADER, report::TRACE_OBSERVER_HEADER)
        } else {
            report::TRACE_HEADER.to_string()
        };
        assert_eq!(header, expected);
        let rows: Vec<&str> = lines.collect();
        assert_eq!(
            rows.len(),
            5001,
            "{run}: one row every 0.01 s from 0 to 50 s"
        );
        assert!(
            rows[100].starts_with("1,") || rows[100].starts_with("1.0"),
            "{run}: row 100 is t = 1 s: {}",
            &rows[100][..20]
        );
    }
    for k in 1..=18 {
        for ext in ["svg", "png"] {
            let bytes =
                std::fs::read(out.join("figures").join(format!("fig{k:02}.{ext}"))).unwrap();
            assert!(
                bytes.len() > 10_000,
                "fig{k:02}.{ext} is only {} bytes",
                bytes.len()
            );
            if ext == "png" {
                assert_eq!(&bytes[1..4], b"PNG");
            } else {
                let text = String::from_utf8(bytes).unwrap();
                assert!(text.contains("<svg") && text.contains(&format!("Figure {k}:")));
                // No tick or legend text reads "-0", "-0.0", …: a zero is 0.
                for piece in text.split("</text>") {
                    let label = piece.rsplit('>').next().unwrap_or("").trim();
                    let negative_zero = label.starts_with('-')
                        && label.len() > 1
                        && label[1..].chars().all(|c| c == '0' || c == '.');
                    assert!(!negative_zero, "fig{k:02}.svg has the label {label:?}");
                }
            }
        }
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let t = json["runs"]["ismc-case1"]["settling_time"]["eta"]["1e-3"]
        .as_f64()
        .unwrap();
    assert!(t > 0.0 && t < 10.0, "{t}");
    assert!(
        json["runs"]["ismc-disturbed"]["settling_time"]["eta"]["1e-3"].is_null(),
        "the undisturbed-law ISMC does not settle under d(t)"
    );
    // The step study's levels run beside the sweeps and are put back per
    // run: each observer run's level k is that run at h/2^k. Every level's
    // step is checked on the four runs, and the measured values against runs
    // of their own at h/4 (the first level run beside the sweeps, on all
    // four), at h/16 (the last, on one) and at h/2 (the twin, on one), so a
    // level out of order, a twin run at h, or another run's traces show.
    let own = |name: &str, k: i32| {
        let sc = Scenario::preset(name).unwrap();
        let beta = sc
            .law
            .paper_observer()
            .map(|o| o.beta)
            .or(sc.law.uniform_observer().map(|u| u.switching_gain()));
        let config = asv_fixed_time::sim::SimConfig {
            step: sc.sim.step / 2f64.powi(k),
            ..sc.sim
        };
        asv_fixed_time::analysis::metrics::measure(&sc.run_with(&config).unwrap(), beta)
    };
    for (name, levels) in [
        ("ftdo-ismc", &[1, 2][..]),
        ("ftuo-ismc", &[2, 4]),
        ("ftdo-ismc-uniform", &[2]),
        ("ftuo-ismc-uniform", &[2]),
    ] {
        let c = summary.runs[name].step_convergence.as_ref().unwrap();
        let h = Scenario::preset(name).unwrap().sim.step;
        // |rate(0)|: Φ̇(0) for the FTUO (Assumption 2), ḋ(0) for the FTDO
        // (Assumption 1), from a run of its own.
        let first = &Scenario::preset(name).unwrap().run().unwrap().samples[0];
        let rate0 = if name.starts_with("ftuo") {
            first.lumped_disturbance_rate
        } else {
            first.disturbance_rate
        };
        let rate0: [f64; 3] = rate0.map(f64::abs).into();
        assert_eq!(c.initial_rate, rate0, "{name}");
        assert_eq!(c.steps.len(), asv_fixed_time::sim::STEP_LEVELS);
        for (k, step) in c.steps.iter().enumerate() {
            assert_eq!(*step, h / 2f64.powi(k as i32), "{name} level {k}");
        }
        for &k in levels {
            let m = own(name, k);
            for i in 0..3 {
                let (sup, band) = (&c.sup_rate[i].values, &c.band[i].values);
                assert_eq!(
                    sup[k as usize],
                    m.assumption.as_ref().unwrap().sup_rate[i],
                    "{name} h/2^{k} axis {i}"
                );
                assert_eq!(
                    band[k as usize],
                    m.observer.as_ref().unwrap().band[i],
                    "{name} h/2^{k} axis {i}"
                );
            }
        }
    }
    let report_md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report_md.contains("## Claims") && report_md.contains("## Derivations"));
    // Beyond the paper: both observers swept on both observer runs, every axis;
    // the paper's grows (its time is at least (r − 0.2)/(β + κ)), the uniform
    // one's supremum stops growing where its condition holds (5.2 all axes,
    // 5.3 axis 1; on 5.3 axes 2–3 its sign gain is below the measured sup|Φ̇|).
    assert!(report_md.contains("## Beyond the paper"));
    let beyond = summary
        .beyond
        .as_ref()
        .expect("reproduce runs the comparison");
    assert_eq!(beyond.pairs.len(), 2);
    assert_eq!(beyond.sweeps.len(), 12);
    assert_eq!(beyond.extended_sweeps.len(), 6);
    assert_eq!(beyond.paper_verdict, Verdict::Fails);
    assert_eq!(beyond.uniform_extended_verdict, Verdict::Holds);
    let holds: Vec<bool> = beyond
        .pairs
        .iter()
        .flat_map(|p| p.condition.iter().map(|c| c.holds()))
        .collect();
    assert_eq!(holds, [true, true, true, true, false, false]);
    // The worst case over phases and starts, and the condition's margins,
    // exactly where the condition holds, every run settled; the worst run
    // is that run when rerun here from its phase and start (at the grid's
    // step, and at the three finer steps the report lists, which stay
    // within 2 ms of it): catches a rerun from another phase or start, or
    // the steps mislabelled. The README's numbers are the report's: a
    // change that moves them fails here until the README says so.
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for p in &beyond.pairs {
        let uniform = asv_fixed_time::scenario::Scenario::preset(&p.uniform_run).unwrap();
        let omega = match uniform.disturbance {
            asv_fixed_time::scenario::DisturbanceSpec::Sinusoidal {
                angular_frequency, ..
            } => angular_frequency,
            other => panic!("{other:?}"),
        };
        for (i, &omega) in omega.iter().enumerate() {
            let holds = p.condition[i].holds();
            assert_eq!(p.margin[i].is_some(), holds, "{} axis {}", p.section, i + 1);
            assert_eq!(
                p.supremum[i].is_some(),
                holds,
                "{} axis {}",
                p.section,
                i + 1
            );
            let Some(e) = &p.supremum[i] else { continue };
            assert_eq!(e.supremum.runs, 192);
            assert!(
                e.supremum.unsettled.is_empty(),
                "{:?}",
                e.supremum.unsettled
            );
            let w = e.supremum.worst.unwrap();
            let rerun = |step: f64| {
                asv_fixed_time::decades::observer_settling_time(
                    &asv_fixed_time::decades::ObserverErrorSweep {
                        observer: asv_fixed_time::control::ObserverLaw::Uniform(
                            uniform.law.uniform_observer().unwrap(),
                        ),
                        axis: i,
                        kappa: p.rate_bound[i],
                        omega,
                        phase: w.phase,
                        decades: (0, 0),
                        threshold: 0.2,
                        step,
                        bound: None,
                    },
                    w.start,
                )
                .unwrap()
                .ok()
            };
            assert_eq!(rerun(e.step), Some(w.time), "{} axis {}", p.section, i + 1);
            let steps: Vec<f64> = e.at_finer_steps.iter().map(|(h, _)| *h).collect();
            assert_eq!(steps, [5e-4, 2.5e-4, 1e-4]);
            for &(h, t) in &e.at_finer_steps {
                assert_eq!(t, rerun(h), "{} axis {} at {h}", p.section, i + 1);
                assert!(
                    (t.unwrap() - w.time).abs() < 2e-3,
                    "{} axis {}",
                    p.section,
                    i + 1
                );
            }
        }
    }
    let sup_52: Vec<String> = beyond.pairs[0]
        .supremum
        .iter()
        .map(|e| format!("{:.2}", e.as_ref().unwrap().supremum.worst.unwrap().time))
        .collect();
    let quoted = format!("5.2 axes 2 and 3 is {} and {} s", sup_52[1], sup_52[2]);
    assert!(
        readme.contains(&quoted),
        "the README does not say {quoted:?}"
    );
    let margin = format!(
        "axis 2's condition holds by {:.0} %",
        100.0 * beyond.pairs[0].margin[1].unwrap().switching
    );
    assert!(
        readme.contains(&margin),
        "the README does not say {margin:?}"
    );
    for (k, g) in beyond.sweeps.iter().enumerate() {
        let expected = if k % 2 == 0 {
            "beyond-paper-observer"
        } else {
            "beyond-uniform-observer"
        };
        assert_eq!(g.claim_id.id(), expected, "{}", g.sweep.claim);
    }
    // Every claim has a verdict of the three kinds and its numbers.
    for c in &summary.claims {
        assert!(c.evidence.chars().any(|ch| ch.is_ascii_digit()), "{c:?}");
    }
    // Every verdict is the README's: a change that flips one fails here,
    // naming it, until the README's claims table says so too.
    let readme = readme_verdicts();
    let mut covered = Vec::new();
    for (row, ids, verdict) in &readme {
        for id in ids {
            let c = summary
                .claims
                .iter()
                .find(|c| c.id == *id)
                .unwrap_or_else(|| panic!("README row {row:?}: the report has no claim {id}"));
            let measured = serde_json::to_value(c.verdict).unwrap();
            assert_eq!(
                measured.as_str(),
                Some(verdict.as_str()),
                "claim {id} is {measured} in the report but {verdict} in the README ({row:?})"
            );
            covered.push(id.to_string());
        }
    }
    for c in &summary.claims {
        assert!(
            covered.contains(&c.id),
            "claim {} ({}) has no row in the README's claims table",
            c.id,
            c.verdict
        );
    }
}

/// The README's claims table ("What `reproduce` found"): per row, its
/// first cell, the report's claim ids it stands for, and its verdict.
fn readme_verdicts() -> Vec<(String, Vec<&'static str>, String)> {
    // The README's rows by the start of their first cell.
    const ROWS: [(&str, &[&str]); 14] = [
        ("ISMC reaches s = 0", &["ismc-reaching"]),
        ("ISMC errors converge", &["ismc-fixed-time"]),
        (
            "similar convergence time",
            &["initial-condition-independence"],
        ),
        ("FTDO estimates d(t)", &["ftdo-estimation"]),
        ("FTUO estimates the lumped", &["ftuo-estimation"]),
        (
            "observers converge within the fixed times",
            &["ftdo-fixed-time-observer", "ftuo-fixed-time-observer"],
        ),
        ("observer time independent", &["observers-fixed-time"]),
        ("Assumption 1", &["ftdo-assumption-1"]),
        ("Assumption 2", &["ftuo-assumption-2"]),
        (
            "FTDO-ISMC / FTUO-ISMC track",
            &["ftdo-ismc-tracking", "ftuo-ismc-tracking"],
        ),
        ("FTDO-ISMC input chattering-free", &["ftdo-chattering-free"]),
        ("FTUO-ISMC input chattering-free", &["ftuo-chattering-free"]),
        ("corrected Lemma 1, ISMC, FTDO-ISMC", &["laws-fixed-time"]),
        ("the printed law (2)", &["printed-lemma1"]),
    ];
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let table = text
        .split("## What `reproduce` found")
        .nth(1)
        .expect("the README has its claims table");
    let rows: Vec<(String, String)> = table
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            let cells: Vec<&str> = l.split(" | ").collect();
            let first = cells[0].trim_start_matches('|').trim().to_string();
            let verdict = cells[1].trim().trim_matches('*').to_string();
            (first, verdict)
        })
        .collect();
    assert_eq!(
        rows.len(),
        ROWS.len(),
        "the README's claims table has {} rows",
        rows.len()
    );
    rows.into_iter()
        .map(|(first, verdict)| {
            let ids = ROWS
                .iter()
                .find(|(start, _)| first.starts_with(start))
                .unwrap_or_else(|| panic!("README row {first:?} is mapped to no claim"))
                .1
                .to_vec();
            (first, ids, verdict)
        })
        .collect()
}

#[test]
fn simulate_writes_trace_figures_and_summary_for_a_user_scenario() {
    let guard = fresh_dir("simulate");
    let out = guard.path();
    let mut sc = Scenario::preset("ftdo-ismc").unwrap();
    sc.name = "short".into();
    sc.sim.horizon = 5.0;
    // Three step levels, not the default five: the step study and the
    // report's table follow the option.
    let options = report::ReportOptions::with_step_levels(3).unwrap();
    let summary = report::simulate(&sc, out, &options, &mut |_| {}).unwrap();
    assert!(summary.runs.contains_key("short"));
    let steps = &summary.runs["short"]
        .step_convergence
        .as_ref()
        .unwrap()
        .steps;
    assert_eq!(steps, &[1e-3, 5e-4, 2.5e-4]);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| h … h/4 |") && !md.contains("h/16"), "{md}");
    assert_eq!(
        std::fs::read_to_string(out.join("traces/short.csv"))
            .unwrap()
            .lines()
            .count(),
        502
    );
    for k in 1..=7 {
        assert!(
            out.join("figures").join(format!("fig{k:02}.png")).exists(),
            "figure {k}"
        );
    }
    assert!(out.join("summary.json").exists() && out.join("report.md").exists());
}

/// The scope, not the scenarios, says what is computed beside the runs:
/// the Section 5 presets themselves at `Scope::Runs` get no sweep, variant
/// or uniform-observer study (before `Scope`, scenarios equal to the
/// presets switched them on unasked), and the summary `run` returns is the
/// one `simulate` writes.
#[test]
fn the_scope_not_the_scenarios_decides_the_sweeps() {
    // The presets unchanged (50 s each), more than one: what the old rule
    // took for `reproduce`.
    let presets: Vec<Scenario> = ["ismc-case1", "ftdo-ismc"]
        .into_iter()
        .map(|n| Scenario::preset(n).unwrap())
        .collect();
    let options = report::ReportOptions::with_step_levels(3).unwrap();
    let runs = report::run(&presets, report::Scope::Runs, &options, &mut |_| {}).unwrap();
    assert_eq!(runs.summary.runs.len(), 2);
    assert!(runs.summary.fixed_time.is_empty());
    assert!(runs.summary.observer_variants.is_empty());
    assert!(runs.summary.beyond.is_none());
    assert_eq!(runs.summary.schema, report::SUMMARY_SCHEMA);
    // `simulate` writes what `run` computes at `Scope::Runs`.
    let guard = fresh_dir("scope");
    // A folder a reproduction used before: its Figure 12 is not this run's,
    // and report.html must not show it.
    std::fs::create_dir_all(guard.path().join("figures")).unwrap();
    std::fs::write(
        guard.path().join("figures/fig12.svg"),
        "<svg><text>\nstale\n</text></svg>",
    )
    .unwrap();
    let written = report::simulate(&presets[1], guard.path(), &options, &mut |_| {}).unwrap();
    let html = std::fs::read_to_string(guard.path().join("report.html")).unwrap();
    assert!(html.contains("id=\"fig-6\"") && !html.contains("id=\"fig-12\""));
    // Its five FTDO claims have rows, and link only the figures the page
    // holds: Figures 1-7 of this run, not the paper's 10-13 they name in a
    // reproduction (so, here, none).
    assert_eq!(html.matches("<tr id=\"claim-ftdo-").count(), 5);
    for n in crate::study_page::between(&html, "<a href=\"#fig-", "\"") {
        assert!(
            html.contains(&format!("id=\"fig-{n}\"")),
            "a link to Figure {n}, which is not on the page"
        );
    }
    let alone = report::run(&presets[1..], report::Scope::Runs, &options, &mut |_| {}).unwrap();
    // As JSON: a summary holds NaN (an undefined order), and NaN != NaN.
    let json = |s: &report::Summary| serde_json::to_string_pretty(s).unwrap() + "\n";
    assert!(
        json(&written) == json(&alone.summary),
        "simulate's summary differs"
    );
    let file = std::fs::read_to_string(guard.path().join("summary.json")).unwrap();
    assert!(file == json(&alone.summary), "summary.json differs");
    // Nothing to run is an error, not a panic.
    let none = report::run(&[], report::Scope::Runs, &options, &mut |_| {});
    assert!(matches!(none, Err(report::ReportError::NoScenarios)));
}
