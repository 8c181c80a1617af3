//! The offline commands: `run` and `bench`.

use std::path::PathBuf;

/// `chuteflow run SCENARIO.json --out DIR`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario JSON file.
    pub scenario: PathBuf,
    /// Output directory (created).
    #[arg(long)]
    pub out: PathBuf,
    /// Solver threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// `chuteflow bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    #[arg(long, value_delimiter = ',', default_value = "1200")]
    pub cells_x: Vec<usize>,
    #[arg(long, value_delimiter = ',', default_value = "360")]
    pub cells_y: Vec<usize>,
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let _ = args;
    todo!("solver owner")
}

pub fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let _ = args;
    todo!("solver owner")
}
