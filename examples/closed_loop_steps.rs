//! (d) N closed-loop RK4 steps of a Section 5 preset and nothing else: the
//! workload of the `closed-loop RK4 step` benchmark, for profilers and
//! instruction counters. Where wall time is noisy (a shared 2-core machine
//! moves by ±50 % between runs), the instruction count is not:
//!
//! ```text
//! cargo build --release --example closed_loop_steps
//! for n in 1000 21000; do
//!   valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
//!     target/release/examples/closed_loop_steps ftuo-ismc $n
//! done
//! ```
//!
//! (the difference of the two counts over 20 000 is the instructions per step,
//! without the start-up).
//!
//! `cargo run --release --example closed_loop_steps -- [PRESET [STEPS]]`
//! (no PRESET: the three laws, 20 000 steps each)

use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::Sensor;
use std::hint::black_box;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    // Without arguments: the three laws of Section 5, 20 000 steps each.
    let (names, steps): (Vec<String>, Option<String>) = match args.next() {
        Some(name) => (vec![name], args.next()),
        None => (
            ["ismc-case1", "ftdo-ismc", "ftuo-ismc"]
                .map(String::from)
                .to_vec(),
            Some("20000".into()),
        ),
    };
    let steps: usize = match steps.as_deref().map(str::parse).unwrap_or(Ok(200_000)) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("STEPS: {e}");
            return ExitCode::from(2);
        }
    };
    for name in names {
        let Some(scenario) = Scenario::preset(&name) else {
            eprintln!("no Section 5 preset named {name}");
            return ExitCode::from(2);
        };
        let built = match scenario.build() {
            Ok(b) => b,
            Err(e) => {
                eprintln!("{name}: {e}");
                return ExitCode::from(2);
            }
        };
        let cl = built.closed_loop();
        let h = scenario.sim.step;
        let mut x = cl.initial_state(&scenario.initial, &Sensor::Exact);
        let start = std::time::Instant::now();
        for k in 0..steps {
            x = cl.step(black_box(k as f64 * h), black_box(&x), h);
        }
        let per_step = start.elapsed().as_secs_f64() / steps.max(1) as f64;
        println!(
            "{name}: {steps} steps of {h} s, {:.3} µs a step (wall), x after: {:.6e}",
            per_step * 1e6,
            x.eta()[0]
        );
    }
    ExitCode::SUCCESS
}
