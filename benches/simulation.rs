//! Criterion benchmarks: the plant right-hand side (6)–(7), one closed-loop
//! RK4 step under each law, a whole 50 s Section 5 run per law, one sample
//! of the sampled-data controller, and the Lemma 1 certificate.
//! Run: `cargo bench --bench simulation`.

use std::hint::black_box;

use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::Sensor;
use asv_fixed_time::vessel::Vessel;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

fn plant(c: &mut Criterion) {
    let vessel = Vessel::cybership2();
    let (eta, nu) = (Vector3::new(1.0, 2.0, 0.3), Vector3::new(0.4, -0.2, 0.1));
    let (tau, d) = (Vector3::new(5.0, 1.0, 0.5), Vector3::new(1.0, -1.0, 0.2));
    c.bench_function("plant_rhs (6)-(7)", |b| {
        b.iter(|| vessel.plant_rhs(black_box(&eta), black_box(&nu), &tau, &d))
    });
    c.bench_function("plant_jacobian", |b| {
        b.iter(|| vessel.plant_jacobian(black_box(&eta), black_box(&nu), &d))
    });
}

fn closed_loop_step(c: &mut Criterion) {
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        let built = sc.build().unwrap();
        let cl = built.closed_loop();
        let x = cl.initial_state(&sc.initial, &Sensor::Exact);
        c.bench_function(&format!("closed-loop RK4 step, {name}"), |b| {
            b.iter(|| cl.step(black_box(1.0), black_box(&x), 1e-3))
        });
    }
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("Section 5 run, 50 s at h = 1 ms");
    group.sample_size(10);
    for name in ["ismc-case1", "ftdo-ismc", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        group.bench_function(name, |b| b.iter(|| sc.run().unwrap()));
    }
    group.finish();
}

fn sampled(c: &mut Criterion) {
    use asv_fixed_time::control::{Measurement, SampledController};
    use asv_fixed_time::reference::Desired;
    // One 20 ms sample (50 Hz) of FTUO-ISMC with 1 ms RK4 sub-steps.
    let sc = Scenario::preset("ftuo-ismc").unwrap();
    let built = sc.build().unwrap();
    let mut law = SampledController::new(built.controller.as_ref(), 1e-3).unwrap();
    let y = Measurement {
        eta: Vector3::new(1.2, 1.9, 0.8),
        nu: Vector3::new(0.1, 0.0, 0.05),
    };
    let yd = Desired::of_model(
        &built.model,
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::zeros(),
        Vector3::new(5.0, 2.0, 1.0),
    );
    c.bench_function(
        "SampledController::step, ftuo-ismc, 20 ms in 1 ms sub-steps",
        |b| {
            b.iter(|| {
                law.reset(0.0).unwrap();
                law.step(black_box(0.02), &y, &yd).unwrap()
            })
        },
    );
}

/// The same sample as `benches/python_overhead.py` times through the Python
/// binding: FTUO-ISMC of Section 5.3 as its concrete type, one 1 ms step with
/// one RK4 sub-step, the state kept from step to step. The difference of the
/// two is the binding's call overhead.
fn sampled_concrete(c: &mut Criterion) {
    use asv_fixed_time::control::{
        FixedTimeGains, FixedTimeLaw, Ftuo, FtuoIsmc, InertiaModel, Measurement, ObserverGains,
        ReachingGains, ReachingLaw, SampledController,
    };
    use asv_fixed_time::reference::Desired;
    use asv_fixed_time::vessel::Vessel;
    let v = Vessel::cybership2();
    let law = FtuoIsmc::new(
        FixedTimeLaw::new(FixedTimeGains::uniform(0.3, 5.0)).unwrap(),
        ReachingLaw::new(ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        })
        .unwrap(),
        Ftuo::new(InertiaModel::of(&v), ObserverGains::section_5_3()).unwrap(),
    );
    let mut law = SampledController::new(law, 1e-3).unwrap();
    let y = Measurement {
        eta: Vector3::new(1.2, 1.9, 0.8),
        nu: Vector3::new(0.1, 0.0, 0.05),
    };
    let yd = Desired::of_model(
        &v,
        Vector3::new(1.0, 2.0, 0.7),
        Vector3::zeros(),
        Vector3::new(5.0, 2.0, 1.0),
    );
    law.step(1e-3, &y, &yd).unwrap();
    c.bench_function(
        "SampledController::step, FtuoIsmc, 1 ms in one sub-step (as python_overhead.py)",
        |b| b.iter(|| law.step(black_box(1e-3), &y, &yd).unwrap()),
    );
}

fn certificate(c: &mut Criterion) {
    use asv_fixed_time::control::{FixedTimeGains, FixedTimeLaw};
    let mut group = c.benchmark_group("Lemma 1 certificate (report grid)");
    group.sample_size(10);
    for rho in [0.3, 0.7] {
        let law = FixedTimeLaw::new(FixedTimeGains::uniform(rho, 5.0)).unwrap();
        group.bench_function(format!("rho = {rho}"), |b| {
            b.iter(|| asv_fixed_time::certificate::standard_lemma1_certificate(&law).unwrap())
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    plant,
    closed_loop_step,
    whole_run,
    sampled,
    sampled_concrete,
    certificate
);
criterion_main!(benches);
