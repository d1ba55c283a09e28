//! Scenario files: the shipped Section 5 presets load to the built-in runs,
//! and malformed files give errors that name the key and its line.

use asv_fixed_time::scenario::{Scenario, ScenarioError, SECTION5_RUNS};

fn preset_file(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn shipped_presets_load_to_the_built_in_runs() {
    for name in SECTION5_RUNS {
        let loaded =
            Scenario::from_toml(&preset_file(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            loaded,
            Scenario::preset(name).unwrap(),
            "{name}.toml differs from the built-in preset"
        );
    }
}

#[test]
fn an_unknown_key_is_named_with_its_line() {
    let text = preset_file("ismc-case1").replace("xi_2 = 3.0", "xi_2 = 3.0\nxi_3 = 1.0");
    let line = text.lines().position(|l| l.starts_with("xi_3")).unwrap() + 1;
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(
        err.contains("xi_3") && err.contains(&format!("line {line}")),
        "{err}"
    );
}

#[test]
fn a_missing_field_is_named() {
    let text: String = preset_file("ftdo-ismc")
        .lines()
        .filter(|l| !l.starts_with("alpha"))
        .map(|l| format!("{l}\n"))
        .collect();
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(err.contains("alpha"), "{err}");
}

#[test]
fn a_value_out_of_its_domain_is_named_with_its_line() {
    let text = preset_file("ftuo-ismc").replace("rho = 0.3", "rho = 1.5");
    let line = text.lines().position(|l| l.starts_with("rho")).unwrap() + 1;
    match Scenario::from_toml(&text) {
        Err(ScenarioError::Invalid {
            error,
            line: Some(l),
        }) => {
            assert_eq!(error.field, "fixed_time.rho");
            assert_eq!(l, line);
        }
        other => panic!("{other:?}"),
    }
    let text =
        preset_file("ftdo-ismc").replace("beta = [9.0, 6.0, 3.0]", "beta = [9.0, -6.0, 3.0]");
    let err = Scenario::from_toml(&text).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("observer.beta[1]") && msg.contains("line"),
        "{msg}"
    );
    let text = preset_file("ismc-case2").replace("m = 23.8", "m = nan");
    let msg = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(msg.contains("vessel.m") && msg.contains("line 6"), "{msg}");
}

#[test]
fn malformed_toml_and_wrong_tables_are_errors_not_panics() {
    for bad in [
        "law = ",
        "name = \"x\"\nlaw = \"pid\"",
        "",
        "[sim]\nstep = \"fast\"",
    ] {
        assert!(
            matches!(Scenario::from_toml(bad), Err(ScenarioError::Parse(_))),
            "{bad:?}"
        );
    }
    // An observer table on a law without observer, and a missing one on a law with it.
    let with_observer = preset_file("ismc-case1") + "\n[observer]\nlambda_1 = [6.0, 6.0, 6.0]\nlambda_2 = [6.0, 6.0, 6.0]\nbeta = [9.0, 6.0, 3.0]\ngamma = [0.3, 0.3, 0.8]\n";
    let err = Scenario::from_toml(&with_observer).unwrap_err().to_string();
    assert!(err.contains("observer"), "{err}");
    let without: String = preset_file("ftdo-ismc")
        .split("[observer]")
        .next()
        .unwrap()
        .to_string()
        + &preset_file("ftdo-ismc")
            .split("[initial]")
            .nth(1)
            .map(|r| format!("[initial]{r}"))
            .unwrap();
    let err = Scenario::from_toml(&without).unwrap_err().to_string();
    assert!(err.contains("observer"), "{err}");
    // A step that does not divide the horizon.
    let err = Scenario::from_toml(
        &preset_file("ismc-case1").replace("horizon = 50.0", "horizon = 50.0005"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("sim.horizon"), "{err}");
}
