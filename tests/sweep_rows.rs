//! What a study hands on: its figure (lines apart, unsettled runs marked),
//! a point run alone equal to the study's row, and the observed order
//! joined across rows (`studies::join_rows`).

use asv_fixed_time::studies::{rows_csv, run_study, Row, Study};

use crate::sweep::blank_row;

/// The study figure a person reads without the text: every drawn line apart
/// by colour or dash (nine lines: three laws, one colour each, in three
/// limit cases, solid, dashed and dotted), a run that never settled marked
/// × above the data in its line's colour and in its line's own row instead
/// of left out, a line that never settled still named, and a heading that
/// names the study.
#[test]
fn study_figures_keep_lines_apart_and_mark_runs_that_never_settle() {
    use asv_fixed_time::plot::{Mark, Stroke};
    let study = Study::preset("sampling-and-limits").unwrap();
    // The preset's limits: [100, 100, 20] and [50, 50, 10].
    let row = |law: &str, limit: f64, rate: f64, settle: Option<f64>| Row {
        inputs: vec![rate, limit, limit, limit / 5.0],
        settling: [None, settle, None],
        extra: vec![Some(0.0)],
        integrator: asv_fixed_time::studies::Integrator::Sampled,
        ..blank_row(law)
    };
    let mut rows = Vec::new();
    for law in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        for limit in [f64::INFINITY, 100.0, 50.0] {
            rows.push(row(law, limit, 50.0, Some(4.0)));
            rows.push(row(law, limit, 100.0, Some(3.5)));
        }
    }
    rows.push(row("ftuo-ismc", 50.0, 10.0, None));
    rows.push(row("ismc-case1", f64::INFINITY, 10.0, None));
    // A line none of whose runs settled (ftdo-ismc at its first limit).
    rows.retain(|r| !(r.law == "ftdo-ismc" && r.inputs[1] == 100.0));
    rows.push(row("ftdo-ismc", 100.0, 50.0, None));
    // A third limited case of one law (a limit not in the file): neither
    // dashed nor dotted in the law's colour again.
    rows.push(row("ismc-case1", 25.0, 50.0, Some(4.2)));
    let figure = asv_fixed_time::studies::study_figure(&study, &rows);
    assert_eq!(figure.heading, "Study sampling-and-limits");
    let panel = &figure.panels[0];
    let lines: Vec<_> = panel
        .series
        .iter()
        .filter(|s| s.mark != Mark::Crosses)
        .collect();
    assert_eq!(lines.len(), 10);
    for (i, a) in lines.iter().enumerate() {
        for b in &lines[i + 1..] {
            assert!(
                a.color != b.color || a.stroke != b.stroke,
                "{} and {} look alike",
                a.label,
                b.label
            );
        }
        // One colour per law, its limit cases dashed, then dotted.
        let same_law = lines.iter().filter(|b| b.color == a.color).count();
        let expected_lines = if a.label.contains("25 N") { 1 } else { 3 };
        assert_eq!(same_law, expected_lines, "{}", a.label);
        if a.points.is_empty() {
            continue; // its name went to its crosses
        }
        let expected = if a.label.contains("100 N") || a.label.contains("25 N") {
            Stroke::Dashed
        } else if a.label.contains("50 N") {
            Stroke::Dotted
        } else {
            Stroke::Solid
        };
        assert_eq!(a.stroke, expected, "{}", a.label);
    }
    let markers: Vec<_> = panel
        .series
        .iter()
        .filter(|s| s.mark == Mark::Crosses)
        .collect();
    assert_eq!(
        markers.len(),
        3,
        "one cross series per line with unsettled runs"
    );
    // The line with no settled run is named by its crosses; the others'
    // crosses share the panel's note.
    let named: Vec<_> = markers.iter().filter(|s| !s.label.is_empty()).collect();
    assert_eq!(named.len(), 1);
    assert!(
        named[0].label.starts_with("ftdo-ismc, |tau| <= 100 N"),
        "{}",
        named[0].label
    );
    assert!(panel.note.is_some());
    let top = lines
        .iter()
        .flat_map(|s| &s.points)
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let mut rows_at: Vec<f64> = markers.iter().map(|m| m.points[0].1).collect();
    for m in &markers {
        assert!(m.points[0].1 > top, "drawn above every settled run");
        // Each in the colour of its own line.
        assert!(lines.iter().any(|l| l.color == m.color), "{}", m.label);
    }
    rows_at.dedup();
    assert_eq!(
        rows_at.len(),
        3,
        "each line's crosses in a row of their own"
    );
    let ftuo_limited = lines
        .iter()
        .find(|s| s.label.starts_with("ftuo-ismc") && s.label.contains("50 N"))
        .unwrap();
    assert!(markers
        .iter()
        .any(|m| m.color == ftuo_limited.color && m.points[0].0 == 1.0));
}

