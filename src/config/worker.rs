//! `chuteflow worker`: solver workers only, on a database that API processes share
//! (PostgreSQL; a SQLite file admits one process, so there a worker runs alone).

use super::{ConfigError, StoreArgs, WorkArgs, seconds};

/// `chuteflow worker` options.
#[derive(Debug, Clone, clap::Args)]
pub struct WorkerArgs {
    #[command(flatten)]
    pub store: StoreArgs,
    /// Jobs this process solves at the same time.
    #[arg(long, env = "CHUTEFLOW_WORKER_JOBS", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub jobs: u32,
    #[command(flatten)]
    pub work: WorkArgs,
    /// Exit once nothing was claimable for this many seconds (batch systems: a Slurm array
    /// task ends when the queue is drained). Unset: run until a signal.
    #[arg(long = "exit-when-idle", env = "CHUTEFLOW_EXIT_WHEN_IDLE_S")]
    pub exit_when_idle_s: Option<f64>,
    /// Exit after this many jobs ended here (solved, failed or handed back). Unset: no limit.
    #[arg(long, env = "CHUTEFLOW_MAX_JOBS", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_jobs: Option<u64>,
}

impl WorkerArgs {
    /// Checks every setting clap lets through, naming the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.store.validate()?;
        self.work.validate()?;
        if let Some(s) = self.exit_when_idle_s {
            seconds("CHUTEFLOW_EXIT_WHEN_IDLE_S", s, true, 1e7)?;
        }
        Ok(())
    }
}
