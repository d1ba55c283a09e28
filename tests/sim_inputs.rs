//! What enters the closed loop besides the law: the reference model (13)–(14),
//! actuator limits, measurement noise and offsets (to the law, not the plant),
//! and the recorded lumped disturbance Φ and its rate (Assumption 2).

use asv_fixed_time::control::*;
use asv_fixed_time::reference::PeriodicThrust;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::*;
use asv_fixed_time::vessel::Vessel;
use nalgebra::{SVector, Vector3};

#[test]
fn the_reference_model_reproduces_the_simulators_desired_trajectory() {
    // ReferenceModel integrates (13)–(14) on its own (a 6-state RK4), the
    // simulator inside its 21-state closed loop: against the committed golden
    // trace of ismc-case1 (x_d … r_d every 0.1 s, h = 1 ms), advanced in 0.1 s
    // calls of 100 sub-steps. The same arithmetic in another code path, so
    // the agreement is to rounding; a wrong τ_d time, sub-step count or
    // state layout shows at the first row.
    use asv_fixed_time::reference::{ReferenceModel, ReferenceModelSpec};
    let golden = crate::common::golden_rows("ismc-case1");
    let ic = InitialConditions::case1();
    let mut reference = ReferenceModel::new(ReferenceModelSpec {
        model: Vessel::cybership2(),
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        eta_d: Vector3::from(ic.eta_d),
        nu_d: Vector3::from(ic.nu_d),
        max_step: 1e-3,
    })
    .unwrap();
    let mut worst = 0.0_f64;
    for row in &golden[1..] {
        let d = reference.advance(0.1).unwrap();
        assert!((reference.time() - row.t).abs() < 1e-9);
        let expected = [row.x_d, row.y_d, row.phi_d, row.u_d, row.v_d, row.r_d];
        for (a, b) in d.eta().iter().chain(d.nu().iter()).zip(expected) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-9, "max |ReferenceModel − golden| = {worst:e}");
    // Θ_d handed over is Θ of (17) at (η_d, σ_d) with the reference model.
    let d = reference.desired();
    let sigma_d = asv_fixed_time::geometry::rotation(d.eta()[2]) * d.nu();
    let theta = asv_fixed_time::transform::theta(&Vessel::cybership2(), d.eta()[2], &sigma_d);
    assert_eq!(d.theta(), theta);
    // Bad input names its field.
    assert_eq!(reference.advance(0.0).unwrap_err().field, "dt");
    assert_eq!(
        ReferenceModel::new(ReferenceModelSpec {
            model: Vessel::cybership2(),
            thrust: PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::new(0.0, f64::NAN, 0.0),
            nu_d: Vector3::zeros(),
            max_step: 1e-3
        })
        .unwrap_err()
        .field,
        "eta_d[1]"
    );
}

#[test]
fn the_reference_model_converges_at_order_four() {
    // Halving max_step over 10 s: the differences of successive levels shrink
    // by 2⁴ (RK4 on the smooth (13)–(14)).
    use asv_fixed_time::reference::ReferenceModel;
    let ic = InitialConditions::case1();
    let end = |h: f64| {
        let mut r = ReferenceModel::new(asv_fixed_time::reference::ReferenceModelSpec {
            model: Vessel::cybership2(),
            thrust: PeriodicThrust::paper(),
            t0: 0.0,
            eta_d: Vector3::from(ic.eta_d),
            nu_d: Vector3::from(ic.nu_d),
            max_step: h,
        })
        .unwrap();
        let d = r.advance(10.0).unwrap();
        SVector::<f64, 6>::from_iterator(d.eta().iter().chain(d.nu().iter()).copied())
    };
    let (a, b, c) = (end(0.1), end(0.05), end(0.025));
    let order = ((a - b).amax() / (b - c).amax()).log2();
    assert!((order - 4.0).abs() < 0.3, "observed order {order}");
}

