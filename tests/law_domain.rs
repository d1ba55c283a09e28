//! Every law over its whole valid domain (the embedding API): random valid
//! gains, states and elapsed times give a finite τ or an error that names a
//! real field; the fused evaluation equals output-then-derivative; every
//! form and terms variant agrees; an invalid gain names its field.

use asv_fixed_time::control::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::*;

/// Random valid gains of every law (unequal per group and axis).
fn any_law() -> impl Strategy<
    Value = (
        usize,
        FixedTimeGains,
        ReachingGains,
        ObserverGains,
        UniformObserverGains,
    ),
> {
    let g = || 0.5_f64..10.0;
    let a3 = || proptest::array::uniform3(0.5_f64..10.0);
    (
        0usize..5,
        (0.05_f64..0.95, g(), g(), g(), g(), g(), g()),
        (g(), g(), 0.05_f64..0.95, 1.05_f64..3.0),
        (a3(), a3(), a3(), proptest::array::uniform3(0.2_f64..2.0)),
        (
            a3(),
            a3(),
            proptest::array::uniform3(0.5_f64..3.0),
            proptest::array::uniform3(0.5_f64..3.0),
        ),
    )
        .prop_map(
            |(
                kind,
                (rho, k1, k1p, k1pp, k2, k2p, k2pp),
                (xi_1, xi_2, alpha, beta),
                (l1, l2, b, gamma),
                (uk1, uk2, m1, m2),
            )| {
                (
                    kind,
                    FixedTimeGains {
                        rho,
                        k1,
                        k1_prime: k1p,
                        k1_double_prime: k1pp,
                        k2,
                        k2_prime: k2p,
                        k2_double_prime: k2pp,
                    },
                    ReachingGains {
                        xi_1,
                        xi_2,
                        alpha,
                        beta,
                    },
                    ObserverGains {
                        lambda_1: l1,
                        lambda_2: l2,
                        beta: b,
                        gamma,
                    },
                    UniformObserverGains {
                        k_1: uk1,
                        k_2: uk2,
                        mu_1: m1,
                        mu_2: m2,
                    },
                )
            },
        )
}

