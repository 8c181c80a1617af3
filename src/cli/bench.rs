//! `chuteflow bench`: full-physics throughput (friction, viscosity, obstacle, open
//! boundaries) on the paper's supercritical case, in cell-steps per second.

use std::time::Instant;

use serde::Serialize;

use crate::config::CpuArgs;
use crate::scenario::{InitialSpec, PAPER_MAX_TIME_STEP_S, Scenario};
use crate::solver::config::FluxScheme;
use crate::solver::{CpuLevel, Solver};

/// `chuteflow bench [--cells-x 1200] [--cells-y 360] [--steps 200] [--threads 1,2] [--flux F] [--json]`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Grid columns; a comma-separated list runs each (paired with --cells-y).
    #[arg(long, value_delimiter = ',', default_value = "1200")]
    pub cells_x: Vec<usize>,
    /// Grid rows; one value or as many as --cells-x.
    #[arg(long, value_delimiter = ',', default_value = "360")]
    pub cells_y: Vec<usize>,
    /// Timed steps per configuration (after 20 warm-up steps).
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    /// Solver thread counts to measure.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Face flux (`numerics.flux`): kurganov_tadmor, central_upwind or central_upwind_contact.
    #[arg(long, default_value = "kurganov_tadmor", value_parser = parse_flux)]
    pub flux: FluxScheme,
    /// Print one JSON object per configuration.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub cpu: CpuArgs,
}

/// One measured configuration.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BenchResult {
    pub cells_x: usize,
    pub cells_y: usize,
    pub threads: usize,
    pub steps: u64,
    pub flux: FluxScheme,
    /// The solver's CPU level (`x86-64-v4`, …).
    pub cpu_level: &'static str,
    pub cell_steps_per_s: f64,
    pub ns_per_cell_step: f64,
    pub peak_rss_bytes: u64,
}

/// The benchmark state: the paper's supercritical scenario at the given grid, started from
/// the uniform inflow so that every cell flows (friction, viscosity and the obstacle are all
/// active, as in a real run at steady state).
pub fn bench_scenario(cells_x: usize, cells_y: usize) -> Scenario {
    let mut s = Scenario::default();
    s.domain.cells_x = cells_x;
    s.domain.cells_y = cells_y;
    s.initial = InitialSpec::UniformFlow;
    // The paper's step, as every throughput figure in docs/performance.md was measured.
    s.numerics.max_time_step_s = Some(PAPER_MAX_TIME_STEP_S);
    // The uniform grid's kernel, which the throughput figures (and PyClaw's) measure.
    s.numerics.refinement = crate::scenario::RefinementSpec::None;
    s
}

/// Times `steps` steps after a warm-up at CPU level `level`; returns cell-steps per second.
pub fn measure(
    cells_x: usize,
    cells_y: usize,
    threads: usize,
    steps: u64,
    flux: FluxScheme,
    level: CpuLevel,
) -> anyhow::Result<BenchResult> {
    let mut cfg = bench_scenario(cells_x, cells_y).solver_config();
    cfg.numerics.flux = flux;
    let mut solver = Solver::<f32>::with_threads(&cfg, threads)?;
    solver.set_cpu_level(level)?;
    // The kernel's throughput: no static tile is skipped (there would be few here anyway).
    solver.set_static_tile_skipping(false);
    solver.run_steps(20)?;
    let start = Instant::now();
    solver.run_steps(steps)?;
    let secs = start.elapsed().as_secs_f64();
    let cell_steps = (cells_x * cells_y) as f64 * steps as f64;
    Ok(BenchResult {
        cells_x,
        cells_y,
        threads,
        steps,
        flux,
        cpu_level: level.name(),
        cell_steps_per_s: cell_steps / secs,
        ns_per_cell_step: secs * 1e9 / cell_steps,
        peak_rss_bytes: peak_rss_bytes(),
    })
}

/// Peak resident set size of this process (VmHWM), 0 where /proc is unavailable.
pub fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|kb| kb.parse::<u64>().ok())
            })
        })
        .map_or(0, |kb| kb * 1024)
}

pub fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let pairs: Vec<(usize, usize)> = if args.cells_y.len() == args.cells_x.len() {
        args.cells_x
            .iter()
            .copied()
            .zip(args.cells_y.iter().copied())
            .collect()
    } else if args.cells_y.len() == 1 {
        args.cells_x.iter().map(|&x| (x, args.cells_y[0])).collect()
    } else {
        anyhow::bail!("--cells-y needs one value or as many as --cells-x");
    };
    let level = args.cpu.resolve()?;
    if !args.json {
        println!(
            "cpu level: {level} (supported here: {})",
            supported_levels()
        );
        println!(
            "{:>7} {:>7} {:>7} {:>7} {:>16} {:>10} {:>10}",
            "cells_x", "cells_y", "threads", "steps", "cell-steps/s", "ns/cell", "peak MB"
        );
    }
    for (nx, ny) in pairs {
        for &threads in &args.threads {
            let r = measure(nx, ny, threads, args.steps, args.flux, level)?;
            if args.json {
                println!("{}", serde_json::to_string(&r)?);
            } else {
                println!(
                    "{:>7} {:>7} {:>7} {:>7} {:>16.3e} {:>10.2} {:>10.1}",
                    r.cells_x,
                    r.cells_y,
                    r.threads,
                    r.steps,
                    r.cell_steps_per_s,
                    r.ns_per_cell_step,
                    r.peak_rss_bytes as f64 / 1e6
                );
            }
        }
    }
    Ok(())
}

/// A face flux by its scenario name.
fn parse_flux(name: &str) -> Result<FluxScheme, String> {
    serde_json::from_value(serde_json::Value::String(name.into())).map_err(|e| e.to_string())
}

/// The CPU levels this machine supports, comma-separated.
fn supported_levels() -> String {
    let names: Vec<&str> = CpuLevel::supported()
        .into_iter()
        .map(CpuLevel::name)
        .collect();
    names.join(", ")
}
