//! Section 4 laws: Jacobians against dual numbers, parameter validation,
//! warnings, and the discrete-time (sampled) use.

use asv_fixed_time::control::*;
use asv_fixed_time::geometry::{earth_velocity, rotation};
use asv_fixed_time::vessel::Vessel;
use nalgebra::{Matrix3x6, SVector, Vector3};
use num_dual::{jacobian, DualSVec64};
use proptest::prelude::*;

use crate::common::*;

type D6 = DualSVec64<6>;

fn fixed_time(rho: f64) -> FixedTimeLaw {
    FixedTimeLaw::new(FixedTimeGains::uniform(rho, 5.0)).unwrap()
}

fn reaching(alpha: f64) -> ReachingLaw {
    ReachingLaw::new(ReachingGains {
        xi_1: 3.0,
        xi_2: 4.0,
        alpha,
        beta: 2.0,
    })
    .unwrap()
}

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
            let xc = ControllerState { z: *z, observer: Vector3::zeros(), estimate: *d };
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
            let xc = ControllerState { z: *z, observer: Vector3::zeros(), estimate: *phi };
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

#[test]
fn sampled_controller_holds_thrust_and_tracks() {
    // The ISMC sampled every 2 ms (x_c advanced in two 1 ms RK4 sub-steps),
    // plant integrated by RK4 at 0.5 ms with τ held: tracking still converges
    // (to the level the sampling allows).
    use asv_fixed_time::ode::rk4_step;
    use asv_fixed_time::reference::{PeriodicThrust, ReferenceThrust};
    use asv_fixed_time::sim::InitialConditions;
    let vessel = Vessel::cybership2();
    let law = Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
    let mut sampled = SampledController::new(law, 1e-3).unwrap();
    let period = 2e-3;
    let ic = InitialConditions::case2();
    let thrust = PeriodicThrust::paper();
    let mut x = SVector::<f64, 12>::from_iterator(
        ic.eta
            .iter()
            .chain(&ic.nu)
            .chain(&ic.eta_d)
            .chain(&ic.nu_d)
            .copied(),
    );
    let sub = 4;
    let h = period / sub as f64;
    let mut worst_late = 0.0_f64;
    for k in 0..5000 {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let yd = Desired::of_model(
            &vessel,
            x.fixed_rows::<3>(6).into_owned(),
            x.fixed_rows::<3>(9).into_owned(),
            thrust.thrust(t),
        );
        let z_before = sampled.state().copied().unwrap_or_default();
        let tau = sampled.step(period, &y, &yd).unwrap();
        assert_eq!(tau, sampled.held_thrust());
        if k < 3 {
            // With y held, ż = u_n(η_e, σ_e) is constant over the sample, so
            // RK4 integrates it exactly: z gains dt·u_n (a closed form that
            // catches a wrong dt, a lost sub-step or an unheld measurement).
            let e = TrackingErrors::new(&y, &yd);
            let expected = z_before
                + period
                    * sampled
                        .controller()
                        .fixed_time_law()
                        .output(&e.eta_e, &e.sigma_e);
            let z = *sampled.state().unwrap();
            assert!(
                (z - expected).amax() <= 1e-14 * expected.amax().max(1.0),
                "{z} vs {expected}"
            );
        }
        if t > 8.0 {
            worst_late = worst_late.max((y.eta - yd.eta()).amax());
        }
        for j in 0..sub {
            let f = |t: f64, x: &SVector<f64, 12>| {
                let (a, b) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &Vector3::zeros(),
                );
                let (c, d) = vessel.plant_rhs(
                    &x.fixed_rows::<3>(6).into_owned(),
                    &x.fixed_rows::<3>(9).into_owned(),
                    &thrust.thrust(t),
                    &Vector3::zeros(),
                );
                SVector::<f64, 12>::from_iterator(a.iter().chain(&b).chain(&c).chain(&d).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
    }
    assert!((sampled.time() - 5000.0 * period).abs() < 1e-9);
    assert!(
        worst_late < 1e-3,
        "sampled ISMC: max |η_e| after 8 s = {worst_late:e}"
    );
}

#[test]
fn sampled_controller_input_errors_name_their_field() {
    let vessel = Vessel::cybership2();
    let law = || Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(
            SampledController::new(law(), bad).unwrap_err().field,
            "max_substep"
        );
    }
    let mut c = SampledController::new(law(), 1e-3).unwrap();
    assert_eq!(c.max_substep(), 1e-3);
    let (y, yd) = sample_state(&vessel);
    for bad in [0.0, -0.02, f64::NAN, f64::INFINITY] {
        assert_eq!(c.step(bad, &y, &yd).unwrap_err().field, "dt");
    }
    let mut y_nan = y;
    y_nan.nu[1] = f64::NAN;
    assert_eq!(c.step(0.02, &y_nan, &yd).unwrap_err().field, "nu[1]");
    let mut theta = yd.theta();
    theta[2] = f64::INFINITY;
    let yd_inf = Desired::from_parts(yd.eta(), yd.nu(), yd.thrust(), theta);
    assert_eq!(c.step(0.02, &y, &yd_inf).unwrap_err().field, "theta_d[2]");
    // Nothing was advanced by the rejected calls.
    assert!(c.state().is_none());
    assert_eq!(c.time(), 0.0);
    c.step(0.02, &y, &yd).unwrap();
    assert!(c.state().is_some());
    assert!((c.time() - 0.02).abs() < 1e-15);
    // Reset forgets the state and restarts the clock; set_state checks it.
    c.reset(5.0).unwrap();
    assert!(c.state().is_none());
    assert_eq!(c.time(), 5.0);
    assert_eq!(c.reset(f64::NAN).unwrap_err().field, "t0");
    // The ISMC's own state is z of (22); the packed state of a law chosen
    // at run time names its three parts.
    assert_eq!(
        c.set_state(Vector3::new(0.0, f64::NAN, 0.0))
            .unwrap_err()
            .field,
        "z[1]"
    );
    let packed: Box<dyn SimulatedController> = Box::new(law());
    let mut c = SampledController::new(packed.as_ref(), 1e-3).unwrap();
    let mut xc = ControllerState::default();
    xc.estimate[0] = f64::NAN;
    assert_eq!(c.set_state(xc).unwrap_err().field, "estimate[0]");
    xc.estimate[0] = 1.0;
    xc.observer[2] = f64::INFINITY;
    assert_eq!(c.set_state(xc).unwrap_err().field, "observer[2]");
    xc.observer[2] = 0.0;
    c.set_state(xc).unwrap();
    assert_eq!(c.state().unwrap().estimate[0], 1.0);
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
    let inverse = inertia.mass_inverse::<f64>();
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

/// Section 5.2 or 5.3 (or its uniform-observer rerun) under a caller's loop
/// at `rate` Hz: the law sampled with τ held, the plant and the reference
/// integrated by RK4 at 1 ms. Returns (settle |η_e|∞ to 1e-2, to 1e-3, max
/// |η_e|∞ over 40–50 s, peak |τ|∞).
fn sampled_run(name: &str, rate: f64) -> (Option<f64>, Option<f64>, f64, f64) {
    let (a, b, c, d, _) = sampled_run_with_thrust(name, rate, 50.0);
    (a, b, c, d)
}

/// The library's sampled loop (`sim::run_sampled`) against this file's own
/// loop (written independently, above): the same τ at every sample, bit for
/// bit. Catches a sub-step of the wrong length, d(t) at the wrong time, the
/// desired state advanced before it is read, or τ recorded before the limit.
#[test]
fn the_library_sampled_loop_equals_the_hand_written_one() {
    use asv_fixed_time::scenario::Scenario;
    use asv_fixed_time::sim::SampledConfig;
    for (name, rate) in [
        ("ftdo-ismc", 50.0),
        ("ftuo-ismc", 100.0),
        ("ismc-case1", 20.0),
    ] {
        let (.., own) = sampled_run_with_thrust(name, rate, 5.0);
        let lib = Scenario::preset(name)
            .unwrap()
            .run_sampled(
                None,
                &SampledConfig {
                    rate,
                    plant_step: 1e-3,
                    horizon: 5.0,
                    divergence_bound: 1e6,
                },
            )
            .unwrap();
        assert_eq!(lib.tau.len(), own.len(), "{name}");
        assert_eq!(lib.tau, own, "{name} at {rate} Hz");
    }
}

fn sampled_run_with_thrust(
    name: &str,
    rate: f64,
    horizon: f64,
) -> (Option<f64>, Option<f64>, f64, f64, Vec<[f64; 3]>) {
    use asv_fixed_time::ode::rk4_step;
    use asv_fixed_time::reference::{ReferenceModel, ReferenceModelSpec};
    use asv_fixed_time::scenario::Scenario;
    let sc = Scenario::preset(name).unwrap();
    let built = sc.build().unwrap();
    let period = 1.0 / rate;
    let mut law = SampledController::new(built.controller.as_ref(), 1e-3).unwrap();
    let ic = sc.initial;
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: built.model,
        thrust: built.thrust,
        t0: 0.0,
        eta_d: ic.eta_d.into(),
        nu_d: ic.nu_d.into(),
        max_step: 1e-3,
    })
    .unwrap();
    let mut x = SVector::<f64, 6>::from_iterator(ic.eta.iter().chain(&ic.nu).copied());
    let substeps = (period / 1e-3).round() as usize;
    let h = period / substeps as f64;
    let mut desired = reference.desired();
    let (mut last_above_2, mut last_above_3, mut late, mut peak) = (0.0, 0.0, 0.0_f64, 0.0_f64);
    let samples = (horizon * rate).round() as usize;
    let mut thrusts = Vec::with_capacity(samples);
    for k in 0..samples {
        let t = k as f64 * period;
        let y = Measurement {
            eta: x.fixed_rows::<3>(0).into_owned(),
            nu: x.fixed_rows::<3>(3).into_owned(),
        };
        let err = (y.eta - desired.eta()).amax();
        if err >= 1e-2 {
            last_above_2 = t + period;
        }
        if err >= 1e-3 {
            last_above_3 = t + period;
        }
        if t >= 40.0 {
            late = late.max(err);
        }
        let tau = law.step(period, &y, &desired).unwrap();
        thrusts.push([tau[0], tau[1], tau[2]]);
        peak = peak.max(tau.amax());
        for j in 0..substeps {
            let f = |t: f64, x: &SVector<f64, 6>| {
                let (a, b) = built.plant.plant_rhs(
                    &x.fixed_rows::<3>(0).into_owned(),
                    &x.fixed_rows::<3>(3).into_owned(),
                    &tau,
                    &built.disturbance.value(t),
                );
                SVector::<f64, 6>::from_iterator(a.iter().chain(&b).copied())
            };
            x = rk4_step(f, t + j as f64 * h, &x, h);
        }
        desired = reference.advance(period).unwrap();
    }
    let settled = |t: f64| (t < horizon - 1.0).then_some(t);
    (
        settled(last_above_2),
        settled(last_above_3),
        late,
        peak,
        thrusts,
    )
}

