//! A scenario's law and its observer as one `LawSpec`: the file's `law`
//! and its `[observer]`/`[uniform_observer]` tables go together or are
//! refused naming the table and its line, and the observer accessors reach
//! the gains the built law runs.

use asv_fixed_time::scenario::{Scenario, ScenarioError};

use crate::scenario::preset_file;

#[test]
fn each_law_takes_exactly_its_own_observer_table() {
    use asv_fixed_time::scenario::TableProblem;
    // A file of each law with each set of tables: the five laws × {none,
    // [observer], [uniform_observer], both}. The expected outcome is written
    // out here from Section 4's laws (ISMC has no observer; the paper's
    // FTDO/FTUO take (29)/(37)'s gains; the -uniform laws the uniform
    // observer's), not derived from the code's rule.
    let observer = "\n[observer]\nlambda_1 = [6.0, 6.0, 6.0]\nlambda_2 = [6.0, 6.0, 6.0]\nbeta = [9.0, 9.0, 9.0]\ngamma = [1.5, 1.5, 1.5]\n";
    let uniform = "\n[uniform_observer]\nk_1 = [6.0, 6.0, 6.0]\nk_2 = [18.0, 12.0, 6.0]\nmu_1 = [1.0, 1.0, 1.0]\nmu_2 = [1.0, 1.0, 1.0]\n";
    let bare: String = preset_file("ismc-case1");
    use TableProblem::{Missing, Unused};
    /// Parsed, or refused naming the table and what is wrong with it.
    type Outcome = Result<(), (&'static str, TableProblem)>;
    #[rustfmt::skip]
    let expected: [(&str, [Outcome; 4]); 5] = [
        //  law                  none                            [observer]                      [uniform_observer]                    both
        ("ismc",              [Ok(()),                         Err(("observer", Unused)),       Err(("uniform_observer", Unused)),   Err(("observer", Unused))]),
        ("ftdo-ismc",         [Err(("observer", Missing)),     Ok(()),                          Err(("uniform_observer", Unused)),   Err(("uniform_observer", Unused))]),
        ("ftuo-ismc",         [Err(("observer", Missing)),     Ok(()),                          Err(("uniform_observer", Unused)),   Err(("uniform_observer", Unused))]),
        ("ftdo-ismc-uniform", [Err(("uniform_observer", Missing)), Err(("observer", Unused)),   Ok(()),                              Err(("observer", Unused))]),
        ("ftuo-ismc-uniform", [Err(("uniform_observer", Missing)), Err(("observer", Unused)),   Ok(()),                              Err(("observer", Unused))]),
    ];
    for (law, outcomes) in expected {
        let with_law = bare.replacen("law = \"ismc\"", &format!("law = \"{law}\""), 1);
        assert!(
            with_law.contains(&format!("\nlaw = \"{law}\"")),
            "law line not found"
        );
        for (k, want) in outcomes.into_iter().enumerate() {
            let both = format!("{observer}{uniform}");
            let tables = ["", observer, uniform, both.as_str()][k];
            let text = format!("{with_law}{tables}");
            let got = Scenario::from_toml(&text);
            match (want, got) {
                (Ok(()), Ok(sc)) => {
                    assert_eq!(sc.law.name(), law);
                    // And it writes the same table back.
                    assert_eq!(Scenario::from_toml(&sc.to_toml()).unwrap(), sc);
                }
                (Err((table, problem)), Err(ScenarioError::LawTable { error, line })) => {
                    assert_eq!(
                        (error.table, error.problem),
                        (table, problem),
                        "{law} with tables {k}"
                    );
                    assert_eq!(error.law.name(), law);
                    // The line is the table's when it is there, else the law's.
                    let at = line.expect("a line") - 1;
                    let held = text.lines().nth(at).unwrap();
                    match problem {
                        Unused => assert_eq!(held, format!("[{table}]"), "{law} {k}"),
                        _ => assert!(held.starts_with("law ="), "{law} {k}: {held}"),
                    }
                }
                (want, got) => panic!("{law} with tables {k}: expected {want:?}, got {got:?}"),
            }
        }
    }
}

#[test]
fn the_observer_accessors_reach_the_gains_the_law_is_built_with() {
    use asv_fixed_time::control::ObserverLaw;
    use asv_fixed_time::scenario::LawSpec;
    // The paper's observer: its gains changed through paper_observer_mut
    // are the ones the built law runs (β is the observer's switching gain).
    let mut sc = Scenario::preset("ftdo-ismc").unwrap();
    assert!(sc.law.uniform_observer_mut().is_none());
    sc.law.paper_observer_mut().unwrap().beta = [7.5, 5.5, 2.5];
    let built = sc.build().unwrap();
    assert_eq!(
        built.controller.observer().unwrap().law().switching_gain(),
        [7.5, 5.5, 2.5]
    );
    assert_eq!(sc.law.paper_observer().unwrap().beta, [7.5, 5.5, 2.5]);
    // The uniform one, through uniform_observer_mut and observer_mut.
    let mut sc = Scenario::preset("ftuo-ismc-uniform").unwrap();
    assert!(sc.law.paper_observer_mut().is_none());
    sc.law.uniform_observer_mut().unwrap().k_2 = [20.0, 14.0, 8.0];
    match sc.law.observer_mut() {
        Some(ObserverLaw::Uniform(g)) => g.mu_1 = [1.5; 3],
        other => panic!("the uniform law's observer is {other:?}"),
    }
    let built = sc.build().unwrap();
    // The switching gain k₂μ₁²/2 of both changes: [20, 14, 8] · 2.25 / 2.
    assert_eq!(
        built.controller.observer().unwrap().law().switching_gain(),
        [22.5, 15.75, 9.0]
    );
    // The ISMC has none to change.
    let mut ismc = Scenario::preset("ismc-case1").unwrap();
    assert_eq!(ismc.law, LawSpec::Ismc);
    assert!(ismc.law.observer_mut().is_none() && ismc.law.paper_observer_mut().is_none());
}
