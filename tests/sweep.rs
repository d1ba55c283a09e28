//! The sweep engine: determinism whatever the thread count, the fixed-time
//! study's three laws against a closed form, study files refused with their
//! line, the observed order from successive differences, the adaptive and
//! fixed-step runs alike, and the model-error points and step-size twins.
//! What a study hands on (figure, point runs, joined rows): tests/sweep_rows.rs.

use asv_fixed_time::studies::{mean_observed_order, rows_csv, run_study, Row, Study, StudyError};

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
        + asv_fixed_time::certificate::standard_lemma1_certificate(&law)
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
    for name in asv_fixed_time::studies::PRESETS {
        assert!(Study::preset(name).is_some(), "{name}");
    }
}

/// A row of `law` that measured nothing, for tests that set a few fields.
pub(crate) fn blank_row(law: &str) -> Row {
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
        integrator: asv_fixed_time::studies::Integrator::Rk4,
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
    let study = Study::ModelError(asv_fixed_time::studies::ModelErrorStudy {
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
    assert_eq!(row.integrator, asv_fixed_time::studies::Integrator::Dopri5);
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
