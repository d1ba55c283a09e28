//! Criterion benchmark of `reproduce` without its files: the seven runs,
//! the certificates, the sweeps and the judged summary (`report::run`,
//! nothing written). Slow (about 10 s an iteration on 2 cores, ten iterations):
//! `cargo bench --bench reproduce`.

use asv_fixed_time::report::{self, Scope};
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};
use criterion::{criterion_group, criterion_main, Criterion};

fn reproduce_without_figures(c: &mut Criterion) {
    let scenarios: Vec<Scenario> = SECTION5_RUNS
        .iter()
        .chain(&UNIFORM_OBSERVER_RUNS)
        .map(|n| Scenario::preset(n).unwrap())
        .collect();
    let mut group = c.benchmark_group("reproduce");
    group.sample_size(10);
    group.bench_function("without files (2 cores)", |b| {
        b.iter(|| report::run(&scenarios, Scope::Paper, &Default::default(), &mut |_| {}).unwrap())
    });
    group.finish();
}

criterion_group!(benches, reproduce_without_figures);
criterion_main!(benches);