/// Where several runs of one line share an input, the line goes through the
/// largest of their settling times there (the worst case, as the figure's
/// doc says), once. Settling times 3, 5, 4 s at 50 Hz and 2 s at 100 Hz,
/// written by hand: the first (3), the last (4) or the smallest (3) in
/// place of 5 fail, and so does a point per run.
#[test]
fn a_line_goes_through_the_largest_settling_time_at_each_input() {
    let study = Study::preset("sampling-and-limits").unwrap();
    let row = |rate: f64, settle: f64| Row {
        inputs: vec![rate, f64::INFINITY, f64::INFINITY, f64::INFINITY],
        settling: [None, Some(settle), None],
        extra: vec![Some(0.0)],
        integrator: asv_fixed_time::studies::Integrator::Sampled,
        ..blank_row("ismc-case1")
    };
    let rows = [
        row(50.0, 3.0),
        row(50.0, 5.0),
        row(100.0, 2.0),
        row(50.0, 4.0),
    ];
    let figure = asv_fixed_time::studies::study_figure(&study, &rows);
    let series = &figure.panels[0].series;
    assert_eq!(series.len(), 1, "one line, no crosses");
    let want = [(50f64.log10(), 5.0), (2.0, 2.0)];
    assert_eq!(series[0].points.len(), want.len(), "{:?}", series[0].points);
    for (p, w) in series[0].points.iter().zip(want) {
        assert!(
            (p.0 - w.0).abs() < 1e-12 && p.1 == w.1,
            "{p:?} against {w:?}"
        );
    }
}

/// Each point run alone ([`run_study_point`], what the Python binding's Dask
/// example distributes) is the row `run_study` gives at its index, bound
/// included (the fixed-time study's points carry T₀ + t_f), and a step-size
/// study's observed order is joined afterwards by [`join_rows`]. Catches a
/// point run with another's inputs or bound, and an order left unjoined.
#[test]
fn a_point_run_alone_is_the_studys_row_at_its_index() {
    use asv_fixed_time::studies::{join_rows, run_study_point};
    let fixed = Study::from_toml(
        "study = \"fixed-time\"\nseed = 3\ndecades = [0, 1]\nsamples_per_decade = 1\nhorizon = 10.0\nlaws = [\"fixed-time\", \"exponential\"]\n",
    )
    .unwrap();
    let steps = Study::from_toml(
        "study = \"step-size\"\ncoarsest = 0.01\nlevels = 3\nhorizon = 1.0\nlaws = [\"ismc-case1\"]\n",
    )
    .unwrap();
    for study in [&fixed, &steps] {
        let all = run_study(study, &|| {}).unwrap();
        let mut alone: Vec<Row> = (0..all.len())
            .map(|i| run_study_point(study, i).unwrap())
            .collect();
        join_rows(study, &mut alone);
        assert_eq!(format!("{alone:?}"), format!("{all:?}"), "{}", study.name());
        let e = run_study_point(study, all.len()).unwrap_err();
        assert!(e.to_string().contains("`index`"), "{e}");
    }
    // The fixed-time rows have a bound; the step-size rows an observed order.
    let fixed_rows = run_study(&fixed, &|| {}).unwrap();
    assert!(fixed_rows.iter().any(|r| r.bound.is_some()));
    let step_rows = run_study(&steps, &|| {}).unwrap();
    assert!(step_rows[0].extra[1].is_some());
}

