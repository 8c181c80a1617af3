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
    /// Run a design study locally: its members, results table and plots, to a directory.
    Study(chuteflow::cli::StudyArgs),
    /// Measure solver throughput (cell-steps per second) on the paper's supercritical case.
    Bench(chuteflow::cli::BenchArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run(args)) => chuteflow::cli::run(args),
        Some(Command::Study(args)) => chuteflow::cli::study(args),
        Some(Command::Bench(args)) => chuteflow::cli::bench(args),
        Some(Command::Serve(args)) => serve(args),
        None => serve(chuteflow::config::ServeArgs::from_env()),
    }
}

/// Logs to stderr (filter from `RUST_LOG`, default `info`), then serves until a signal.
fn serve(args: chuteflow::config::ServeArgs) -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
    chuteflow::app::serve_blocking(args)
}
