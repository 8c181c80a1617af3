//! The offline commands: `run` (one scenario to completion, outputs to a directory), `study`
//! (a design study, member after member) and `bench` (solver throughput on the paper's
//! supercritical case).

mod bench;
mod run;
mod study;

pub use bench::{BenchArgs, BenchResult, bench, bench_scenario, measure};
pub use run::{RunArgs, run};
pub use study::{StudyArgs, study};

use std::path::PathBuf;

use crate::config::CpuArgs;

/// What `run` and `study` both take besides their input file.
#[derive(Debug, clap::Args)]
pub struct OfflineArgs {
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Solver threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub cpu: CpuArgs,
}