/// `join_rows` by hand-built rows: the order is log₂ of successive
/// differences of one law, never across two laws, not where a difference is
/// zero (either side), and a row without the order's slot is left as it is.
/// Catches the law test inverted or read from the wrong row, and the
/// positivity guards loosened to ≥ or joined by "or" (each mutation of
/// cargo-mutants that the runs above missed).
#[test]
fn join_rows_pairs_only_successive_levels_of_one_law_with_positive_differences() {
    use asv_fixed_time::studies::join_rows;
    let steps = Study::from_toml(
        "study = \"step-size\"\ncoarsest = 0.01\nlevels = 2\nhorizon = 1.0\nlaws = [\"ismc-case1\"]\n",
    )
    .unwrap();
    let row = |law: &str, d: Option<f64>| Row {
        extra: vec![d, None],
        ..blank_row(law)
    };
    let mut rows = vec![
        row("a", Some(8.0)),
        row("a", Some(1.0)), // a's last level: the next row is another law's
        row("b", Some(4.0)),
        row("b", Some(0.0)), // a zero difference on the right
        row("c", Some(0.0)),
        row("c", Some(2.0)), // a zero difference on the left
        row("d", Some(3.0)),
        Row {
            extra: vec![Some(1.5)], // no slot for the order
            ..blank_row("d")
        },
    ];
    let short = rows[6].clone();
    join_rows(&steps, &mut rows);
    assert_eq!(rows[0].extra[1], Some(3.0)); // log₂(8/1)
    assert_eq!(rows[1].extra[1], None, "joined across laws a and b");
    assert_eq!(
        rows[2].extra[1], None,
        "joined over a zero difference (right)"
    );
    assert_eq!(
        rows[4].extra[1], None,
        "joined over a zero difference (left)"
    );
    assert_eq!(rows[6].extra[1], Some((3.0_f64 / 1.5).log2()));
    assert_eq!(rows[7].extra, vec![Some(1.5)]);
    assert_eq!(short.extra[1], None);
    // Another study's rows are not joined at all.
    let model = Study::preset("model-error").unwrap();
    let mut untouched = vec![row("a", Some(8.0)), row("a", Some(1.0))];
    join_rows(&model, &mut untouched);
    assert_eq!(untouched[0].extra[1], None);
}

/// The model-error study's own columns, against the run they come from: a
/// study with spread 0 runs the presets on the nominal plant, so its pose
/// and velocity settling times to 1e-3 are those of ‖η_e‖∞ and ‖σ_e‖∞ of
/// the preset's trace (the later of the two is the combined column), and
/// its Assumption ratio is max over axes of sup|Φ̇ᵢ|/βᵢ (FTUO) or
/// sup|ḋᵢ|/βᵢ (FTDO) from the trace and the scenario's β. Catches the two
/// norms swapped or merged, a ratio of the wrong rate or the wrong β, and
/// columns in the wrong order.
#[test]
fn model_error_rows_name_pose_velocity_and_the_assumption_apart() {
    use asv_fixed_time::scenario::Scenario;
    let study = Study::from_toml(
        "study = \"model-error\"\nseed = 1\nruns = 1\nhorizon = 50.0\nspread = 0.0\nlaws = [\"ftdo-ismc\", \"ftuo-ismc\"]\n",
    )
    .unwrap();
    assert_eq!(
        study.extra_names(),
        [
            "settle_eta_1e-3",
            "settle_sigma_1e-3",
            "assumption_rate_over_beta"
        ]
    );
    let rows = run_study(&study, &|| {}).unwrap();
    let settle = |t: &[f64], v: &[f64]| {
        let last = v.iter().rposition(|x| *x >= 1e-3);
        last.map_or(Some(t[0]), |i| t.get(i + 1).copied())
    };
    for row in &rows {
        let sc = Scenario::preset(&row.law).unwrap();
        let trace = sc.run().unwrap();
        let t: Vec<f64> = trace.samples.iter().map(|p| p.t).collect();
        let eta: Vec<f64> = trace.samples.iter().map(|p| p.eta_e.amax()).collect();
        let sigma: Vec<f64> = trace.samples.iter().map(|p| p.sigma_e.amax()).collect();
        let beta = sc.law.paper_observer().unwrap().beta;
        let lumped = row.law == "ftuo-ismc";
        let ratio = (0..3)
            .map(|i| {
                let sup = trace
                    .samples
                    .iter()
                    .map(|p| {
                        let rate = if lumped {
                            p.lumped_disturbance_rate
                        } else {
                            p.disturbance_rate
                        };
                        rate[i].abs()
                    })
                    .fold(0.0, f64::max);
                sup / beta[i]
            })
            .fold(0.0, f64::max);
        assert_eq!(row.extra[0], settle(&t, &eta), "{}: pose", row.law);
        assert_eq!(row.extra[1], settle(&t, &sigma), "{}: velocity", row.law);
        let later = row.extra[0].zip(row.extra[1]).map(|(a, b)| a.max(b));
        assert_eq!(row.settling[2], later, "{}: the combined column", row.law);
        assert_eq!(
            row.extra[2],
            Some(ratio),
            "{}: the assumption ratio",
            row.law
        );
        // The 5.3 run's Assumption 2 fails (|Φ̇₃(0)| = 7.11 > β₃ = 4); 5.2's holds.
        assert_eq!(ratio > 1.0, lumped, "{}: ratio {ratio}", row.law);
    }
    let csv = rows_csv(&study, &rows);
    assert!(csv.lines().next().unwrap().ends_with(
        "settle_max_eta_sigma_1e-3,surface_time,peak_tau,chattering_ratio,bound,bound_held,diverged_at,settle_eta_1e-3,settle_sigma_1e-3,assumption_rate_over_beta"
    ));
}

