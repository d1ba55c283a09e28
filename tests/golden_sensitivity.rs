//! The golden tolerances' two sides (tests/golden.rs says how they decide):
//! each lies above what a one-ulp change of one input makes, and below what
//! a 1 % change of every gain group makes against the committed files.

use std::collections::BTreeMap;

use asv_fixed_time::control::ObserverLaw;
use asv_fixed_time::scenario::{DisturbanceSpec, Scenario};

use crate::common::golden_rows;
use crate::golden::{
    committed_snapshot, differences, exceeded, golden_runs, magnitude, rows_of, run, snapshot,
    tolerances, GROUPS,
};

/// The scenario with one input moved by one ulp (`up`: next float up, else down).
fn last_bit(name: &str, input: &str, up: bool) -> Scenario {
    let mut sc = Scenario::preset(name).unwrap();
    let nudge = |x: &mut f64| *x = if up { x.next_up() } else { x.next_down() };
    match input {
        "x(0)" => nudge(&mut sc.initial.eta[0]),
        "phi(0)" => nudge(&mut sc.initial.eta[2]),
        "x_d(0)" => nudge(&mut sc.initial.eta_d[0]),
        "tau_d surge" => nudge(&mut sc.reference.surge),
        "m" => nudge(&mut sc.vessel.m),
        _ => unreachable!(),
    }
    sc
}

