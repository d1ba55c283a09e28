//! Section 4 laws: Jacobians against dual numbers, parameter validation,
//! warnings, the uniform observer's condition and the inertia model's domain.
//! The sampled use: tests/sampled.rs; the whole valid domain: tests/law_domain.rs.

use asv_fixed_time::control::*;
use asv_fixed_time::geometry::{earth_velocity, rotation};
use asv_fixed_time::vessel::Vessel;
use nalgebra::{Matrix3x6, SVector, Vector3};
use num_dual::{jacobian, DualSVec64};
use proptest::prelude::*;

use crate::common::*;

type D6 = DualSVec64<6>;

/// A point where every |·|, sign and fractional power is differentiable:
/// ν, η_e, σ_e and s = σ_e + z all have components away from zero.
#[derive(Debug, Clone)]
struct LawPoint {
    y: Measurement,
    yd: Desired,
    z: Vector3<f64>,
    estimate: Vector3<f64>,
}

fn law_point() -> impl Strategy<Value = LawPoint> {
    (
        vector(3.0),
        angle(),
        velocity(),
        vector(3.0),
        angle(),
        velocity(),
        vector(1.0),
        vector(8.0),
        vector(5.0),
        (away_from_zero(), away_from_zero(), away_from_zero()),
    )
        .prop_map(|(p, phi, nu, pd, phid, nud, z, thrust, estimate, eta_e)| {
            let eta_d = Vector3::new(pd[0], pd[1], phid);
            let eta = eta_d + Vector3::new(eta_e.0, eta_e.1, eta_e.2);
            let _ = p;
            LawPoint {
                y: Measurement {
                    eta: Vector3::new(eta[0], eta[1], eta[2]),
                    nu: rotation(eta[2]).transpose() * earth_velocity(phi, &nu),
                },
                yd: Desired::of_model(&Vessel::cybership2(), eta_d, nud, thrust),
                z,
                estimate,
            }
        })
        .prop_filter("σ_e and s away from zero, ν away from zero", |p| {
            let e = TrackingErrors::new(&p.y, &p.yd);
            let s = e.sigma_e + p.z;
            e.sigma_e
                .iter()
                .chain(s.iter())
                .chain(p.y.nu.iter())
                .all(|v| v.abs() > 0.05)
        })
}

