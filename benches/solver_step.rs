//! Criterion benchmark of one full-physics SSP-RK2 step (friction, viscosity, obstacle, open
//! boundaries) on the paper's supercritical case, at the paper grid and a quarter of it.
//! `cargo bench --bench solver_step`; throughput is reported in cells (= cell-steps) per second.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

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

criterion_group!(benches, step);
criterion_main!(benches);