#[test]
fn actuator_limits_bound_the_applied_thrust_and_their_effect_is_measured() {
    // Section 5.1 case 2 asks 1134 N at t = 0 of a 23.8 kg model ship. With
    // |τ| ≤ [100 N, 100 N, 20 N m]: every applied τ within the limits (checked
    // on every RK4 step's τ), with and without the anti-windup of z (printed;
    // README "Embedding").
    let nominal = Scenario::preset("ismc-case2").unwrap();
    let limit = [100.0, 100.0, 20.0];
    println!("ismc-case2 |tau| <= {limit:?}: settle |eta_e| 1e-2 / 1e-3 (s), max |eta_e| 40-50 s");
    let mut results = Vec::new();
    for anti_windup in [None, Some(true), Some(false)] {
        let sc = Scenario {
            actuator: anti_windup.map(|a| ActuatorLimits {
                anti_windup: a,
                ..ActuatorLimits::magnitude(limit).unwrap()
            }),
            ..nominal.clone()
        };
        let trace = sc.run().unwrap();
        if anti_windup.is_some() {
            for tau in &trace.step_tau {
                for i in 0..3 {
                    assert!(tau[i].abs() <= limit[i], "applied {tau:?} beyond {limit:?}");
                }
            }
        }
        let settle = |level: f64| crate::common::eta_settling(&trace, level);
        let late = crate::common::late_eta_error(&trace, 40.0);
        let label = match anti_windup {
            None => "no limits",
            Some(true) => "limits, anti-windup",
            Some(false) => "limits, no anti-windup",
        };
        println!(
            "  {label:24} {:?} / {:?}   {late:.2e}",
            settle(1e-2),
            settle(1e-3)
        );
        // Anti-windup by conditional integration: case 2 asks far beyond
        // the limits over the first record interval, so every RK4 stage
        // there is limited and z of (22) stays exactly 0 with anti-windup,
        // while without it z integrates u_n from the first step.
        let z_first = trace.samples[1].controller.z();
        match anti_windup {
            Some(true) => assert_eq!(z_first, Vector3::zeros(), "z moved while limited"),
            Some(false) | None => assert!(z_first.amax() > 0.0, "{label}: z did not integrate"),
        }
        results.push((settle(1e-3), late));
    }
    // And the suspension changes the run: the late error differs.
    assert_ne!(
        results[1].1, results[2].1,
        "anti-windup on and off ran alike"
    );
    // Applied after the law: at t = 0 (same state) the limited τ is the
    // unlimited command clamped, axis by axis (1134 N asked in case 2).
    let free = nominal.run().unwrap().step_tau[0];
    let limited = Scenario {
        actuator: Some(ActuatorLimits::magnitude(limit).unwrap()),
        ..nominal.clone()
    }
    .run()
    .unwrap()
    .step_tau[0];
    for i in 0..3 {
        assert_eq!(
            limited[i],
            free[i].clamp(-limit[i], limit[i]),
            "axis {i}: {free:?} -> {limited:?}"
        );
    }
    assert!(
        free.iter().zip(limit).any(|(t, l)| t.abs() > l),
        "case 2 must exceed the limits at t = 0"
    );
    // A rate limit is for sampled loops: the simulator refuses it by name.
    let sc = Scenario {
        actuator: Some(ActuatorLimits {
            rate: [f64::INFINITY, 50.0, f64::INFINITY],
            ..ActuatorLimits::magnitude(limit).unwrap()
        }),
        ..nominal.clone()
    };
    match sc.build() {
        Err(e) => assert_eq!(e.field, "actuator.rate[1]"),
        Ok(_) => panic!("a rate limit in the simulator must be refused"),
    }
}