/// ∂τ/∂(η_e, σ_e) by dual numbers: x = (η_e, σ_e) ↦ η = η_d + η_e, ν = R(φ)ᵀ(σ_d + σ_e).
fn auto_jacobian(
    p: &LawPoint,
    law: impl Fn(&Measurement<D6>, &Desired<D6>, &Vector3<D6>, &Vector3<D6>) -> Vector3<D6>,
) -> Matrix3x6<f64> {
    let e = TrackingErrors::new(&p.y, &p.yd);
    let x = SVector::<f64, 6>::from_iterator(e.eta_e.iter().chain(e.sigma_e.iter()).copied());
    let c = |v: &Vector3<f64>| v.map(D6::from_re);
    let (_, jac) = jacobian(
        |x: SVector<D6, 6>| {
            let eta_e = x.fixed_rows::<3>(0).into_owned();
            let sigma_e = x.fixed_rows::<3>(3).into_owned();
            let yd = Desired::from_parts(
                c(&p.yd.eta()),
                c(&p.yd.nu()),
                c(&p.yd.thrust()),
                c(&p.yd.theta()),
            );
            let eta = yd.eta() + eta_e;
            let sigma = rotation(yd.eta()[2]) * yd.nu() + sigma_e;
            let y = Measurement {
                eta,
                nu: rotation(eta[2]).transpose() * sigma,
            };
            law(&y, &yd, &c(&p.z), &c(&p.estimate))
        },
        &x,
    );
    jac
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn lemma1_jacobian_matches_dual_numbers(rho in 0.05_f64..0.95, eta_e in velocity(), sigma_e in velocity()) {
        let law = fixed_time(rho);
        let (d_eta, d_sigma) = law.jacobian(&eta_e, &sigma_e);
        let x = SVector::<f64, 6>::from_iterator(eta_e.iter().chain(sigma_e.iter()).copied());
        let (_, auto) = jacobian(|x: SVector<D6, 6>| law.output(&x.fixed_rows::<3>(0).into_owned(), &x.fixed_rows::<3>(3).into_owned()), &x);
        let mut explicit = Matrix3x6::zeros();
        explicit.fixed_view_mut::<3, 3>(0, 0).copy_from(&d_eta);
        explicit.fixed_view_mut::<3, 3>(0, 3).copy_from(&d_sigma);
        assert_matrix_close("∂u_n/∂(η_e,σ_e)", &explicit, &auto, AD_TOLERANCE);
    }

    #[test]
    fn ismc_jacobian_matches_dual_numbers(p in law_point()) {
        let law = Ismc::new(Vessel::cybership2(), fixed_time(0.7), reaching(0.5));
        // Through the law's Controller<T> output map on dual numbers.
        let auto = auto_jacobian(&p, |y, yd, z, _| Controller::<D6>::output(&law, D6::from_re(0.0), z, y, yd));
        assert_matrix_close("∂τ_ISMC/∂(η_e,σ_e)", &law.thrust_jacobian(&p.y, &p.yd, &p.z), &auto, AD_TOLERANCE);
    }

    #[test]
    fn ftdo_ismc_jacobian_matches_dual_numbers(p in law_point()) {
        let law = FtdoIsmc::new(Ismc::new(Vessel::cybership2(), fixed_time(0.7), reaching(0.5)), Ftdo::new(ObserverGains::section_5_2()).unwrap());
        let auto = auto_jacobian(&p, |y, yd, z, d| {
            let xc = ObserverLawState { z: *z, observer: Vector3::zeros(), estimate: *d };
            Controller::<D6>::output(&law, D6::from_re(0.0), &xc, y, yd)
        });
        assert_matrix_close("∂τ_FTDO-ISMC/∂(η_e,σ_e)", &law.thrust_jacobian(&p.y, &p.yd, &p.z, &p.estimate), &auto, AD_TOLERANCE);
    }

    #[test]
    fn ftuo_ismc_jacobian_matches_dual_numbers(p in law_point()) {
        let vessel = Vessel::cybership2();
        let ftuo = Ftuo::new(InertiaModel::of(&vessel), ObserverGains::section_5_3()).unwrap();
        let law = FtuoIsmc::new(fixed_time(0.3), reaching(0.1), ftuo);
        let auto = auto_jacobian(&p, |y, yd, z, phi| {
            let xc = ObserverLawState { z: *z, observer: Vector3::zeros(), estimate: *phi };
            Controller::<D6>::output(&law, D6::from_re(0.0), &xc, y, yd)
        });
        assert_matrix_close("∂τ_FTUO-ISMC/∂(η_e,σ_e)", &law.thrust_jacobian(&p.y, &p.yd, &p.z, &p.estimate), &auto, AD_TOLERANCE);
    }
}

#[test]
fn lemma1_exponents_follow_eq_3() {
    let e = Lemma1Exponents::from_rho(0.7);
    assert!((e.rho1 - 0.7 / 1.3).abs() < 1e-15);
    assert!((e.rho2 - 0.7).abs() < 1e-15);
    assert!((e.rho1_prime - 1.9 / 1.3).abs() < 1e-15);
    assert!((e.rho2_prime - 1.9 / 1.6).abs() < 1e-15);
    // ϱ₁ < 1 < ϱ₁' and ϱ₂ < 1 < ϱ₂' for every ϱ ∈ (0, 1).
    for k in 1..100 {
        let e = Lemma1Exponents::from_rho(k as f64 / 100.0);
        assert!(
            e.rho1 < 1.0 && e.rho1_prime > 1.0 && e.rho2 < 1.0 && e.rho2_prime > 1.0,
            "{e:?}"
        );
    }
}

