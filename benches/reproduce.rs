//! Criterion benchmark of `reproduce` without its figures: the seven runs,
//! the certificates, the sweeps and the report, written to a temporary
//! directory. Slow (about 10 s an iteration on 2 cores, ten iterations):
//! `cargo bench --bench reproduce`.

use asv_fixed_time::report::run_all;
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};
use criterion::{criterion_group, criterion_main, Criterion};

fn reproduce_without_figures(c: &mut Criterion) {
    let scenarios: Vec<Scenario> = SECTION5_RUNS
        .iter()
        .chain(&UNIFORM_OBSERVER_RUNS)
        .map(|n| Scenario::preset(n).unwrap())
        .collect();
    let out = std::env::temp_dir().join("asv-fixed-time-bench-reproduce");
    let mut group = c.benchmark_group("reproduce");
    group.sample_size(10);
    group.bench_function("without figures (2 cores)", |b| {
        b.iter(|| run_all(&scenarios, &out, &Default::default(), &mut |_| {}).unwrap())
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, reproduce_without_figures);
criterion_main!(benches);