#[test]
fn sampling_rates_of_sections_5_2_and_5_3() {
    // Measured (printed; README "Embedding"): tracking at 1000, 100, 50 and
    // 10 Hz. Asserted: at 1000 Hz the sampled loop settles to 1e-3 within
    // 0.1 s of the simulator's continuous run (4.33 s for 5.2, 3.28 s for
    // 5.3, from the golden traces), a second code path for the same law.
    let fmt = |t: Option<f64>| t.map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into());
    println!(
        "run                rate (Hz)   settle 1e-2 / 1e-3 (s)   max |eta_e| 40-50 s   peak |tau|"
    );
    for (name, continuous) in [
        ("ftdo-ismc", 4.33),
        ("ftuo-ismc", 3.28),
        ("ftdo-ismc-uniform", 4.33),
        ("ftuo-ismc-uniform", 3.28),
    ] {
        for rate in [1000.0, 100.0, 50.0, 10.0] {
            let (a, b, late, peak) = sampled_run(name, rate);
            println!(
                "{name:18} {rate:9.0}   {:>8} / {:>8}   {late:18.2e}   {peak:8.1}",
                fmt(a),
                fmt(b)
            );
            if rate == 1000.0 {
                let t = b.expect("settles at 1000 Hz");
                assert!(
                    (t - continuous).abs() < 0.1,
                    "{name} at 1000 Hz: {t} s vs {continuous} s"
                );
            }
        }
    }
}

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
        let xc = ControllerState::from_array(&xc);
        // The packed state of the ISMC is z alone: compare what it uses.
        let xc = if kind == 0 { ControllerState { z: xc.z, ..ControllerState::default() } } else { xc };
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
        let xc = ControllerState::from_array(&xc);
        for (k, law) in laws.iter().enumerate() {
            let xc = if k == 0 { ControllerState { z: xc.z, ..ControllerState::default() } } else { xc };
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

#[test]
fn actuator_limits_clamp_rate_then_magnitude_and_suspend_z() {
    let l = ActuatorLimits {
        magnitude: [10.0, f64::INFINITY, 2.0],
        rate: [100.0, 5.0, f64::INFINITY],
        anti_windup: true,
    };
    // Rate around the previous τ over dt = 0.1 (±10, ±0.5), then magnitude.
    let prev = Vector3::new(0.0, 1.0, 0.0);
    let (tau, limited) = l.apply(&Vector3::new(50.0, -3.0, 1.5), Some((&prev, 0.1)));
    assert_eq!(tau, Vector3::new(10.0, 0.5, 1.5));
    assert!(limited);
    let (tau, limited) = l.apply(&Vector3::new(5.0, 1.2, -1.0), Some((&prev, 0.1)));
    assert_eq!(tau, Vector3::new(5.0, 1.2, -1.0));
    assert!(!limited);
    let (tau, _) = l.apply(&Vector3::new(-50.0, 0.0, -9.0), None);
    assert_eq!(tau, Vector3::new(-10.0, 0.0, -2.0));
    for (bad, field) in [
        (
            ActuatorLimits {
                magnitude: [1.0, 0.0, 1.0],
                ..l
            },
            "magnitude[1]",
        ),
        (
            ActuatorLimits {
                rate: [f64::NAN, 1.0, 1.0],
                ..l
            },
            "rate[0]",
        ),
    ] {
        assert_eq!(bad.validate().unwrap_err().field, field);
    }
    // In a sampled loop: while limited, z is held (anti-windup) — closed form
    // z(k+1) = z(k) — and without anti-windup it integrates u_n as before.
    let vessel = Vessel::cybership2();
    let (y, yd) = sample_state(&vessel);
    let tight = ActuatorLimits::magnitude([1.0, 1.0, 0.1]).unwrap();
    for anti_windup in [true, false] {
        let law = Ismc::new(vessel, fixed_time(0.7), reaching(0.5));
        let mut c = SampledController::new(law, 1e-3)
            .unwrap()
            .with_limits(ActuatorLimits {
                anti_windup,
                ..tight
            })
            .unwrap();
        let tau = c.step(0.05, &y, &yd).unwrap();
        assert!(c.was_limited());
        assert!(tau.iter().zip([1.0, 1.0, 0.1]).all(|(t, m)| t.abs() <= m));
        let z = *c.state().unwrap();
        let e = TrackingErrors::new(&y, &yd);
        let integrated = 0.05 * c.controller().fixed_time_law().output(&e.eta_e, &e.sigma_e);
        if anti_windup {
            assert_eq!(z, Vector3::zeros());
        } else {
            assert!((z - integrated).amax() <= 1e-14 * integrated.amax());
        }
        c.reset(0.0).unwrap();
        assert!(!c.was_limited());
        // After a reset and a warm start by set_state there is no previous τ:
        // the first step is not rate-limited around zero.
        let mut r = SampledController::new(Ismc::new(vessel, fixed_time(0.7), reaching(0.5)), 1e-3)
            .unwrap()
            .with_limits(ActuatorLimits {
                rate: [1e-6; 3],
                ..ActuatorLimits::magnitude([1e9; 3]).unwrap()
            })
            .unwrap();
        r.set_state(Vector3::zeros()).unwrap();
        let first = r.step(0.01, &y, &yd).unwrap();
        assert!(
            first.amax() > 1.0,
            "first step rate-limited around 0: {first}"
        );
        let second = r.step(0.01, &y, &yd).unwrap();
        assert!(
            // rate·dt = 1e-8, up to the rounding of |τ| ≈ 700 (ulp 1.1e-13)
            (second - first).amax() <= 1e-6 * 0.01 + 1e-12,
            "{first} -> {second}"
        );
    }
}

#[test]
fn sampled_controller_sub_steps_follow_max_substep() {
    // One step of dt = 0.1 with max_substep = 1e-3 is 100 RK4 sub-steps of
    // the FTDO-ISMC's state with τ, y and y_d held: against the same
    // integration written out here (catches a wrong sub-step count, e.g.
    // one step of 0.1 s, which the nonlinear observer makes visible).
    use asv_fixed_time::ode::rk4_step;
    let vessel = Vessel::cybership2();
    let law = || {
        FtdoIsmc::new(
            Ismc::new(vessel, fixed_time(0.7), reaching(0.5)),
            Ftdo::new(ObserverGains::section_5_2()).unwrap(),
        )
    };
    let y = Measurement {
        eta: Vector3::new(2.0, 1.0, 0.5),
        nu: Vector3::new(0.3, -0.2, 0.1),
    };
    let yd = Desired::of_model(
        &vessel,
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::zeros(),
        Vector3::new(5.0, 2.0, 0.0),
    );
    let mut c = SampledController::new(law(), 1e-3).unwrap();
    let tau = c.step(0.1, &y, &yd).unwrap();
    let l = law();
    let f = |t: f64, x: &SVector<f64, 9>| {
        SVector::from(
            l.derivative(t, &ControllerState::from_array(&(*x).into()), &y, &yd, &tau)
                .to_array(),
        )
    };
    let mut x = SVector::from(l.initial_state(&y, &yd).to_array());
    for k in 0..100 {
        x = rk4_step(f, k as f64 * 1e-3, &x, 1e-3);
    }
    let got = SVector::from(c.state().unwrap().to_array());
    assert!((got - x).amax() <= 1e-12 * x.amax(), "{got} vs {x}");
    let mut one = SVector::from(l.initial_state(&y, &yd).to_array());
    one = rk4_step(f, 0.0, &one, 0.1);
    assert!(
        (got - one).amax() > 1e-6,
        "one 0.1 s step must differ from 100 sub-steps"
    );
    // An elapsed time needing more than 1e9 sub-steps is refused by name.
    assert_eq!(c.step(1e7, &y, &yd).unwrap_err().field, "dt");
    let mut r = asv_fixed_time::reference::ReferenceModel::new(
        asv_fixed_time::reference::ReferenceModelSpec {
            model: vessel,
            thrust: asv_fixed_time::reference::PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::zeros(),
            nu_d: Vector3::zeros(),
            max_step: 1e-3,
        },
    )
    .unwrap();
    assert_eq!(r.advance(1e7).unwrap_err().field, "dt");
}

/// A measured state 1.4 m and 0.2 rad off a desired state at rest, under the
/// τ_d of Section 5 at t = 0.
fn sample_state(vessel: &Vessel) -> (Measurement, Desired) {
    (
        Measurement {
            eta: Vector3::new(2.0, 1.0, 0.5),
            nu: Vector3::zeros(),
        },
        Desired::of_model(
            vessel,
            Vector3::new(1.0, 2.0, 0.7),
            Vector3::zeros(),
            Vector3::new(5.0, 2.0, 0.0),
        ),
    )
}

/// A law whose state grows at the rate t (ẋ = t, its output x): the
/// sampled controller must hand each RK4 sub-step its own time, t_k + j·h,
/// so that after periods of 0.1 s cut into ten sub-steps x is ∫₀ᵗ s ds =
/// t²/2 (exact for RK4 on a polynomial of degree 1). The paper's laws do
/// not read t, so a sub-step time written wrongly (t − j·h, t·j·h, t + j + h,
/// t + j/h: cargo-mutants' survivors) passes every other test.
#[test]
fn each_sub_step_of_a_sample_sees_its_own_time() {
    struct Clock;
    impl Controller<f64> for Clock {
        type State = Vector3<f64>;
        fn initial_state(
            &self,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
        ) -> Vector3<f64> {
            Vector3::zeros()
        }
        fn output(
            &self,
            _: f64,
            x: &Vector3<f64>,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
        ) -> Vector3<f64> {
            *x
        }
        fn derivative(
            &self,
            t: f64,
            _: &Vector3<f64>,
            _: &Measurement,
            _: &asv_fixed_time::reference::Desired,
            _: &Vector3<f64>,
        ) -> Vector3<f64> {
            Vector3::repeat(t)
        }
    }
    let vessel = Vessel::cybership2();
    let y = Measurement {
        eta: Vector3::zeros(),
        nu: Vector3::zeros(),
    };
    let yd = asv_fixed_time::reference::Desired::of_model(
        &vessel,
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    let mut sampled = SampledController::new(Clock, 0.01).unwrap();
    for k in 0..20 {
        // The output at the start of sample k is x(t_k) = t_k²/2.
        let t = 0.1 * k as f64;
        let tau = sampled.step(0.1, &y, &yd).unwrap();
        assert!(
            (tau[0] - t * t / 2.0).abs() < 1e-12,
            "sample {k}: {} vs {}",
            tau[0],
            t * t / 2.0
        );
    }
}
