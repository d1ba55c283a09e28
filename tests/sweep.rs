//! The sweep engine: determinism whatever the thread count, the fixed-time
//! study's three laws against a closed form, and study files refused with
//! their line.

use asv_fixed_time::sweep::{mean_observed_order, rows_csv, run_study, Row, Study, StudyError};

fn small_fixed_time(seed: u64) -> Study {
    Study::from_toml(&format!(
        "study = \"fixed-time\"\nseed = {seed}\ndecades = [1, 3]\nsamples_per_decade = 1\nhorizon = 20.0\nlaws = [\"fixed-time\", \"finite-time\", \"exponential\"]\n"
    ))
    .unwrap()
}

fn csv_on(threads: usize, study: &Study) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| rows_csv(study, &run_study(study, &|| {}).unwrap()))
}

/// Catches a point drawn inside a parallel task (its random numbers would
/// then depend on the schedule) or rows collected in completion order.
#[test]
fn same_seed_same_csv_on_one_and_two_threads() {
    let study = Study::from_toml(
        "study = \"initial-conditions\"\nseed = 7\nruns = 3\nhorizon = 2.0\nposition_box = 2.0\nheading_box = 0.5\nvelocity_box = 0.5\nlaws = [\"ismc-case1\", \"ftuo-ismc\"]\n",
    )
    .unwrap();
    let one = csv_on(1, &study);
    let two = csv_on(2, &study);
    assert_eq!(one, two);
    assert_eq!(one.lines().count(), 1 + 6);
    // The seed is used: another seed draws other initial states.
    let other = Study::from_toml(
        "study = \"initial-conditions\"\nseed = 8\nruns = 3\nhorizon = 2.0\nposition_box = 2.0\nheading_box = 0.5\nvelocity_box = 0.5\nlaws = [\"ismc-case1\", \"ftuo-ismc\"]\n",
    )
    .unwrap();
    assert_ne!(csv_on(2, &other), two);
}

/// More work than threads, and uneven: 64 runs whose costs differ (pose
/// offsets up to 400 m shrink the step rule's h to 0.5 ms, and the ISMC's
/// large offsets take the adaptive pair while the FTUO-ISMC's take fixed
/// RK4), on 1, 2 and 4 threads: the same CSV byte for byte. With 6 tasks
/// on 2 threads a schedule-dependent bug (a point drawn inside a task, rows
/// in completion order) shows only by chance; here the schedules differ
/// from run to run. Every thread count also checks that rows come in point
/// order and that the paths differ (so the runs are uneven).
#[test]
fn sixty_four_uneven_runs_give_one_csv_on_one_two_and_four_threads() {
    let study = Study::from_toml(
        "study = \"initial-conditions\"\nseed = 11\nruns = 32\nhorizon = 1.0\nposition_box = 400.0\nheading_box = 3.0\nvelocity_box = 2.0\nlaws = [\"ismc-case1\", \"ftuo-ismc\"]\n",
    )
    .unwrap();
    let one = csv_on(1, &study);
    assert_eq!(one.lines().count(), 1 + 64);
    let integrators: std::collections::BTreeSet<&str> = one
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(12).unwrap())
        .collect();
    assert!(
        integrators.len() >= 2,
        "{integrators:?}: the runs are not uneven"
    );
    for (k, line) in one.lines().skip(1).enumerate() {
        assert!(line.starts_with(&format!("{k},")), "row {k} out of order");
    }
    for threads in [2, 4] {
        assert_eq!(csv_on(threads, &study), one, "{threads} threads");
    }
}

