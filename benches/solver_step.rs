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

/// Interleaved blocks of steps with the observers on and off: the median over pairs of
/// adjacent blocks of the ratio of their times (robust to the machine's drift, which moves
/// both blocks of a pair alike), and the best block of each. Measured twice: 10 steps after
/// the start, where the flow accelerates everywhere so that every cell's peak rises in every
/// step (the worst case), and at 0.5 s, once the flow has set up around the obstacle.
fn observer_share() {
    for threads in [1, 2] {
        let cfg = bench_scenario(1200, 360).solver_config();
        let mut solver = Solver::<f32>::with_threads(&cfg, threads).unwrap();
        solver.run_steps(10).unwrap();
        paired_share(&mut solver, threads);
        while solver.time_s() < 0.5 {
            solver.step().unwrap();
        }
        paired_share(&mut solver, threads);
    }
}

fn paired_share(solver: &mut Solver<f32>, threads: usize) {
    const PAIRS: usize = 15;
    const STEPS: u64 = 10;
    let mut block = |on: bool| {
        solver.set_observing(on);
        let start = Instant::now();
        solver.run_steps(STEPS).unwrap();
        start.elapsed().as_secs_f64() / STEPS as f64
    };
    let mut ratios = Vec::with_capacity(PAIRS);
    let mut best = [f64::INFINITY; 2];
    for pair in 0..PAIRS {
        // Alternate which goes first, so that a trend within a pair cancels.
        let (with, without) = if pair % 2 == 0 {
            let w = block(true);
            (w, block(false))
        } else {
            let wo = block(false);
            (block(true), wo)
        };
        ratios.push(with / without);
        best = [best[0].min(with), best[1].min(without)];
    }
    ratios.sort_by(f64::total_cmp);
    let share = 100.0 * (ratios[PAIRS / 2] - 1.0);
    // The share of cells whose peak thickness or speed rose in the last observed step.
    let p = solver.peaks();
    let last = p
        .h_time
        .iter()
        .chain(&p.speed_time)
        .copied()
        .fold(0f32, f32::max);
    let rising = p
        .h_time
        .iter()
        .zip(&p.speed_time)
        .filter(|(a, b)| **a == last || **b == last);
    let rising = 100.0 * rising.count() as f64 / p.h.len() as f64;
    println!(
        "observers at 1200x360, t = {:.3} s, {threads} thread(s): {share:+.1} % (median of {PAIRS} paired blocks; best step {:.2} ms with, {:.2} ms without; {rising:.0} % of cells rose in the last step)",
        solver.time_s(),
        1e3 * best[0],
        1e3 * best[1]
    );
}

criterion_group!(benches, step);

fn main() {
    observer_share();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
