//! The command-line tool on bad input: a clear error, exit code 1 for a bad
//! file or run and 2 for bad arguments (with usage), never a panic.

use std::process::Command;

use crate::common::fresh_dir;

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asv-fixed-time"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh directory holding `file.toml`, the committed preset `preset`
/// with `from` replaced by `to`.
fn edited_preset(tag: &str, preset: &str, from: &str, to: &str) -> tempfile::TempDir {
    let guard = fresh_dir(tag);
    let dir = guard.path();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(format!("{preset}.toml")),
    )
    .unwrap();
    assert!(text.contains(from), "{preset}: no `{from}` to edit");
    std::fs::write(dir.join("file.toml"), text.replace(from, to)).unwrap();
    guard
}

#[test]
fn bad_scenarios_and_arguments_give_errors_not_panics() {
    let guard = edited_preset("bad", "ismc-case1", "alpha = 0.5", "alpha = 1.5");
    let dir = guard.path();
    let bad = dir.join("file.toml");
    let out = dir.join("out");
    let (code, err) = run(&[
        "simulate",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("reaching.alpha") && err.contains("line") && !err.contains("panicked"),
        "{err}"
    );
    let (code, err) = run(&[
        "simulate",
        "no-such-file.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(code == 1 && err.contains("no-such-file.toml"), "{err}");
}

#[test]
fn step_levels_reach_the_summary() {
    // `--step-levels 3` is accepted and sets the observer run's study: three
    // steps in summary.json, not the default five (a flag parsed and then
    // dropped shows here).
    let guard = edited_preset("levels", "ftdo-ismc", "horizon = 50.0", "horizon = 2.0");
    let dir = guard.path();
    let short = dir.join("file.toml");
    let out = dir.join("out");
    let (code, err) = run(&[
        "simulate",
        short.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--step-levels",
        "3",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let steps = json["runs"]["ftdo-ismc"]["step_convergence"]["steps"]
        .as_array()
        .unwrap_or_else(|| panic!("{json:#}"))
        .len();
    assert_eq!(steps, 3);
}

#[test]
fn bad_arguments_are_refused_with_usage_and_exit_code_2() {
    // A mistyped flag must not fall back to a default: `--outt` once wrote
    // into ./out without a word.
    let (code, err) = run(&["reproduce", "--outt", "somewhere"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--outt") && err.contains("Usage"), "{err}");
    let (code, err) = run(&["simulate", "x.toml"]);
    assert!(code == 2 && err.contains("--out"), "missing value: {err}");
    let (code, err) = run(&["reproduce", "--out"]);
    assert!(
        code == 2 && err.contains("--out"),
        "flag without value: {err}"
    );
    // The step study's level count: 3 to 7, a whole number.
    for bad in ["2", "8", "x", "3.5"] {
        let (code, err) = run(&["reproduce", "--step-levels", bad, "--out", "unused"]);
        assert!(
            code == 2 && err.contains(&format!("invalid value '{bad}' for '--step-levels <N>'")),
            "{bad}: {err}"
        );
    }
    let (code, err) = run(&["fly"]);
    assert!(code == 2 && err.contains("Usage"), "{err}");
    for args in [
        &["--help"][..],
        &["simulate", "--help"],
        &["reproduce", "--help"],
        &["presets", "--help"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_asv-fixed-time"))
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Usage"),
            "{args:?}"
        );
    }
    let out = Command::new(env!("CARGO_BIN_EXE_asv-fixed-time"))
        .arg("--version")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")));
}

/// `sweep`: an unknown preset or a missing study is a usage error (2); a
/// study file with a value out of range names the field and its line (1).
#[test]
fn sweep_refuses_bad_presets_and_study_files() {
    let guard = fresh_dir("sweep");
    let dir = guard.path();
    let out = dir.join("out");
    let (code, err) = run(&[
        "sweep",
        "--preset",
        "fixed-tme",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("fixed-time") && !err.contains("panicked"),
        "{err}"
    );
    let (code, err) = run(&["sweep", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "study = \"model-error\"\nseed = 1\nruns = 3\nhorizon = 10.0\nspread = 1.5\nlaws = [\"ftdo-ismc\"]\n",
    )
    .unwrap();
    let (code, err) = run(&[
        "sweep",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("spread") && err.contains("line 5") && !err.contains("panicked"),
        "{err}"
    );
}