#[test]
fn invalid_gains_name_their_parameter() {
    let field =
        |r: Result<FixedTimeLaw, asv_fixed_time::error::ParameterError>| r.unwrap_err().field;
    assert_eq!(
        field(FixedTimeLaw::new(FixedTimeGains::uniform(1.0, 5.0))),
        "rho"
    );
    assert_eq!(
        field(FixedTimeLaw::new(FixedTimeGains::uniform(0.0, 5.0))),
        "rho"
    );
    assert_eq!(
        field(FixedTimeLaw::new(FixedTimeGains {
            k2_prime: -1.0,
            ..FixedTimeGains::uniform(0.5, 5.0)
        })),
        "k2_prime"
    );
    assert_eq!(
        field(FixedTimeLaw::new(FixedTimeGains {
            k1: f64::NAN,
            ..FixedTimeGains::uniform(0.5, 5.0)
        })),
        "k1"
    );
    let reach = |g: ReachingGains| ReachingLaw::new(g).unwrap_err().field;
    let ok = ReachingGains {
        xi_1: 3.0,
        xi_2: 3.0,
        alpha: 0.5,
        beta: 2.0,
    };
    assert_eq!(reach(ReachingGains { alpha: 1.0, ..ok }), "alpha");
    assert_eq!(reach(ReachingGains { beta: 1.0, ..ok }), "beta");
    assert_eq!(reach(ReachingGains { xi_1: 0.0, ..ok }), "xi_1");
    assert_eq!(
        reach(ReachingGains {
            xi_2: f64::INFINITY,
            ..ok
        }),
        "xi_2"
    );
    let obs = |g: ObserverGains| Ftdo::new(g).unwrap_err().field;
    let g = ObserverGains::section_5_2();
    assert_eq!(
        obs(ObserverGains {
            lambda_1: [6.0, -1.0, 6.0],
            ..g
        }),
        "lambda_1[1]"
    );
    assert_eq!(
        obs(ObserverGains {
            beta: [9.0, 6.0, 0.0],
            ..g
        }),
        "beta[2]"
    );
    assert_eq!(
        obs(ObserverGains {
            gamma: [f64::NAN, 0.3, 0.8],
            ..g
        }),
        "gamma[0]"
    );
}

#[test]
fn gamma_below_one_is_accepted_with_a_readable_warning() {
    // The paper's own runs use γ = 0.3–0.8 (errata E8).
    let law = FtdoIsmc::new(
        Ismc::new(Vessel::cybership2(), fixed_time(0.7), reaching(0.5)),
        Ftdo::new(ObserverGains::section_5_2()).unwrap(),
    );
    let axes: Vec<usize> = law
        .warnings()
        .iter()
        .map(|w| match w {
            ObserverWarning::GammaNotAboveOne { axis, .. } => *axis,
            other => panic!("a warning of another kind: {other}"),
        })
        .collect();
    assert_eq!(axes, vec![0, 1, 2]);
    assert!(law.warnings()[2].to_string().contains("gamma[2] = 0.8"));
    let fine = Ftdo::new(ObserverGains {
        gamma: [1.5; 3],
        ..ObserverGains::section_5_2()
    })
    .unwrap();
    assert!(fine.core().warnings().is_empty());
}

