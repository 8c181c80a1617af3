//! How jobs are solved and held: shared by `serve` (its workers) and `worker`.

use std::time::Duration;

use super::{ConfigError, CpuArgs, require, seconds};
use crate::jobs::WorkerSettings;
use crate::storage::LeaseSettings;

/// Solver and lease settings of the processes that solve jobs.
#[derive(Debug, Clone, clap::Args)]
pub struct WorkArgs {
    /// Solver threads per job (default: available cores / jobs solved at once, at least 1).
    #[arg(long, env = "CHUTEFLOW_SOLVER_THREADS", value_parser = clap::value_parser!(u32).range(1..=256))]
    pub solver_threads: Option<u32>,
    #[command(flatten)]
    pub cpu: CpuArgs,
    /// Most snapshots one job may store (end_time_s / snapshot_interval_s + 1).
    #[arg(long, env = "CHUTEFLOW_MAX_SNAPSHOTS", default_value_t = 200)]
    pub max_snapshots: usize,
    /// Wall-clock seconds between checkpoints of a running job.
    #[arg(long, env = "CHUTEFLOW_CHECKPOINT_INTERVAL_S", default_value_t = 30.0)]
    pub checkpoint_interval_s: f64,
    /// Seconds a running job retries a write that fails for a passing reason (busy, locked,
    /// disk full) before it is paused and requeued with its last checkpoint.
    #[arg(long, env = "CHUTEFLOW_STORAGE_RETRY_S", default_value_t = 60.0)]
    pub storage_retry_s: f64,
    /// Seconds a worker's claim on a job lasts unless renewed; a job whose worker is lost
    /// (killed, machine gone, paused) is claimed again by another worker after this.
    #[arg(long, env = "CHUTEFLOW_LEASE_S", default_value_t = 30.0)]
    pub lease_s: f64,
    /// Seconds between renewals of a held lease (at most half the lease).
    #[arg(long, env = "CHUTEFLOW_LEASE_RENEW_S", default_value_t = 5.0)]
    pub lease_renew_s: f64,
    /// Lost leases after which a job is failed instead of claimed again (a job that keeps
    /// killing its workers).
    #[arg(long, env = "CHUTEFLOW_MAX_LOST_LEASES", default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub max_lost_leases: u32,
}

impl WorkArgs {
    /// Solver threads per job: the configured value, or the available cores shared among
    /// `jobs` jobs at once (at least 1).
    pub fn threads_per_job(&self, jobs: u32) -> usize {
        match self.solver_threads {
            Some(n) => n as usize,
            None => {
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                (cores / jobs.max(1) as usize).max(1)
            }
        }
    }

    pub fn leases(&self) -> LeaseSettings {
        LeaseSettings {
            lease: Duration::from_secs_f64(self.lease_s),
            renew: Duration::from_secs_f64(self.lease_renew_s),
            max_lost_leases: self.max_lost_leases,
        }
    }

    /// The settings of `jobs` workers (the CPU level resolved).
    pub fn worker_settings(&self, jobs: u32) -> Result<WorkerSettings, ConfigError> {
        Ok(WorkerSettings {
            workers: jobs as usize,
            threads_per_job: self.threads_per_job(jobs),
            cpu_level: self.cpu.resolve()?,
            checkpoint_interval: Duration::from_secs_f64(self.checkpoint_interval_s.max(0.01)),
            max_snapshots: self.max_snapshots,
            storage_retry: Duration::from_secs_f64(self.storage_retry_s),
            leases: self.leases(),
        })
    }

    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        self.cpu.resolve()?;
        seconds(
            "CHUTEFLOW_CHECKPOINT_INTERVAL_S",
            self.checkpoint_interval_s,
            true,
            1e6,
        )?;
        seconds(
            "CHUTEFLOW_STORAGE_RETRY_S",
            self.storage_retry_s,
            false,
            86_400.0,
        )?;
        seconds("CHUTEFLOW_LEASE_S", self.lease_s, true, 86_400.0)?;
        require(
            self.lease_renew_s > 0.0 && self.lease_renew_s * 2.0 <= self.lease_s,
            "CHUTEFLOW_LEASE_RENEW_S",
            "must be > 0 and at most half of CHUTEFLOW_LEASE_S",
            self.lease_renew_s,
        )?;
        require(
            self.max_snapshots >= 1,
            "CHUTEFLOW_MAX_SNAPSHOTS",
            "must be at least 1",
            self.max_snapshots,
        )
    }
}
