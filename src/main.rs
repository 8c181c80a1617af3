//! `chuteflow [serve]` runs the HTTP service, `chuteflow worker` solver workers only;
//! `chuteflow run` runs one scenario offline;
//! `chuteflow bench` measures solver throughput;
//! `chuteflow copy-store` moves a store's studies and jobs into another.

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

// Parsed once at start-up: the size of the largest variant (the service's settings) costs
// nothing worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Run the HTTP service (the default), with solver workers unless `--workers 0`.
    Serve(chuteflow::config::ServeArgs),
    /// Run solver workers only, on a database that API processes share (PostgreSQL).
    Worker(chuteflow::config::WorkerArgs),
    /// Run one scenario to completion and write its outputs to a directory.
    Run(chuteflow::cli::RunArgs),
    /// Run a design study locally: its members, results table and plots, to a directory.
    Study(chuteflow::cli::StudyArgs),
    /// Measure solver throughput (cell-steps per second) on the paper's supercritical case.
    Bench(chuteflow::cli::BenchArgs),
    /// Copy every study and job from one store into another (e.g. SQLite to PostgreSQL).
    CopyStore(chuteflow::config::CopyStoreArgs),
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run(args)) => chuteflow::cli::run(args),
        Some(Command::Study(args)) => chuteflow::cli::study(args),
        Some(Command::Bench(args)) => chuteflow::cli::bench(args),
        Some(Command::CopyStore(args)) => {
            logging();
            chuteflow::app::copy_store::copy_store_blocking(args)
        }
        Some(Command::Serve(args)) => {
            logging();
            chuteflow::app::serve_blocking(args)
        }
        Some(Command::Worker(args)) => {
            logging();
            chuteflow::app::worker::work_blocking(args)
        }
        None => {
            logging();
            chuteflow::app::serve_blocking(chuteflow::config::ServeArgs::from_env())
        }
    }
}

/// Logs to stderr (filter from `RUST_LOG`, default `info`).
fn logging() {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
}
