//! `chuteflow run SCENARIO.json --out DIR`.

use std::path::PathBuf;

/// `chuteflow run SCENARIO.json --out DIR [--threads N]`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario JSON file.
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Solver threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let _ = args;
    anyhow::bail!("not yet")
}