#[test]
fn golden_tolerances_are_measured() {
    // The method of golden/tolerances.toml, as a test: one input moved by one
    // ulp stands for what a different libm's sin/cos/powf does. Prints the
    // table of largest differences per group; every deciding tolerance must be
    // at least 3× the largest (no false alarm across platforms), at most 10×
    // (not looser than the noise requires) and below the group's own magnitude
    // (else it could never fail).
    let tolerances = tolerances();
    let inputs = ["x(0)", "phi(0)", "x_d(0)", "tau_d surge", "m"];
    let mut failures = Vec::new();
    println!("last-bit differences [state, surface, thrust, mean thrust, estimate], max over {inputs:?} up and down:");
    for name in golden_runs() {
        let reference = rows_of(&run(&Scenario::preset(name).unwrap()));
        let mut worst: BTreeMap<&str, f64> = GROUPS.iter().map(|g| (*g, 0.0)).collect();
        for input in inputs {
            for up in [true, false] {
                let trace = run(&last_bit(name, input, up));
                let perturbed = rows_of(&trace);
                // A last-bit change shows nothing in `cargo insta review`.
                let committed = committed_snapshot(name).expect("committed snapshot");
                let golden = golden_rows(name);
                let estimate = trace.estimate_kind.is_some();
                let text = snapshot(
                    &perturbed,
                    estimate,
                    Some((&committed, &golden)),
                    &tolerances[name],
                );
                if text != committed {
                    failures.push(format!(
                        "{name}: {input} one ulp {} rewrites the snapshot",
                        if up { "up" } else { "down" }
                    ));
                }
                for (g, (d, _)) in differences(&perturbed, &reference) {
                    let w = worst.get_mut(g).unwrap();
                    *w = w.max(d);
                }
            }
        }
        println!(
            "  {name:15} [{:.1e}, {:.1e}, {:.1e}, {:.1e}, {:.1e}] (magnitudes [{:.1e}, {:.1e}, {:.1e}, {:.1e}, {:.1e}])",
            worst["state"], worst["surface"], worst["thrust"], worst["thrust_mean"], worst["estimate"],
            magnitude(&reference, "state"), magnitude(&reference, "surface"),
            magnitude(&reference, "thrust"), magnitude(&reference, "thrust_mean"), magnitude(&reference, "estimate")
        );
        let tol = &tolerances[name];
        for g in GROUPS {
            let size = magnitude(&reference, g);
            let Some(allowed) = tol.of(g) else { continue };
            if allowed < 3.0 * worst[g] {
                failures.push(format!(
                    "{name}: {g} tolerance {allowed:e} < 3 × last-bit difference {:e}",
                    worst[g]
                ));
            }
            if allowed >= size {
                failures.push(format!(
                    "{name}: {g} tolerance {allowed:e} ≥ the group's magnitude {size:e}: it cannot fail"
                ));
            }
            // Not looser than the noise requires: at most 10× the last-bit
            // difference (or 1e-12 of the magnitude where that is at rounding level).
            let cap = 10.0 * worst[g].max(1e-12 * size);
            if allowed > cap {
                failures.push(format!(
                    "{name}: {g} tolerance {allowed:e} > 10 × its noise ({cap:e}): too loose to guard"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The run with one gain group scaled by 1.01, or `None` where the run has no
/// such group.
fn one_percent(name: &str, group: &str) -> Option<Scenario> {
    let mut sc = Scenario::preset(name).unwrap();
    let f = 1.01;
    match group {
        "k" => {
            let k = &mut sc.fixed_time;
            for g in [
                &mut k.k1,
                &mut k.k1_prime,
                &mut k.k1_double_prime,
                &mut k.k2,
                &mut k.k2_prime,
                &mut k.k2_double_prime,
            ] {
                *g *= f;
            }
        }
        "xi" => {
            sc.reaching.xi_1 *= f;
            sc.reaching.xi_2 *= f;
        }
        // The paper's observer's λ and β; for the uniform observer their
        // counterparts, the correction gain k₁ and the rate gain k₂, and μ.
        "lambda" => match sc.law.observer_mut()? {
            ObserverLaw::Paper(o) => {
                o.lambda_1 = o.lambda_1.map(|v| v * f);
                o.lambda_2 = o.lambda_2.map(|v| v * f);
            }
            ObserverLaw::Uniform(u) => u.k_1 = u.k_1.map(|v| v * f),
        },
        "beta" => match sc.law.observer_mut()? {
            ObserverLaw::Paper(o) => o.beta = o.beta.map(|v| v * f),
            ObserverLaw::Uniform(u) => u.k_2 = u.k_2.map(|v| v * f),
        },
        "mu" => {
            let u = sc.law.uniform_observer_mut()?;
            u.mu_1 = u.mu_1.map(|v| v * f);
            u.mu_2 = u.mu_2.map(|v| v * f);
        }
        "disturbance" => match &mut sc.disturbance {
            DisturbanceSpec::Sinusoidal { amplitude, .. } => *amplitude = amplitude.map(|v| v * f),
            DisturbanceSpec::None => return None,
        },
        _ => unreachable!(),
    }
    Some(sc)
}

#[test]
fn a_one_percent_change_of_every_gain_group_is_caught() {
    // Against the committed golden files (not a fresh run): each applicable
    // gain group × 1.01 must exceed a deciding tolerance, except where
    // golden/tolerances.toml names the run blind to it, with why — and then
    // the blindness is asserted too, so the file stays true.
    let tolerances = tolerances();
    let mut table = Vec::new();
    let mut failures = Vec::new();
    for name in golden_runs() {
        let golden = golden_rows(name);
        let tol = &tolerances[name];
        for group in ["k", "xi", "lambda", "beta", "mu", "disturbance"] {
            let Some(sc) = one_percent(name, group) else {
                continue;
            };
            let trace = run(&sc);
            let rows = rows_of(&trace);
            let diff = differences(&rows, &golden);
            let caught = exceeded(tol, &diff);
            // What `cargo insta review` would show: the snapshot's lines it
            // rewrites (a change the comparison catches must show there too).
            let committed = committed_snapshot(name).expect("committed snapshot");
            let estimate = trace.estimate_kind.is_some();
            let fresh = snapshot(&rows, estimate, Some((&committed, &golden)), tol);
            let moved = fresh
                .lines()
                .zip(committed.lines())
                .filter(|(a, b)| a != b)
                .count();
            if !caught.is_empty() && moved == 0 {
                failures.push(format!(
                    "{name}: {group} × 1.01 is caught but rewrites no snapshot line"
                ));
            }
            table.push(format!(
                "  {name:15} {group:12} state {:.1e}  surface {:.1e}  thrust {:.1e}  mean thrust {:.1e}  estimate {:.1e}: {}, {moved} snapshot lines move",
                diff["state"].0,
                diff["surface"].0,
                diff["thrust"].0,
                diff["thrust_mean"].0,
                diff["estimate"].0,
                if caught.is_empty() { "not caught" } else { "caught" }
            ));
            match tol.blind_to.get(group) {
                None if caught.is_empty() => failures.push(format!(
                    "{name}: {group} × 1.01 passes the golden comparison: {diff:?}"
                )),
                Some(why) if !caught.is_empty() => failures.push(format!(
                    "{name}: said to be blind to {group} ({why}), but caught: {caught:?}"
                )),
                _ => {}
            }
        }
    }
    println!(
        "1 % gain changes against the golden files:\n{}",
        table.join("\n")
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
