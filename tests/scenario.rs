//! Scenario files: the shipped Section 5 presets load to the built-in runs,
//! and malformed files give errors that name the key and its line.

use asv_fixed_time::scenario::{Scenario, ScenarioError, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};

/// A shipped preset file, `scenarios/NAME.toml`.
pub(crate) fn preset_file(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn shipped_presets_load_to_the_built_in_runs() {
    for name in SECTION5_RUNS.iter().chain(&UNIFORM_OBSERVER_RUNS) {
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

/// The line an invalid-value error reports for `text`.
fn error_line(text: &str) -> (String, Option<usize>) {
    match Scenario::from_toml(text) {
        Err(ScenarioError::Invalid { error, line }) => (error.field.to_string(), line),
        other => panic!("expected an invalid value, got {other:?}"),
    }
}

#[test]
fn error_lines_come_from_toml_spans_for_inline_tables_dotted_keys_and_arrays() {
    // The same scenario written three other ways TOML allows; the line of the
    // offending key must follow it (the old hand re-parser found none of these).
    let base = preset_file("ismc-case1");
    let sc = Scenario::from_toml(&base).unwrap();
    let g = sc.reaching;
    // 1. [reaching] as an inline table on one line, with α out of its domain.
    let inline = format!(
        "reaching = {{ xi_1 = {}, xi_2 = {}, alpha = 1.5, beta = {} }}",
        g.xi_1, g.xi_2, g.beta
    );
    let text = replace_table(&base, "reaching", &inline);
    let expected = text
        .lines()
        .position(|l| l.starts_with("reaching = {"))
        .unwrap()
        + 1;
    assert_eq!(error_line(&text), ("reaching.alpha".into(), Some(expected)));
    // 2. Dotted keys at the top level: `fixed_time.rho = 1.5`.
    let f = sc.fixed_time;
    let dotted = format!(
        "fixed_time.k1 = {}\nfixed_time.k1_prime = {}\nfixed_time.k1_double_prime = {}\nfixed_time.k2 = {}\nfixed_time.k2_prime = {}\nfixed_time.k2_double_prime = {}\nfixed_time.rho = 1.5",
        f.k1, f.k1_prime, f.k1_double_prime, f.k2, f.k2_prime, f.k2_double_prime
    );
    let text = replace_table(&base, "fixed_time", &dotted);
    let expected = text
        .lines()
        .position(|l| l.starts_with("fixed_time.rho"))
        .unwrap()
        + 1;
    assert_eq!(error_line(&text), ("fixed_time.rho".into(), Some(expected)));
    // 3. A multi-line array: the element's own line.
    let ftdo = preset_file("ftdo-ismc");
    let text = ftdo.replace(
        "beta = [9.0, 6.0, 3.0]",
        "beta = [\n    9.0,\n    -6.0,\n    3.0,\n]",
    );
    let expected = text.lines().position(|l| l.trim() == "-6.0,").unwrap() + 1;
    assert_eq!(
        error_line(&text),
        ("observer.beta[1]".into(), Some(expected))
    );
}

/// `text` with the `[name]` table (header to the next header) replaced by `with`,
/// placed before the first table so top-level keys stay top-level.
fn replace_table(text: &str, name: &str, with: &str) -> String {
    let mut kept = Vec::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.trim() == format!("[{name}]");
        }
        if !skipping {
            kept.push(line);
        }
    }
    let first_table = kept.iter().position(|l| l.starts_with('[')).unwrap();
    let mut out: Vec<String> = kept[..first_table].iter().map(|s| s.to_string()).collect();
    out.push(with.to_string());
    out.extend(kept[first_table..].iter().map(|s| s.to_string()));
    out.join("\n") + "\n"
}

#[test]
fn the_uniform_observer_tables_are_validated_and_named() {
    // A bad gain names the table, the key, the axis and its line.
    let text =
        preset_file("ftdo-ismc-uniform").replace("k_1 = [6.0, 6.0, 6.0]", "k_1 = [6.0, -6.0, 6.0]");
    let line = text.lines().position(|l| l.starts_with("k_1 =")).unwrap() + 1;
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(
        err.contains("uniform_observer.k_1[1]") && err.contains(&format!("line {line}")),
        "{err}"
    );
    // The law needs its own table, and refuses the other one.
    let mut inside = false;
    let without: String = preset_file("ftuo-ismc-uniform")
        .lines()
        .filter(|l| {
            if l.starts_with('[') {
                inside = *l == "[uniform_observer]";
            }
            !inside
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let err = Scenario::from_toml(&without).unwrap_err().to_string();
    assert!(err.contains("needs a [uniform_observer] table"), "{err}");
    let both = preset_file("ftdo-ismc")
        + "\n[uniform_observer]\nk_1 = [6.0, 6.0, 6.0]\nk_2 = [18.0, 12.0, 6.0]\nmu_1 = [1.0, 1.0, 1.0]\nmu_2 = [1.0, 1.0, 1.0]\n";
    let err = Scenario::from_toml(&both).unwrap_err().to_string();
    assert!(err.contains("does not use this table"), "{err}");
}

#[test]
fn a_plant_apart_from_the_model_is_parsed_validated_and_named() {
    let base = preset_file("ftuo-ismc");
    let with = |extra: &str| format!("{base}\n{extra}");
    let sc = Scenario::from_toml(&with(
        "[plant]\ninertia_scale = 1.3\ndamping_scale = 0.7\n\n[plant.set]\nx_g = 0.05\n",
    ))
    .unwrap();
    let built = sc.build().unwrap();
    let (model, plant) = (built.model.params(), built.plant.params());
    // The model stays nominal; the plant is scaled by group, then set.
    assert_eq!(*model, sc.vessel);
    assert_eq!(plant.m, 1.3 * model.m);
    assert_eq!(plant.n_r_dot, 1.3 * model.n_r_dot);
    assert_eq!(plant.y_abs_v_v, 0.7 * model.y_abs_v_v);
    assert_eq!(plant.x_g, 0.05);
    // `[model]` is accepted for `[vessel]`.
    let renamed = base.replace("[vessel]", "[model]");
    assert_eq!(
        Scenario::from_toml(&renamed).unwrap(),
        Scenario::preset("ftuo-ismc").unwrap()
    );
    // A bad scale names plant.<key> and its line; an unknown field is refused with its line.
    let text = with("[plant]\ninertia_scale = 0.0\n");
    let line = text
        .lines()
        .position(|l| l.starts_with("inertia_scale"))
        .unwrap()
        + 1;
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(
        err.contains("plant.inertia_scale") && err.contains(&format!("line {line}")),
        "{err}"
    );
    let err = Scenario::from_toml(&with("[plant.set]\nmass = 30.0\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("mass") && err.contains("line"), "{err}");
    // A plant whose M is no longer positive definite is refused by name.
    let err = Scenario::from_toml(&with("[plant.set]\nx_u_dot = 100.0\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("plant.set.x_u_dot"), "{err}");
}

#[test]
fn model_error_each_law_with_its_plant_scaled() {
    // Measured: each law with its plant's inertia and damping × 0.7, × 1.3 of
    // the model the law knows (printed; README "Embedding"). Asserted: a plant
    // equal to the model (scales 1) gives the bit-identical trace (the plant
    // path adds nothing when plant = model); a scaled plant changes it (the
    // simulator integrates the plant). That the law keeps the nominal model is
    // asserted in a_plant_apart_from_the_model_is_parsed_validated_and_named.
    use asv_fixed_time::scenario::PlantSpec;
    println!("run            scale   settle |eta_e| 1e-2 / 1e-3 (s)   max |eta_e| over 40-50 s");
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc", "ftuo-ismc-uniform"] {
        let nominal = Scenario::preset(name).unwrap();
        let reference = nominal.run().unwrap();
        for scale in [0.7, 1.0, 1.3] {
            let sc = Scenario {
                plant: Some(PlantSpec {
                    inertia_scale: scale,
                    damping_scale: scale,
                    ..PlantSpec::default()
                }),
                ..nominal.clone()
            };
            let trace = sc.run().unwrap();
            let same = trace
                .samples
                .iter()
                .zip(&reference.samples)
                .all(|(a, b)| a.eta == b.eta && a.nu == b.nu);
            assert_eq!(same, scale == 1.0, "{name} x {scale}");
            let settle = |level: f64| match crate::common::eta_settling(&trace, level) {
                None => "—".to_string(),
                Some(t) => format!("{t:.2}"),
            };
            let late = crate::common::late_eta_error(&trace, 40.0);
            println!(
                "{name:17} {scale:.1}   {:>8} / {:>8}   {late:.2e}",
                settle(1e-2),
                settle(1e-3)
            );
        }
    }
}

#[test]
fn a_non_finite_reference_thrust_is_named() {
    let text = preset_file("ismc-case1").replace("surge = 5.0", "surge = nan");
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(err.contains("reference.surge"), "{err}");
}

/// `[plant]` moves the plant only: the law of each of the three kinds and
/// the reference model (13)–(14) are built from the model `[vessel]`. The
/// law's τ at one state equals, bit for bit, the τ of the same scenario
/// without a plant, and differs from the τ of a scenario whose model is
/// that plant; the closed loop's reference model is the model, its plant the
/// plant. Catches any of the three laws or the reference model built from
/// the plant (a change of the trace alone would not tell which was used).
#[test]
fn the_laws_and_the_reference_model_are_built_from_the_model_not_the_plant() {
    use asv_fixed_time::control::{Desired, Measurement, PackedState};
    use asv_fixed_time::scenario::{PlantSpec, Preset};
    use nalgebra::Vector3;
    let plant_spec = PlantSpec {
        inertia_scale: 1.5,
        damping_scale: 0.6,
        ..PlantSpec::default()
    };
    for preset in [Preset::IsmcCase1, Preset::FtdoIsmc, Preset::FtuoIsmc] {
        let nominal = Scenario::of(preset);
        let with_plant = Scenario {
            plant: Some(plant_spec),
            ..nominal.clone()
        };
        let built = with_plant.build().unwrap();
        assert_ne!(built.plant, built.model, "{preset}: the plant must differ");
        let plant_as_model = Scenario {
            vessel: *built.plant.params(),
            ..nominal.clone()
        };
        let tau_of = |sc: &Scenario, b: &asv_fixed_time::scenario::ScenarioParts| {
            let y = Measurement {
                eta: Vector3::new(1.3, 1.8, 0.9),
                nu: Vector3::new(0.2, -0.1, 0.05),
            };
            let yd = Desired::of_model(
                &b.model,
                Vector3::new(1.0, 2.0, 0.7),
                Vector3::new(0.1, 0.0, 0.02),
                asv_fixed_time::reference::ReferenceThrust::thrust(&sc.reference, 0.3),
            );
            let mut slots = [0.01, -0.02, 0.005, 0.1, 0.05, -0.02, 0.3, -0.2, 0.1];
            if preset == Preset::IsmcCase1 {
                slots[3..].fill(0.0);
            }
            let xc = PackedState::from_array(&slots);
            b.controller.output_packed(0.3, &xc, &y, &yd)
        };
        let got = tau_of(&with_plant, &built);
        let from_model = tau_of(&nominal, &nominal.build().unwrap());
        let from_plant = tau_of(&plant_as_model, &plant_as_model.build().unwrap());
        assert_eq!(got, from_model, "{preset}: the law is not the model's");
        assert!(
            (got - from_plant).amax() > 1e-6,
            "{preset}: the plant's law gives the same τ"
        );
        let closed_loop = built.closed_loop();
        assert_eq!(
            *closed_loop.reference_model, built.model,
            "{preset}: reference model"
        );
        assert_eq!(*closed_loop.plant, built.plant, "{preset}: plant");
    }
}

/// `[plant.set]` takes every vessel field by its serde name (an independent
/// list) and sets that field of the plant alone, leaving the model nominal.
#[test]
fn each_plant_set_key_sets_its_own_field_of_the_plant_only() {
    let base = preset_file("ftuo-ismc");
    let nominal = Scenario::preset("ftuo-ismc").unwrap().vessel;
    let serde = serde_json::to_value(nominal).unwrap();
    for (name, value) in serde.as_object().unwrap() {
        // Apart from every nominal value, near enough to keep M > 0.
        let set_to = value.as_f64().unwrap() * 1.1 + 0.01;
        // M of (10) is symmetric only with y_r_dot = n_v_dot: those two are
        // set together.
        let partner = match name.as_str() {
            "y_r_dot" => Some("n_v_dot"),
            "n_v_dot" => Some("y_r_dot"),
            _ => None,
        };
        let mut table = format!("{name} = {set_to}\n");
        if let Some(p) = partner {
            table += &format!("{p} = {set_to}\n");
        }
        let sc = Scenario::from_toml(&format!("{base}\n[plant.set]\n{table}"))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let built = sc.build().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(*built.model.params(), nominal, "{name} moved the model");
        let plant = serde_json::to_value(*built.plant.params()).unwrap();
        for (key, v) in plant.as_object().unwrap() {
            let set_here = key == name || Some(key.as_str()) == partner;
            let expected = if set_here {
                set_to
            } else {
                serde[key].as_f64().unwrap()
            };
            assert_eq!(v.as_f64(), Some(expected), "[plant.set] {name} moved {key}");
        }
        // It writes back the way it was read.
        let again = Scenario::from_toml(&toml::to_string(&sc).unwrap()).unwrap();
        assert_eq!(again, sc, "{name} did not round-trip");
    }
    // An unknown key is named with its own line, not the table's, and the
    // names it could have been.
    let text = format!("{base}\n[plant.set]\nx_g = 0.05\nmass = 30.0\n");
    let line = text.lines().position(|l| l.starts_with("mass")).unwrap() + 1;
    let err = Scenario::from_toml(&text).unwrap_err().to_string();
    assert!(err.contains("`mass`") && err.contains("x_abs_u_u"), "{err}");
    assert!(err.contains(&format!("line {line}")), "{err}");
}