/// Theorem 1's fixed time against the same surface with the k'' terms
/// removed and with the linear terms alone. Independent expectation for the
/// linear law: once on the surface the errors obey ẍ = −k₁'x − k₂'ẋ, whose
/// slow rate is λ = (k₂' − √(k₂'² − 4k₁'))/2 = 1.382 s⁻¹ for k' = 5, so
/// each decade of initial error adds ln 10/λ = 1.666 s. Catches a variant
/// that keeps terms it should drop (its time would not grow linearly in
/// log r), a fixed-time law that grows, or a bound that does not hold.
#[test]
fn fixed_time_plateaus_while_finite_time_and_exponential_grow() {
    let study = small_fixed_time(1);
    let rows = run_study(&study, &|| {}).unwrap();
    let times = |law: &str| -> Vec<f64> {
        rows.iter()
            .filter(|r| r.law == law)
            .map(|r| r.settling[2].expect("settles within 20 s"))
            .collect()
    };
    let (fixed, finite, linear) = (
        times("fixed-time"),
        times("finite-time"),
        times("exponential"),
    );
    let lambda = (5.0 - (25.0_f64 - 20.0).sqrt()) / 2.0;
    let per_decade = 10f64.ln() / lambda;
    for w in linear.windows(2) {
        let step = w[1] - w[0];
        assert!(
            (step - per_decade).abs() < 0.1 * per_decade,
            "exponential law: {step} s per decade vs ln 10/λ = {per_decade}"
        );
    }
    for w in finite.windows(2) {
        assert!(w[1] - w[0] > 1.5, "finite-time law must grow: {finite:?}");
    }
    let increments: Vec<f64> = fixed.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(
        increments[1] < 0.7 * increments[0],
        "fixed-time increments must shrink: {fixed:?}"
    );
    // The bound is Theorem 1's T_f1 = T₀ + t_f (a sum), from the bound and
    // the certificate computed here.
    let sc = asv_fixed_time::scenario::Scenario::preset("ismc-case1").unwrap();
    let law = asv_fixed_time::control::FixedTimeLaw::new(sc.fixed_time).unwrap();
    let t_f1 = asv_fixed_time::bounds::reaching_time_bound(&sc.reaching)
        + asv_fixed_time::report::lemma1_certificate(&law)
            .unwrap()
            .bound;
    for r in rows.iter().filter(|r| r.law == "fixed-time") {
        assert_eq!(r.bound, Some(t_f1));
        assert_eq!(r.bound_held, Some(true), "{r:?}");
        assert!(r.bound.unwrap() > r.settling[2].unwrap());
    }
    assert!(rows
        .iter()
        .filter(|r| r.law != "fixed-time")
        .all(|r| r.bound.is_none()));
}

#[test]
fn a_bad_study_file_is_refused_with_its_line() {
    // Unknown key: toml's message carries the line.
    let e = Study::from_toml("study = \"model-error\"\nseed = 1\nrun = 3\n").unwrap_err();
    assert!(matches!(e, StudyError::Parse { .. }));
    assert!(e.to_string().contains("line 3"), "{e}");
    // Out of range: the field named, with its line.
    let text = "study = \"model-error\"\nseed = 1\nruns = 3\nhorizon = 10.0\nspread = 1.5\nlaws = [\"ftdo-ismc\"]\n";
    let e = Study::from_toml(text).unwrap_err();
    assert!(
        e.to_string().contains("line 5") && e.to_string().contains("spread"),
        "{e}"
    );
    // An unknown law, by its name and line, with the presets it could be.
    let text = "study = \"model-error\"\nseed = 1\nruns = 3\nhorizon = 10.0\nspread = 0.3\nlaws = [\n  \"ftdo-ismc\",\n  \"ftdo\",\n]\n";
    let e = Study::from_toml(text).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("`ftdo`")
            && message.contains("line 8")
            && message.contains("ftuo-ismc-uniform"),
        "{e}"
    );
    // A horizon off the 10 ms record grid.
    let text = "study = \"fixed-time\"\nseed = 1\ndecades = [0, 1]\nsamples_per_decade = 1\nhorizon = 1.005\nlaws = [\"fixed-time\"]\n";
    let e = Study::from_toml(text).unwrap_err();
    assert!(
        e.to_string().contains("horizon") && e.to_string().contains("line 5"),
        "{e}"
    );
    // Every preset parses.
    for name in asv_fixed_time::sweep::PRESETS {
        assert!(Study::preset(name).is_some(), "{name}");
    }
}

/// A row of `law` that measured nothing, for tests that set a few fields.
fn blank_row(law: &str) -> Row {
    Row {
        index: 0,
        law: law.into(),
        inputs: vec![],
        step: 0.0,
        settling: [None; 3],
        surface_time: None,
        peak_tau: 0.0,
        chattering_ratio: 0.0,
        bound: None,
        bound_held: None,
        diverged_at: None,
        extra: vec![],
        integrator: asv_fixed_time::sweep::Integrator::Rk4,
        steps: 0,
        rejected_steps: 0,
    }
}