#[test]
fn measurement_noise_is_seeded_has_its_statistics_and_its_effect_is_measured() {
    // The stream: mean = bias, standard deviation = std (closed forms), to
    // 5 standard errors over 200 000 draws.
    let noise = MeasurementNoise {
        eta_std: [0.01, 0.02, 0.005],
        nu_std: [0.03, 0.0, 0.002],
        eta_bias: [0.1, 0.0, -0.01],
        nu_bias: [0.0, 0.05, 0.0],
        seed: 7,
    };
    let mut s = noise.stream();
    let n = 200_000;
    let bias = [0.1, 0.0, -0.01, 0.0, 0.05, 0.0];
    let (mut sum, mut sq) = ([0.0; 6], [0.0; 6]);
    for _ in 0..n {
        let o = s.next_offset();
        for i in 0..6 {
            sum[i] += o[i];
            // about the bias, so a zero deviation gives exactly zero
            sq[i] += (o[i] - bias[i]) * (o[i] - bias[i]);
        }
    }
    let std = [0.01, 0.02, 0.005, 0.03, 0.0, 0.002];
    for i in 0..6 {
        let mean = sum[i] / n as f64;
        let var = sq[i] / n as f64 - (mean - bias[i]) * (mean - bias[i]);
        assert!(
            (mean - bias[i]).abs() <= 5.0 * std[i] / (n as f64).sqrt() + 1e-12,
            "mean {i}: {mean}"
        );
        assert!(
            (var.max(0.0).sqrt() - std[i]).abs() <= 0.02 * std[i] + 1e-12,
            "std {i}: {}",
            var.sqrt()
        );
    }
    // Reproducible by seed, different across seeds; the true state is
    // recorded (the first record is the exact initial state, not y).
    let sc = |seed: u64| Scenario {
        noise: Some(MeasurementNoise { seed, ..noise }),
        ..Scenario::preset("ftdo-ismc").unwrap()
    };
    let config = SimConfig {
        horizon: 2.0,
        ..sc(1).sim
    };
    let (a, b, c) = (
        sc(1).run_with(&config).unwrap(),
        sc(1).run_with(&config).unwrap(),
        sc(2).run_with(&config).unwrap(),
    );
    assert!(a
        .samples
        .iter()
        .zip(&b.samples)
        .all(|(p, q)| p.eta == q.eta && p.tau == q.tau));
    assert!(a
        .samples
        .iter()
        .zip(&c.samples)
        .any(|(p, q)| p.eta != q.eta));
    // Bad input names the field.
    let bad = Scenario {
        noise: Some(MeasurementNoise {
            nu_std: [0.0, -1.0, 0.0],
            ..noise
        }),
        ..Scenario::preset("ftdo-ismc").unwrap()
    };
    match bad.build() {
        Err(e) => assert_eq!(e.field, "noise.nu_std[1]"),
        Ok(_) => panic!("a negative std must be refused"),
    }
    // Measured (printed; README "Embedding"): the observer runs under noise
    // (no bias), against the exact runs.
    let white = MeasurementNoise {
        eta_std: [0.01, 0.01, 0.005],
        nu_std: [0.01, 0.01, 0.005],
        seed: 1,
        ..MeasurementNoise::default_off()
    };
    println!("run                noise        observer band (2nd half)     max |eta_e| 40-50 s");
    for name in [
        "ftdo-ismc",
        "ftuo-ismc",
        "ftdo-ismc-uniform",
        "ftuo-ismc-uniform",
    ] {
        for noisy in [false, true] {
            let sc = Scenario {
                noise: noisy.then_some(white),
                ..Scenario::preset(name).unwrap()
            };
            let trace = sc.run().unwrap();
            let m = asv_fixed_time::analysis::metrics::measure(&trace, Some([9.0, 6.0, 3.0]));
            let band = m.observer.map(|o| o.band).unwrap_or([f64::NAN; 3]);
            let late = crate::common::late_eta_error(&trace, 40.0);
            println!(
                "{name:18} {:11}  [{:.4}, {:.4}, {:.4}]   {late:.2e}",
                if noisy { "1 cm, 5 mrad" } else { "none" },
                band[0],
                band[1],
                band[2]
            );
        }
    }
}
/// Noise goes to the law's input, not to the plant, and the record holds
/// the true state. With a bias b on x and y alone (no noise), the law of a
/// run from η(0) sees η + b, exactly what the law of a noise-free run from
/// η(0) + b sees; neither the plant (6)–(7) nor the reference depends on x
/// or y, so the two runs have the same τ at every step and the first's true
/// η is the second's minus b throughout. Catches the offset added to the
/// plant's state (the recorded η would carry b), the offset missing from
/// the law's input (τ would differ at the first step), and a first record
/// that is the measurement rather than the exact initial state. Over 0.5 s:
/// from about 0.6 s on, the observer's sign() turns the last-bit difference
/// of η + b against η(0) + b into 1e-1 N (measured).
#[test]
fn a_bias_reaches_the_law_not_the_plant_and_the_record_is_true() {
    let b = [0.5, -0.3];
    let base = Scenario::preset("ftdo-ismc").unwrap();
    let noisy = Scenario {
        noise: Some(MeasurementNoise {
            eta_bias: [b[0], b[1], 0.0],
            seed: 3,
            ..MeasurementNoise::default_off()
        }),
        ..base.clone()
    };
    let mut shifted = base.clone();
    shifted.initial.eta[0] += b[0];
    shifted.initial.eta[1] += b[1];
    let config = SimConfig {
        horizon: 0.5,
        ..base.sim
    };
    let (a, s) = (
        noisy.run_with(&config).unwrap(),
        shifted.run_with(&config).unwrap(),
    );
    // The first record is the exact initial state, not the measurement.
    assert_eq!(a.samples[0].eta, Vector3::from(base.initial.eta));
    assert_eq!(a.samples[0].nu, Vector3::from(base.initial.nu));
    // The law saw η + b: the same τ as the shifted run, from the first step
    // on, and not the τ of the exact run from η(0).
    assert_eq!(a.step_tau[0], s.step_tau[0]);
    let exact = base.run_with(&config).unwrap();
    assert_ne!(a.step_tau[0], exact.step_tau[0]);
    for (k, (p, q)) in a.step_tau.iter().zip(&s.step_tau).enumerate() {
        let gap = (0..3).map(|i| (p[i] - q[i]).abs()).fold(0.0, f64::max);
        assert!(gap < 1e-6, "tau at step {k} differs by {gap}");
    }
    // The plant integrated the true state: η is the shifted run's minus b.
    for (p, q) in a.samples.iter().zip(&s.samples) {
        let d = Vector3::new(q.eta[0] - b[0], q.eta[1] - b[1], q.eta[2]) - p.eta;
        assert!(d.amax() < 1e-9, "t = {}: eta off by {}", p.t, d.amax());
        assert!((p.nu - q.nu).amax() < 1e-9, "t = {}", p.t);
    }
}