/// The delay dimension of the sampling study: a delayed point is run with
/// one period of delay (its row equals the library's sampled loop with
/// `Timing::OnePeriodDelay`, and differs from the undelayed one), its
/// input column says so, and a delay of 2 is refused naming `delays[1]`.
#[test]
fn the_sampling_study_runs_a_delayed_point_with_one_period_of_delay() {
    use asv_fixed_time::control::Timing;
    use asv_fixed_time::sim::{SampleClock, SampledConfig};
    let text = "study = \"sampling-and-limits\"\nrates = [50.0]\nlimits = []\nunlimited = true\nhorizon = 2.0\nlaws = [\"ftuo-ismc\"]\ndelays = [0, 1]\n";
    let study = Study::from_toml(text).unwrap();
    assert_eq!(study.input_names().last(), Some(&"delay_periods"));
    let rows: Vec<Row> = (0..2)
        .map(|i| asv_fixed_time::studies::run_study_point(&study, i).unwrap())
        .collect();
    assert_eq!((rows[0].inputs[4], rows[1].inputs[4]), (0.0, 1.0));
    let sc = asv_fixed_time::scenario::Scenario::preset("ftuo-ismc").unwrap();
    let chattering = |timing| {
        let trace = sc
            .run_sampled(
                None,
                &SampledConfig {
                    rate: 50.0,
                    plant_step: sc.sim.step,
                    horizon: 2.0,
                    divergence_bound: 1e6,
                    timing,
                    clock: SampleClock::Multiples,
                },
            )
            .unwrap();
        asv_fixed_time::sim::tau_columns(&trace)
            .iter()
            .map(|c| asv_fixed_time::analysis::metrics::chattering_ratio(c, 0.02, 2.0))
            .fold(0.0, f64::max)
    };
    // The delay shifts τ by a period (the same peak) and changes the rest.
    assert_eq!(rows[1].chattering_ratio, chattering(Timing::OnePeriodDelay));
    assert_eq!(rows[0].chattering_ratio, chattering(Timing::Immediate));
    assert_ne!(rows[0].chattering_ratio, rows[1].chattering_ratio);
    assert_eq!(rows[0].peak_tau, rows[1].peak_tau);
    let bad = text.replace("delays = [0, 1]", "delays = [0, 2]");
    let e = Study::from_toml(&bad).unwrap_err().to_string();
    assert!(e.contains("delays[1]") && e.contains("line 7"), "{e}");
}