/// The observed order from successive differences: differences shrinking
/// 16× per halving are order 4, 2× order 1; levels under the floor are left
/// out. Catches an inverted ratio or orders paired across laws.
#[test]
fn observed_order_is_the_mean_log2_ratio_of_successive_differences() {
    let row = |law: &str, d: f64| Row {
        extra: vec![Some(d), None],
        ..blank_row(law)
    };
    let mut rows = vec![
        row("a", 1.0),
        row("a", 1.0 / 16.0),
        row("a", 1.0 / 256.0),
        row("a", 1e-20),
        row("b", 1.0),
        row("b", 0.5),
    ];
    // What run_study fills in: log2 of each ratio within one law.
    for k in 0..rows.len() - 1 {
        if rows[k].law == rows[k + 1].law {
            rows[k].extra[1] =
                Some((rows[k].extra[0].unwrap() / rows[k + 1].extra[0].unwrap()).log2());
        }
    }
    assert_eq!(mean_observed_order(&rows, "a", 1e-12), Some(4.0));
    assert_eq!(mean_observed_order(&rows, "b", 1e-12), Some(1.0));
    assert_eq!(mean_observed_order(&rows, "c", 1e-12), None);
}

/// A study built in code (not parsed) is still validated before it runs:
/// no panic on a law that is not a preset, no negative box.
#[test]
fn an_unvalidated_study_is_refused_not_run() {
    let study = Study::ModelError(asv_fixed_time::sweep::ModelErrorStudy {
        seed: 1,
        runs: 2,
        horizon: 1.0,
        spread: -0.5,
        laws: vec![asv_fixed_time::scenario::Preset::FtdoIsmc],
    });
    assert!(matches!(
        run_study(&study, &|| {}),
        Err(StudyError::Invalid { .. })
    ));
    // A law that is no preset cannot be written: `laws` holds `Preset`s.
    // A study whose finest step would take over 2e7 steps in one run.
    let text = "study = \"fixed-time\"\nseed = 1\ndecades = [0, 6]\nsamples_per_decade = 1\nhorizon = 200.0\nlaws = [\"fixed-time\"]\n";
    let e = Study::from_toml(text).unwrap_err();
    assert!(e.to_string().contains("2e7"), "{e}");
}

/// The adaptive path of a continuous study run (r > 200, no sign()
/// observer) against the fixed-step run the step rule would have taken:
/// the same settling times to 0.02 s. Catches an adaptive row that measures
/// another error or reads the samples at the wrong times.
#[test]
fn adaptive_and_fixed_step_study_runs_agree() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::{settling_time, SimConfig};
    let study = Study::from_toml(
        "study = \"fixed-time\"\nseed = 3\ndecades = [3, 3]\nsamples_per_decade = 1\nhorizon = 20.0\nlaws = [\"fixed-time\"]\n",
    )
    .unwrap();
    let rows = run_study(&study, &|| {}).unwrap();
    let row = &rows[0];
    assert_eq!(row.integrator, asv_fixed_time::sweep::Integrator::Dopri5);
    assert_eq!(row.integrator.name(), "dopri5");
    assert!(row.steps > 0);
    let (r, direction, heading) = (row.inputs[0], row.inputs[1], row.inputs[2]);
    let mut sc = Scenario::preset("ismc-case1").unwrap();
    let ic = &mut sc.initial;
    ic.eta = [
        ic.eta_d[0] + r * direction.cos(),
        ic.eta_d[1] + r * direction.sin(),
        ic.eta_d[2] + heading,
    ];
    ic.nu = ic.nu_d;
    let trace = sc
        .run_with(&SimConfig {
            step: 2e-4,
            horizon: 20.0,
            record_interval: 0.01,
            divergence_bound: 1e6,
        })
        .unwrap();
    let t: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
    let e: Vec<f64> = trace
        .samples
        .iter()
        .map(|s| s.eta_e.amax().max(s.sigma_e.amax()))
        .collect();
    for (k, level) in [1e-1, 1e-2, 1e-3].into_iter().enumerate() {
        let fixed = settling_time(&t, &e, level).unwrap();
        let adaptive = row.settling[k].unwrap();
        assert!(
            (fixed - adaptive).abs() <= 0.02,
            "level {level}: fixed {fixed} vs adaptive {adaptive}"
        );
    }
}