/// The noise stream is bias + std × the seeded ChaCha8 standard normals, η
/// then ν, one normal per component in that order (drawn here from the
/// same crates, not through the crate's stream). The statistics test cannot
/// see a sign flip of the normal (a symmetric law); this pins the stream.
/// Found by cargo-mutants (`+` → `-` in `next_offset`, two survivors).
#[test]
fn the_noise_stream_is_bias_plus_std_times_the_seeded_normals() {
    use rand::SeedableRng;
    use rand_distr::Distribution;
    let noise = MeasurementNoise {
        eta_std: [0.01, 0.02, 0.005],
        nu_std: [0.03, 0.04, 0.002],
        eta_bias: [0.1, -0.2, 0.3],
        nu_bias: [-0.05, 0.06, 0.07],
        seed: 11,
    };
    let mut stream = noise.stream();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for step in 0..100 {
        let offset = stream.next_offset();
        for (i, value) in offset.iter().enumerate() {
            let normal: f64 = rand_distr::StandardNormal.sample(&mut rng);
            let (bias, std) = if i < 3 {
                (noise.eta_bias[i], noise.eta_std[i])
            } else {
                (noise.nu_bias[i - 3], noise.nu_std[i - 3])
            };
            assert_eq!(*value, bias + std * normal, "step {step}, component {i}");
        }
    }
}

