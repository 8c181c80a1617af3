//! Criterion benchmark of one full-physics SSP-RK2 step (friction, viscosity, obstacle, open
//! boundaries) on the paper's supercritical case, at the paper grid and a quarter of it.
//! `cargo bench --bench solver_step`; throughput is reported in cells (= cell-steps) per second.
//! First it prints the share of a step the after-step observers (peak fields, obstacle
//! loads) take, from interleaved runs with them on and off (robust to the machine's drift).

use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group};

use chuteflow::cli::bench_scenario;
use chuteflow::solver::Solver;

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("solver_step");
    group.sample_size(20);
    for (nx, ny) in [(600, 180), (1200, 360)] {
        for threads in [1, 2] {
            let cfg = bench_scenario(nx, ny).solver_config();
            let mut solver = Solver::<f32>::with_threads(&cfg, threads).unwrap();
            solver.run_steps(10).unwrap();
            group.throughput(Throughput::Elements((nx * ny) as u64));
            group.bench_function(format!("{nx}x{ny}/threads={threads}"), |b| {
                b.iter(|| solver.step().unwrap())
            });
        }
    }
    group.finish();
}

/// Interleaved blocks of steps with the observers on and off; the best block of each.
fn observer_share() {
    for threads in [1, 2] {
        let cfg = bench_scenario(1200, 360).solver_config();
        let mut solver = Solver::<f32>::with_threads(&cfg, threads).unwrap();
        solver.run_steps(10).unwrap();
        let mut best = [f64::INFINITY; 2];
        for round in 0..10 {
            let on = round % 2 == 0;
            solver.set_observing(on);
            let start = Instant::now();
            solver.run_steps(20).unwrap();
            let k = usize::from(!on);
            best[k] = best[k].min(start.elapsed().as_secs_f64() / 20.0);
        }
        let share = 100.0 * (best[0] / best[1] - 1.0);
        println!(
            "observers at 1200x360, {threads} thread(s): step {:.2} ms with, {:.2} ms without: {share:+.1} %",
            1e3 * best[0],
            1e3 * best[1]
        );
    }
}

criterion_group!(benches, step);

fn main() {
    observer_share();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
