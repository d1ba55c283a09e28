//! The command-line tool on bad input: a clear error and exit code 1, never a panic.

use std::process::Command;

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

#[test]
fn bad_scenarios_and_arguments_give_errors_not_panics() {
    let dir = std::env::temp_dir().join(format!("asv-fixed-time-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let preset = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/ismc-case1.toml"
    ))
    .unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, preset.replace("alpha = 0.5", "alpha = 1.5")).unwrap();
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
    let (code, err) = run(&["simulate", bad.to_str().unwrap()]);
    assert!(code == 1 && err.contains("--out"), "{err}");
    let (code, err) = run(&["fly"]);
    assert!(code == 1 && err.contains("usage"), "{err}");
    let (code, _) = run(&["--help"]);
    assert_eq!(code, 0);
    let _ = std::fs::remove_dir_all(&dir);
}