/// What cargo-mutants found untested in `sweep.rs`: the model-error points
/// carry their scales into the plant, a TOML syntax error names its line,
/// `runs` must be 1 to 100000, and the step-size twin runs at h/2 (a twin at
/// h would make every difference zero).
#[test]
fn model_error_points_step_size_twins_and_syntax_lines() {
    let study = Study::from_toml(
        "study = \"model-error\"\nseed = 5\nruns = 2\nhorizon = 1.0\nspread = 0.3\nlaws = [\"ftdo-ismc\"]\n",
    )
    .unwrap();
    for p in study.points().unwrap() {
        let plant = p.scenario.plant.expect("a plant apart from the model");
        assert_eq!(
            [plant.inertia_scale, plant.damping_scale],
            [p.inputs[0], p.inputs[1]]
        );
        assert!(p
            .inputs
            .iter()
            .all(|f| (0.7..=1.3).contains(f) && *f != 1.0));
    }
    let e = Study::from_toml("study = \"model-error\"\nseed = = 1\n").unwrap_err();
    assert!(e.to_string().contains("line 2"), "{e}");
    for runs in [0, 100_001] {
        let text = format!("study = \"model-error\"\nseed = 1\nruns = {runs}\nhorizon = 1.0\nspread = 0.3\nlaws = [\"ftdo-ismc\"]\n");
        let e = Study::from_toml(&text).unwrap_err();
        assert!(
            e.to_string().contains("runs") && e.to_string().contains("line 3"),
            "{e}"
        );
    }
    let study = Study::from_toml(
        "study = \"step-size\"\ncoarsest = 0.01\nlevels = 3\nhorizon = 2.0\nlaws = [\"ismc-case1\"]\n",
    )
    .unwrap();
    let rows = run_study(&study, &|| {}).unwrap();
    let diffs: Vec<f64> = rows.iter().map(|r| r.extra[0].unwrap()).collect();
    assert!(diffs.iter().all(|d| *d > 0.0), "{diffs:?}");
    assert!(diffs[0] > diffs[1] && diffs[1] > diffs[2], "{diffs:?}");
    assert_eq!(rows[2].extra[1], None, "the finest level has no next level");
    assert!(rows[0].extra[1].unwrap() > 1.0);
}

/// The study figure a person reads without the text: every drawn line apart
/// by colour or dash (nine lines: three laws, one colour each, in three
/// limit cases, solid, dashed and dotted), a run that never settled marked
/// × above the data in its line's colour and in its line's own row instead
/// of left out, a line that never settled still named, and a heading that
/// names the study.
#[test]
fn study_figures_keep_lines_apart_and_mark_runs_that_never_settle() {
    use asv_fixed_time::report::figures::{Mark, Stroke};
    let study = Study::preset("sampling-and-limits").unwrap();
    // The preset's limits: [100, 100, 20] and [50, 50, 10].
    let row = |law: &str, limit: f64, rate: f64, settle: Option<f64>| Row {
        inputs: vec![rate, limit, limit, limit / 5.0],
        settling: [None, settle, None],
        extra: vec![Some(0.0)],
        integrator: asv_fixed_time::sweep::Integrator::Sampled,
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
    let figure = asv_fixed_time::sweep::study_figure(&study, &rows);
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

/// Each point run alone ([`run_study_point`], what the Python binding's Dask
/// example distributes) is the row `run_study` gives at its index, bound
/// included (the fixed-time study's points carry T₀ + t_f), and a step-size
/// study's observed order is joined afterwards by [`join_rows`]. Catches a
/// point run with another's inputs or bound, and an order left unjoined.
#[test]
fn a_point_run_alone_is_the_studys_row_at_its_index() {
    use asv_fixed_time::sweep::{join_rows, run_study_point};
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
    use asv_fixed_time::sweep::join_rows;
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
        let beta = sc.observer.unwrap().beta;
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