/// Random uniform-observer gains, unequal per axis and between groups, so a
/// k₁↔k₂ or μ₁↔μ₂ swap changes the numbers.
fn uniform_gains() -> impl Strategy<Value = UniformObserverGains> {
    let g = || proptest::array::uniform3(0.1_f64..10.0);
    (g(), g(), g(), g()).prop_map(|(k_1, k_2, mu_1, mu_2)| UniformObserverGains {
        k_1,
        k_2,
        mu_1,
        mu_2,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The uniform observer's rate is k₂ φ₁′(x) φ₁(x) with φ₁ = ψ/k₁
    /// (docs/uniform_observer.md, record uniform-phi2-chain-rule), φ₁′ taken
    /// by dual numbers from the code's own ψ: catches a wrong coefficient
    /// (2μ₁μ₂, 3/2 μ₂²), a missing term, or swapped gains.
    #[test]
    fn uniform_rate_is_the_chain_rule_of_its_correction(g in uniform_gains(), axis in 0usize..3, mag in -3.0_f64..3.0, negative: bool) {
        let x = if negative { -(10f64.powf(mag)) } else { 10f64.powf(mag) };
        let law = ObserverLaw::Uniform(g);
        let (psi, dpsi) = num_dual::first_derivative(|v| law.correction_axis(axis, v), x);
        let expected = g.k_2[axis] * (dpsi / g.k_1[axis]) * (psi / g.k_1[axis]);
        let rate = law.estimate_rate_axis(axis, x);
        prop_assert!((rate - expected).abs() <= 1e-12 * expected.abs(), "rate {rate} vs k2 phi1' phi1 = {expected}");
        // ψ against its closed form written out here, k₁(μ₁|x|^½ + μ₂|x|^(3/2)) sign x
        // (a second implementation: catches a wrong power or a swapped μ);
        // ψ and the rate are odd, and the sign term's gain is k₂μ₁²/2.
        let closed = g.k_1[axis] * (g.mu_1[axis] * x.abs().sqrt() + g.mu_2[axis] * x.abs().powf(1.5)) * x.signum();
        prop_assert!((law.correction_axis(axis, x) - closed).abs() <= 1e-12 * closed.abs(), "psi {} vs {closed}", law.correction_axis(axis, x));
        prop_assert_eq!(law.correction_axis(axis, -x), -law.correction_axis(axis, x));
        prop_assert_eq!(law.estimate_rate_axis(axis, -x), -rate);
        let tiny = 1e-200;
        prop_assert!((law.estimate_rate_axis(axis, tiny) - law.switching_gain()[axis]).abs() <= 1e-12 * law.switching_gain()[axis]);
        prop_assert_eq!(law.switching_gain()[axis], g.k_2[axis] * g.mu_1[axis] * g.mu_1[axis] / 2.0);
    }
}

#[test]
fn the_uniform_condition_at_its_boundaries() {
    // k₂ > δ = 2L/μ₁² and k₁ > √(k₂ + δ) − √(k₂ − δ): with μ₁ = 3, L = 6.75 (δ = 1.5),
    // k₂ = 2.5 the limit is √4 − √1 = 1 exactly. (μ₁ = 3, not 2: at 2, μ₁² = 2μ₁
    // and a μ₁ + μ₁ mutant would pass, as mutation testing showed.)
    let g = |k_1: f64, k_2: f64| UniformObserverGains {
        k_1: [k_1; 3],
        k_2: [k_2; 3],
        mu_1: [3.0; 3],
        mu_2: [1.0; 3],
    };
    assert_eq!(
        g(1.0 + 1e-12, 2.5).condition(0, 6.75).unwrap(),
        UniformCondition::Holds { k_1_min: 1.0 }
    );
    assert_eq!(
        g(1.0, 2.5).condition(1, 6.75).unwrap(),
        UniformCondition::CorrectionGainTooSmall {
            k_1: 1.0,
            k_1_min: 1.0
        }
    );
    // The switching gain k₂μ₁²/2 = 6.75 equals L: fails however large k₁.
    assert_eq!(
        g(100.0, 1.5).condition(2, 6.75).unwrap(),
        UniformCondition::SwitchingGainTooSmall {
            switching_gain: 6.75,
            rate_bound: 6.75
        }
    );
    // Bad input is a named error, never a verdict.
    assert_eq!(
        g(100.0, 2.5).condition(0, f64::NAN).unwrap_err().field,
        "rate_bound"
    );
    assert_eq!(
        g(100.0, 2.5).condition(0, -1.0).unwrap_err().field,
        "rate_bound"
    );
    assert_eq!(g(100.0, 2.5).condition(3, 1.0).unwrap_err().field, "axis");
    let mut zero_mu = g(100.0, 2.5);
    zero_mu.mu_1[0] = 0.0;
    assert_eq!(zero_mu.condition(0, 1.0).unwrap_err().field, "mu_1[0]");
    // Without a perturbation (L = 0) any positive gains hold.
    assert!(g(1e-6, 1e-6).condition(0, 0.0).unwrap().holds());
    // The matching gains of Section 5.2: k₁ = λ₁, k₂ = 2β, μ = 1.
    let m = UniformObserverGains::matching(&ObserverGains::section_5_2()).unwrap();
    assert_eq!(m.k_1, [6.0; 3]);
    assert_eq!(m.k_2, [18.0, 12.0, 6.0]);
    assert_eq!(m.switching_gain(), ObserverGains::section_5_2().beta);
    let mut unequal = ObserverGains::section_5_2();
    unequal.lambda_2[2] = 5.0;
    assert_eq!(
        UniformObserverGains::matching(&unequal).unwrap_err().field,
        "lambda_2[2]"
    );
    // Validation names the gain.
    let mut bad = m;
    bad.mu_2[1] = 0.0;
    assert_eq!(SlidingObserver::uniform(bad).unwrap_err().field, "mu_2[1]");
}

#[test]
fn an_inertia_model_must_be_symmetric_positive_definite() {
    // M⁻¹ from the Cholesky factor against nalgebra's general inverse.
    let m = Vessel::cybership2().mass_matrix();
    let inertia = InertiaModel::new(m).unwrap();
    let inverse = inertia.mass_matrix_inverse_in::<f64>();
    assert!((inverse * m - nalgebra::Matrix3::identity()).amax() < 1e-14);
    assert!((inverse - m.try_inverse().unwrap()).amax() < 1e-14);
    // Asymmetric: names the upper entry by row-major index (0, 1) → 1.
    let mut a = m;
    a[(0, 1)] = 0.5;
    assert_eq!(InertiaModel::new(a).unwrap_err().field, "mass[1]");
    // Symmetric but indefinite.
    let mut b = m;
    b[(1, 2)] = 100.0;
    b[(2, 1)] = 100.0;
    assert_eq!(InertiaModel::new(b).unwrap_err().field, "mass");
    // A NaN entry at (2, 0) → index 6.
    let mut c = m;
    c[(2, 0)] = f64::NAN;
    assert_eq!(InertiaModel::new(c).unwrap_err().field, "mass[6]");
}

/// A law behind a reference is the same law to the analysis: `&law` forwards
/// every `Analysis` method (a forwarding that answered the default instead
/// would lose the observer of an FTDO-ISMC handed over as `&dyn`), and the
/// simulator's packed view of `&law` gives the law's own τ.
#[test]
fn a_law_behind_a_reference_is_the_same_law() {
    let vessel = Vessel::cybership2();
    let law = FtdoIsmc::new(
        Ismc::new(vessel, fixed_time(0.7), reaching(0.5)),
        Ftdo::new(ObserverGains {
            gamma: [0.3; 3],
            ..ObserverGains::section_5_2()
        })
        .unwrap(),
    );
    let by_ref = &law;
    assert_eq!(Analysis::name(&by_ref), "ftdo-ismc");
    assert_eq!(
        Analysis::estimate_kind(&by_ref),
        Some(EstimateKind::Disturbance)
    );
    assert_eq!(
        Analysis::observer(&by_ref).map(|o| o.law().switching_gain()),
        Some(ObserverGains::section_5_2().beta)
    );
    assert_eq!(Analysis::warnings(&by_ref), law.warnings());
    assert!(!law.warnings().is_empty(), "γ = 0.3 ≤ 1 warns (errata E8)");
    assert_eq!(
        Analysis::reaching_law(&by_ref).gains(),
        law.reaching_law().gains()
    );
    assert_eq!(
        Analysis::fixed_time_law(&by_ref).gains(),
        law.fixed_time_law().gains()
    );
    let y = Measurement {
        eta: Vector3::new(1.2, 1.9, 0.6),
        nu: Vector3::new(0.1, 0.05, -0.02),
    };
    let yd = Desired::of_model(
        &vessel,
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::zeros(),
        Vector3::new(3.0, 1.0, 0.5),
    );
    let x = ObserverLawState {
        z: Vector3::new(0.01, -0.02, 0.0),
        observer: Vector3::new(0.1, 0.0, 0.0),
        estimate: Vector3::new(0.5, -0.3, 0.1),
    };
    let packed = Pack::pack(&x);
    assert_eq!(
        SimulatedController::output_packed(&by_ref, 0.0, &packed, &y, &yd),
        Controller::output(&law, 0.0, &x, &y, &yd)
    );
}