fn build_law(
    kind: usize,
    ft: FixedTimeGains,
    rg: ReachingGains,
    og: ObserverGains,
    ug: UniformObserverGains,
) -> Box<dyn SimulatedController> {
    let vessel = Vessel::cybership2();
    let (ft, rg) = (
        FixedTimeLaw::new(ft).unwrap(),
        ReachingLaw::new(rg).unwrap(),
    );
    let inertia = InertiaModel::of(&vessel);
    match kind {
        0 => Box::new(Ismc::new(vessel, ft, rg)),
        1 => Box::new(FtdoIsmc::new(
            Ismc::new(vessel, ft, rg),
            Ftdo::new(og).unwrap(),
        )),
        2 => Box::new(FtuoIsmc::new(ft, rg, Ftuo::new(inertia, og).unwrap())),
        3 => Box::new(FtdoIsmc::new(
            Ismc::new(vessel, ft, rg),
            Ftdo::with_law(ObserverLaw::Uniform(ug)).unwrap(),
        )),
        _ => Box::new(FtuoIsmc::new(
            ft,
            rg,
            Ftuo::with_law(inertia, ObserverLaw::Uniform(ug)).unwrap(),
        )),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// No panic from the embedding API over the whole valid domain: every
    /// law with random valid gains, states and elapsed time gives, at each of
    /// three samples, a finite τ or an error naming the controller state (or
    /// τ) whose value really is not finite (a law that always errors, or
    /// errs on a finite value, fails here) that the sample's integration drove
    /// out of range (with ϱ near 0 the
    /// exponents of (3) reach 1/ϱ and u_n overflows at large errors: a found
    /// limit, not a bug); after such an error the state is unchanged.
    #[test]
    fn every_law_with_valid_gains_gives_a_finite_thrust_or_names_its_state(
        (kind, ft, rg, og, ug) in any_law(),
        eta in proptest::array::uniform3(-20.0_f64..20.0),
        nu in proptest::array::uniform3(-2.0_f64..2.0),
        eta_d in proptest::array::uniform3(-20.0_f64..20.0),
        nu_d in proptest::array::uniform3(-2.0_f64..2.0),
        dt in 1e-4_f64..0.1,
    ) {
        let law = build_law(kind, ft, rg, og, ug);
        let name = law.name();
        let mut c = SampledController::new(law.as_ref(), 1e-3).unwrap();
        let y = Measurement { eta: eta.into(), nu: nu.into() };
        let yd = Desired::of_model(&Vessel::cybership2(), eta_d.into(), nu_d.into(), Vector3::new(5.0, 2.0, 1.0));
        for _ in 0..3 {
            let before = c.state().copied();
            match c.step(dt, &y, &yd) {
                Ok(tau) => prop_assert!(tau.iter().all(|v| v.is_finite()), "{name}: {tau}"),
                Err(e) => {
                    prop_assert!(["z", "observer", "estimate", "tau"].contains(&e.field.name), "{name}: {e}");
                    // Only a value that really left the finite range: the
                    // error carries it, and for τ the law's own output map at
                    // the state before the step (evaluated here, outside the
                    // sampled controller) is not finite either.
                    prop_assert!(!e.value.is_finite(), "{name}: {e} names a finite value");
                    if e.field.name == "tau" {
                        let x = before.unwrap_or_else(|| law.initial_packed(&y, &yd));
                        let raw = law.output_packed(c.time(), &x, &y, &yd);
                        prop_assert!(!raw[e.field.index.unwrap_or(0)].is_finite(), "{name}: {e} but the law gives {raw}");
                    }
                    prop_assert_eq!(c.state().copied(), before);
                }
            }
        }
    }

    /// In the range of Section 5 (ϱ ∈ [0.3, 0.7], errors of a few metres,
    /// the paper's observer gains scaled by up to 2) every law gives a finite
    /// τ at every one of three samples, always.
    #[test]
    fn every_law_near_section_5_gives_a_finite_thrust(
        kind in 0usize..5,
        rho in 0.3_f64..0.7,
        k in 1.0_f64..10.0,
        xi in 1.0_f64..6.0,
        scale in 0.5_f64..2.0,
        eta_e in proptest::array::uniform3(-3.0_f64..3.0),
        nu in proptest::array::uniform3(-1.0_f64..1.0),
        dt in 1e-4_f64..0.1,
    ) {
        let mut og = ObserverGains::section_5_2();
        og.lambda_1 = og.lambda_1.map(|v| v * scale);
        og.beta = og.beta.map(|v| v * scale);
        let ug = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
        let rg = ReachingGains { xi_1: xi, xi_2: xi, alpha: 0.5, beta: 2.0 };
        let law = build_law(kind, FixedTimeGains::uniform(rho, k), rg, og, ug);
        let name = law.name();
        let mut c = SampledController::new(law.as_ref(), 1e-3).unwrap();
        let eta_d = Vector3::new(1.0, 2.0, 0.7);
        let y = Measurement { eta: eta_d + Vector3::from(eta_e), nu: nu.into() };
        let yd = Desired::of_model(&Vessel::cybership2(), eta_d, Vector3::zeros(), Vector3::new(5.0, 2.0, 1.0));
        for _ in 0..3 {
            let tau = c.step(dt, &y, &yd);
            prop_assert!(matches!(tau, Ok(t) if t.iter().all(|v| v.is_finite())), "{name}: {tau:?}");
        }
    }

    /// The simulator's fused evaluation of each law equals its plain output
    /// map then state derivative, bit for bit, with an actuator between them:
    /// catches a fused path that feeds the observer the unlimited command,
    /// drops d̂ or Φ̂ from the bracket, or returns a stale u_n as ż.
    #[test]
    fn fused_evaluation_equals_output_then_derivative(
        (kind, ft, rg, og, ug) in any_law(),
        eta in proptest::array::uniform3(-20.0_f64..20.0),
        nu in proptest::array::uniform3(-2.0_f64..2.0),
        eta_d in proptest::array::uniform3(-20.0_f64..20.0),
        nu_d in proptest::array::uniform3(-2.0_f64..2.0),
        xc in proptest::array::uniform9(-5.0_f64..5.0),
        limit in 0.1_f64..50.0,
        t in 0.0_f64..50.0,
    ) {
        let law = build_law(kind, ft, rg, og, ug);
        let y = Measurement { eta: eta.into(), nu: nu.into() };
        let yd = Desired::of_model(&Vessel::cybership2(), eta_d.into(), nu_d.into(), Vector3::new(5.0, 2.0, 1.0));
        // The packed state of the ISMC is z alone: compare what it uses.
        let xc = if kind == 0 { zero_after_z(xc) } else { PackedState::from_array(&xc) };
        let clamp = |v: Vector3<f64>| v.map(|x| x.clamp(-limit, limit));
        let plain_tau = clamp(law.output_packed(t, &xc, &y, &yd));
        let plain_dx = law.derivative_packed(t, &xc, &y, &yd, &plain_tau);
        let (tau, dx) = law.evaluate_packed(t, &xc, &y, &yd, &mut |v| clamp(v));
        prop_assert_eq!(tau, plain_tau, "{}", law.name());
        prop_assert_eq!(dx, plain_dx, "{}", law.name());
    }

    /// The fused evaluation of the forms the paper's runs do not use (the
    /// printed (2) and (39), the finite-time and exponential Lemma 1 terms)
    /// equals output then derivative too, and the Lemma 1 gradient of each
    /// kept-terms variant equals the dual-number derivative of its scalar law:
    /// catches a variant that zeroes a gain in the law but not in its gradient.
    #[test]
    fn every_form_and_terms_variant_is_consistent(
        (_, ft, rg, og, _) in any_law(),
        which in 0usize..3,
        printed_lemma1 in any::<bool>(),
        eta in proptest::array::uniform3(-5.0_f64..5.0),
        nu in proptest::array::uniform3(-2.0_f64..2.0),
        xc in proptest::array::uniform9(-5.0_f64..5.0),
        x1 in away_from_zero(),
        x2 in away_from_zero(),
    ) {
        let terms = [Lemma1Terms::FixedTime, Lemma1Terms::FiniteTime, Lemma1Terms::Exponential][which];
        let form = if printed_lemma1 { Lemma1Form::Printed } else { Lemma1Form::Corrected };
        let lemma1 = FixedTimeLaw::new(ft).unwrap().with_form(form).with_terms(terms);
        let vessel = Vessel::cybership2();
        let reaching = ReachingLaw::new(rg).unwrap();
        let laws: Vec<Box<dyn SimulatedController>> = vec![
            Box::new(Ismc::new(vessel, lemma1, reaching)),
            Box::new(FtuoIsmc::new(lemma1, reaching, Ftuo::new(InertiaModel::of(&vessel), og).unwrap()).with_form(Law39Form::Printed)),
        ];
        let y = Measurement { eta: eta.into(), nu: nu.into() };
        let yd = Desired::of_model(&vessel, Vector3::new(1.0, 2.0, 0.7), Vector3::new(0.3, 0.0, 0.1), Vector3::new(5.0, 2.0, 1.0));
        for (k, law) in laws.iter().enumerate() {
            let xc = if k == 0 { zero_after_z(xc) } else { PackedState::from_array(&xc) };
            let plain_tau = law.output_packed(0.0, &xc, &y, &yd);
            let plain_dx = law.derivative_packed(0.0, &xc, &y, &yd, &plain_tau);
            let (tau, dx) = law.evaluate_packed(0.0, &xc, &y, &yd, &mut |v| v);
            prop_assert_eq!(tau, plain_tau);
            prop_assert_eq!(dx, plain_dx);
        }
        let (g1, g2) = lemma1.scalar_gradient(x1, x2);
        let d1 = lemma1.scalar(num_dual::Dual64::new(x1, 1.0), num_dual::Dual64::from_re(x2)).eps;
        let d2 = lemma1.scalar(num_dual::Dual64::from_re(x1), num_dual::Dual64::new(x2, 1.0)).eps;
        prop_assert!((g1 - d1).abs() <= 1e-9 * d1.abs().max(1.0), "{terms:?} {form:?}: d/dx1 {g1} vs {d1}");
        prop_assert!((g2 - d2).abs() <= 1e-9 * d2.abs().max(1.0), "{terms:?} {form:?}: d/dx2 {g2} vs {d2}");
    }

    /// Invalid gains are refused with the field named: one random field of a
    /// valid set made non-positive or non-finite.
    #[test]
    fn an_invalid_gain_names_its_field(which in 0usize..6, axis in 0usize..3, bad in prop_oneof![Just(0.0), Just(-1.0), Just(f64::NAN), Just(f64::INFINITY)]) {
        let mut og = ObserverGains::section_5_2();
        let mut ug = UniformObserverGains::matching(&og).unwrap();
        let (err, expected) = match which {
            0 => { og.lambda_1[axis] = bad; (Ftdo::new(og).unwrap_err(), "lambda_1") }
            1 => { og.beta[axis] = bad; (Ftdo::new(og).unwrap_err(), "beta") }
            2 => { ug.k_1[axis] = bad; (Ftdo::with_law(ObserverLaw::Uniform(ug)).unwrap_err(), "k_1") }
            3 => { ug.mu_2[axis] = bad; (Ftdo::with_law(ObserverLaw::Uniform(ug)).unwrap_err(), "mu_2") }
            4 => {
                let mut m = Vessel::cybership2().mass_matrix();
                m[(axis, axis)] = bad;
                let e = InertiaModel::new(m).unwrap_err();
                prop_assert!(e.field.name == "mass", "{e}");
                return Ok(());
            }
            _ => {
                let g = FixedTimeGains { k1: bad, ..FixedTimeGains::uniform(0.5, 5.0) };
                prop_assert_eq!(FixedTimeLaw::new(g).unwrap_err().field, "k1");
                return Ok(());
            }
        };
        prop_assert_eq!(err.field.name, expected);
        prop_assert_eq!(err.field.index, Some(axis));
    }
}

/// The packed state of nine numbers with everything after z zero: what the
/// ISMC, whose state is z of (22) alone, reads and writes of it.
fn zero_after_z(slots: [f64; 9]) -> PackedState {
    let mut slots = slots;
    slots[3..].fill(0.0);
    PackedState::from_array(&slots)
}
