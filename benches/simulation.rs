//! Criterion benchmarks: the plant right-hand side (6)–(7), one closed-loop
//! RK4 step under each law, and a whole 50 s Section 5 run.
//! Run: `cargo bench --bench simulation`.

use std::hint::black_box;

use asv_fixed_time::scenario::Scenario;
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
        let x = cl.initial_state(&sc.initial);
        c.bench_function(&format!("closed-loop RK4 step, {name}"), |b| {
            b.iter(|| cl.step(black_box(1.0), black_box(&x), 1e-3))
        });
    }
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("Section 5 run, 50 s at h = 1 ms");
    group.sample_size(10);
    for name in ["ismc-case1", "ftuo-ismc"] {
        let sc = Scenario::preset(name).unwrap();
        group.bench_function(name, |b| b.iter(|| sc.run().unwrap()));
    }
    group.finish();
}

criterion_group!(benches, plant, closed_loop_step, whole_run);
criterion_main!(benches);