/// The measurement offset in the closed loop's right-hand side, η and ν
/// both: the law's τ from the true state x with offset o is the τ of the
/// offset-free right-hand side at the state whose η and ν are x's plus o
/// (the law reads only the measurement, the desired state and its own
/// state), bit for bit, and unlike the τ at x itself; the plant's part of ẋ
/// is that of the true state (η̇ = R(ψ)ν of x). `unpack` through the offset
/// sensor hands out η + o and ν + o. Catches an offset subtracted, or added to ν's place
/// from η's, in either (cargo-mutants: `y.nu += …` → `-=` survived in both;
/// the bias test above moves η only).
#[test]
fn a_measurement_offset_reaches_the_law_as_eta_plus_o_and_nu_plus_o() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let x = cl.initial_state(&sc.initial, &Sensor::Exact);
        let o = [0.05, -0.04, 0.03, 0.2, -0.1, 0.07];
        // The plant state itself moved by o, written out in the layout.
        let mut shifted = x.to_array();
        for i in 0..6 {
            shifted[i] += o[i];
        }
        let shifted = ClosedLoopState::from_vector(shifted.into());
        let sensor = Sensor::Offset {
            eta: Vector3::new(o[0], o[1], o[2]),
            nu: Vector3::new(o[3], o[4], o[5]),
        };
        let t = 0.3;
        let (dx, tau) = cl.rhs(t, &x, &sensor);
        let (_, tau_shifted) = cl.rhs(t, &shifted, &Sensor::Exact);
        let (_, tau_true) = cl.rhs(t, &x, &Sensor::Exact);
        assert_eq!(tau, tau_shifted, "{name}");
        assert_ne!(tau, tau_true, "{name}");
        let (true_dx, _) = cl.rhs(t, &x, &Sensor::Exact);
        assert_eq!(dx.eta(), true_dx.eta(), "{name}: η̇ is the true state's");
        let (y, _, _) = cl.unpack(t, &x, &sensor);
        let (y_true, _, _) = cl.unpack(t, &x, &Sensor::Exact);
        assert_eq!(y.eta, y_true.eta + Vector3::new(o[0], o[1], o[2]), "{name}");
        assert_eq!(y.nu, y_true.nu + Vector3::new(o[3], o[4], o[5]), "{name}");
    }
}

/// The recorded lumped disturbance's rate Φ̇ (which Assumption 2's sup|Φ̇|
/// is measured from) is the time derivative of the recorded Φ along the
/// closed loop: a central difference of Φ at x ± δẋ, t ± δ (δ = 1e-6; Φ
/// depends on the state through ψ and ν only, so this is dΦ/dt to O(δ²),
/// also where τ switches), at four states along each run, away from ν = 0. Catches a
/// sign of the S(r) term or of the Jacobian term, or ḋ dropped
/// (cargo-mutants: three such mutants survived).
#[test]
fn the_lumped_disturbance_rate_is_the_derivative_of_the_lumped_disturbance() {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let mut x = cl.initial_state(&sc.initial, &Sensor::Exact);
        let (h, delta) = (1e-3, 1e-6);
        for k in 0..2000 {
            let t = k as f64 * h;
            // Not at t = 0, where ν = 0 sits on the kinks of |u|, |v|, |r|.
            if k % 500 == 250 {
                let (dx, _) = cl.rhs(t, &x, &Sensor::Exact);
                // The premise: no component of ν crosses 0 (a kink of |·|)
                // within x ± δẋ.
                for i in 0..3 {
                    assert!(
                        x.nu()[i].abs() > 1e3 * delta * dx.nu()[i].abs(),
                        "{name}, t = {t}: ν[{i}] = {} is at a kink",
                        x.nu()[i]
                    );
                }
                let s = cl.sample(t, &x, &Sensor::Exact);
                let plus = cl.sample(t + delta, &(x + dx * delta), &Sensor::Exact);
                let minus = cl.sample(t - delta, &(x - dx * delta), &Sensor::Exact);
                let fd = (plus.lumped_disturbance - minus.lumped_disturbance) / (2.0 * delta);
                let gap = (fd - s.lumped_disturbance_rate).amax();
                assert!(
                    gap <= 1e-6 * (1.0 + s.lumped_disturbance_rate.amax()),
                    "{name}, t = {t}: {fd} vs {}",
                    s.lumped_disturbance_rate
                );
            }
            x = cl.step(t, &x, h);
        }
    }
}
