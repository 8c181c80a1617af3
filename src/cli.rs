//! The offline commands: `run` (one scenario to completion, outputs to a directory) and
//! `bench` (solver throughput on the paper's supercritical case).

mod bench;
mod run;

pub use bench::{BenchArgs, BenchResult, bench, bench_scenario, measure};
pub use run::{RunArgs, run};
