//! `chuteflow [serve]` runs the HTTP service; `chuteflow run` runs one scenario offline;
//! `chuteflow bench` measures solver throughput.

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "chuteflow",
    version,
    about = "Granular avalanche flow around obstacles on rough slopes"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run the HTTP service (the default).
    Serve(chuteflow::config::ServeArgs),
    /// Run one scenario to completion and write its outputs to a directory.
    Run(chuteflow::cli::RunArgs),
    /// Measure solver throughput (cell-steps per second) on the paper's supercritical case.
    Bench(chuteflow::cli::BenchArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run(args)) => chuteflow::cli::run(args),
        Some(Command::Bench(args)) => chuteflow::cli::bench(args),
        Some(Command::Serve(args)) => chuteflow::api::serve_blocking(args),
        None => chuteflow::api::serve_blocking(chuteflow::config::ServeArgs::from_env()),
    }
}
