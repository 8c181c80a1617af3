//! Service configuration: flags and environment variables with documented defaults.
//!
//! Every option can be given as a `chuteflow serve` flag or as the environment variable
//! named beside it; the README's configuration table lists them all. Log verbosity comes
//! from `RUST_LOG` (default `info`).

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;

use crate::scenario::plan::Limits;
use crate::solver::{CpuLevel, CpuLevelChoice};

/// The CPU level of the solver's inner loops, an option of `serve`, `run`, `study` and
/// `bench` alike.
#[derive(Debug, Clone, clap::Args)]
pub struct CpuArgs {
    /// CPU level of the solver's inner loops: `auto` (the highest this CPU supports) or a
    /// level to force: `generic`, `x86-64-v2`, `x86-64-v3`, `x86-64-v4`. Results are the same
    /// at every level; a level this CPU lacks is refused at start-up.
    #[arg(long, env = "CHUTEFLOW_CPU_LEVEL", default_value = "auto")]
    pub cpu_level: CpuLevelChoice,
}

impl CpuArgs {
    /// The level to run at, or why this CPU cannot run the one asked for.
    pub fn resolve(&self) -> Result<CpuLevel, ConfigError> {
        self.cpu_level.resolve().map_err(|e| {
            config_error(
                "CHUTEFLOW_CPU_LEVEL",
                &format!("cannot be used: {e}"),
                self.cpu_level,
            )
        })
    }
}

/// `chuteflow serve` options.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on (`127.0.0.1:0` picks a free port).
    #[arg(long, env = "CHUTEFLOW_BIND", default_value = "127.0.0.1:8080")]
    pub bind: String,
    /// SQLite database file; created and migrated at start-up.
    #[arg(long, env = "CHUTEFLOW_DATABASE", default_value = "chuteflow.db")]
    pub database: PathBuf,
    /// Number of jobs solved at the same time.
    #[arg(long, env = "CHUTEFLOW_WORKERS", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub workers: u32,
    /// Solver threads per job (default: available cores / workers, at least 1).
    #[arg(long, env = "CHUTEFLOW_SOLVER_THREADS", value_parser = clap::value_parser!(u32).range(1..=256))]
    pub solver_threads: Option<u32>,
    /// Largest accepted request body (bytes).
    #[arg(long, env = "CHUTEFLOW_MAX_BODY_BYTES", default_value_t = 1024 * 1024)]
    pub max_body_bytes: usize,
    /// Largest grid (cells_x × cells_y) a job may have.
    #[arg(long, env = "CHUTEFLOW_MAX_CELLS", default_value_t = 4_000_000)]
    pub max_cells: usize,
    /// Most snapshots one job may store (end_time_s / snapshot_interval_s + 1).
    #[arg(long, env = "CHUTEFLOW_MAX_SNAPSHOTS", default_value_t = 200)]
    pub max_snapshots: usize,
    /// Most members of one study (422 above).
    #[arg(long, env = "CHUTEFLOW_MAX_STUDY_MEMBERS", default_value_t = 500)]
    pub max_study_members: usize,
    /// Largest estimated wall time of a whole study, in seconds (422 above; default 7 days).
    #[arg(long, env = "CHUTEFLOW_MAX_STUDY_SECONDS", default_value_t = 604_800.0)]
    pub max_study_seconds: f64,
    /// Longest estimated wall time of one job (s, set-up and solving on this server's
    /// solver threads); longer runs get 422 naming the members that drive the cost.
    #[arg(long, env = "CHUTEFLOW_MAX_JOB_SECONDS", default_value_t = 14_400.0)]
    pub max_job_seconds: f64,
    /// Most jobs waiting in the queue; further submissions get 503 with Retry-After.
    #[arg(long, env = "CHUTEFLOW_MAX_QUEUED", default_value_t = 100)]
    pub max_queued: usize,
    /// Bearer token required to create and dismiss jobs (reads stay open). Unset: no auth.
    #[arg(long, env = "CHUTEFLOW_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// JSON file of named clients with tokens and roles (multi-user mode: every route but
    /// the open ones needs a token; clients see only their own jobs). Not with `--token`.
    #[arg(long, env = "CHUTEFLOW_TOKENS_FILE")]
    pub tokens_file: Option<PathBuf>,
    /// Origins allowed by CORS, comma-separated, or `*` for any. Unset: no CORS headers.
    #[arg(long, env = "CHUTEFLOW_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
    /// Wall-clock seconds between checkpoints of a running job.
    #[arg(long, env = "CHUTEFLOW_CHECKPOINT_INTERVAL_S", default_value_t = 30.0)]
    pub checkpoint_interval_s: f64,
    /// Connections in the SQLite pool (readers run in parallel with the workers' writes).
    #[arg(long, env = "CHUTEFLOW_DB_CONNECTIONS", default_value_t = 8)]
    pub db_connections: u32,
    /// Hosts (`host` or `host:port`) that callback URLs of execute requests may name,
    /// comma-separated. Unset: every callback is refused, so that requests cannot make the
    /// server call into its own network.
    #[arg(long, env = "CHUTEFLOW_CALLBACK_HOSTS", value_delimiter = ',')]
    pub callback_hosts: Vec<String>,
    /// Seconds a database operation waits for another connection's write lock.
    #[arg(long, env = "CHUTEFLOW_DB_BUSY_TIMEOUT_S", default_value_t = 10.0)]
    pub db_busy_timeout_s: f64,
    /// Seconds a running job retries a write that fails for a passing reason (busy, locked,
    /// disk full) before it is paused and requeued with its last checkpoint.
    #[arg(long, env = "CHUTEFLOW_STORAGE_RETRY_S", default_value_t = 60.0)]
    pub storage_retry_s: f64,
    #[command(flatten)]
    pub cpu: CpuArgs,
    /// Seconds a connection may make no progress (a client that stops reading a download,
    /// a request sent in part, an idle keep-alive) before it is dropped.
    #[arg(long, env = "CHUTEFLOW_IDLE_TIMEOUT_S", default_value_t = 60.0)]
    pub idle_timeout_s: f64,
    // Hardening (issue 31): slow clients, open connections, whole-field encodings.
    /// Seconds a client has to send a request's headers (the first request and each one
    /// after it on a kept-alive connection), however slowly it sends; dropped after.
    #[arg(long, env = "CHUTEFLOW_HEADER_READ_TIMEOUT_S", default_value_t = 10.0)]
    pub header_read_timeout_s: f64,
    /// Most open HTTP connections; one more is answered 503 (and closed) while at the cap.
    #[arg(long, env = "CHUTEFLOW_MAX_CONNECTIONS", default_value_t = 1024)]
    pub max_connections: usize,
    /// Most downloads encoded whole at once (PNG pictures, `.npz`; ESRI ASCII grids of
    /// distinct fields); one more gets 503 with Retry-After.
    #[arg(long, env = "CHUTEFLOW_MAX_ENCODINGS", default_value_t = 2)]
    pub max_encodings: usize,
}

/// A setting that makes no sense, named by its variable and flag.
#[derive(Debug, thiserror::Error)]
#[error("{var} (--{flag}) {reason} (got {got})")]
pub struct ConfigError {
    pub var: &'static str,
    pub flag: String,
    pub reason: String,
    pub got: String,
}

/// Fails with a [`ConfigError`] for `var` unless `ok`.
fn require(
    ok: bool,
    var: &'static str,
    reason: &str,
    got: impl std::fmt::Display,
) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(config_error(var, reason, got))
    }
}

/// The [`ConfigError`] for `var`, its flag derived from the variable's name.
fn config_error(var: &'static str, reason: &str, got: impl std::fmt::Display) -> ConfigError {
    let flag = var
        .trim_start_matches("CHUTEFLOW_")
        .to_lowercase()
        .replace('_', "-");
    ConfigError {
        var,
        flag,
        reason: reason.into(),
        got: got.to_string(),
    }
}

/// Fails unless `s` is a finite number of seconds in `[min, max]` (strictly above 0 when
/// `min` is 0 and `positive`).
fn seconds(var: &'static str, s: f64, positive: bool, max: f64) -> Result<(), ConfigError> {
    let (ok, range) = if positive {
        (
            s > 0.0 && s <= max,
            format!("must be a finite number of seconds > 0 and <= {max}"),
        )
    } else {
        (
            s >= 0.0 && s <= max,
            format!("must be a finite number of seconds >= 0 and <= {max}"),
        )
    };
    require(ok, var, &range, s)
}

/// Wrapper to parse [`ServeArgs`] on their own (from the environment only).
#[derive(Parser)]
struct EnvOnly {
    #[command(flatten)]
    args: ServeArgs,
}

impl ServeArgs {
    /// Defaults overridden by the environment (used when no subcommand is given).
    pub fn from_env() -> Self {
        EnvOnly::parse_from(["chuteflow"]).args
    }

    /// Solver threads per job: the configured value, or the available cores shared among
    /// the workers (at least 1).
    pub fn threads_per_job(&self) -> usize {
        match self.solver_threads {
            Some(n) => n as usize,
            None => {
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                (cores / self.workers.max(1) as usize).max(1)
            }
        }
    }

    /// The limits on the runs this server accepts.
    pub fn limits(&self) -> Limits {
        Limits {
            max_cells: self.max_cells,
            max_snapshots: self.max_snapshots,
            max_job_seconds: self.max_job_seconds,
            solver_threads: self.threads_per_job(),
        }
    }

    /// Checks every setting that clap's parsing lets through (non-finite or out-of-range
    /// numbers, limits of 0, unusable CORS origins, a CPU level this machine lacks), naming
    /// the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.cpu.resolve()?;
        seconds(
            "CHUTEFLOW_CHECKPOINT_INTERVAL_S",
            self.checkpoint_interval_s,
            true,
            1e6,
        )?;
        seconds(
            "CHUTEFLOW_DB_BUSY_TIMEOUT_S",
            self.db_busy_timeout_s,
            false,
            3600.0,
        )?;
        seconds(
            "CHUTEFLOW_STORAGE_RETRY_S",
            self.storage_retry_s,
            false,
            86_400.0,
        )?;
        seconds("CHUTEFLOW_MAX_JOB_SECONDS", self.max_job_seconds, true, 1e9)?;
        seconds(
            "CHUTEFLOW_IDLE_TIMEOUT_S",
            self.idle_timeout_s,
            true,
            86_400.0,
        )?;
        seconds(
            "CHUTEFLOW_HEADER_READ_TIMEOUT_S",
            self.header_read_timeout_s,
            true,
            3600.0,
        )?;
        for (var, n) in [
            ("CHUTEFLOW_MAX_CONNECTIONS", self.max_connections),
            ("CHUTEFLOW_MAX_ENCODINGS", self.max_encodings),
        ] {
            require(
                (1..=1_000_000).contains(&n),
                var,
                "must be between 1 and 1000000",
                n,
            )?;
        }
        let at_least_one = "must be at least 1";
        require(
            self.max_body_bytes >= 1,
            "CHUTEFLOW_MAX_BODY_BYTES",
            at_least_one,
            self.max_body_bytes,
        )?;
        require(
            self.max_cells >= 16,
            "CHUTEFLOW_MAX_CELLS",
            "must be at least 16 (a 4 × 4 grid)",
            self.max_cells,
        )?;
        require(
            self.max_snapshots >= 1,
            "CHUTEFLOW_MAX_SNAPSHOTS",
            at_least_one,
            self.max_snapshots,
        )?;
        require(
            self.max_queued >= 1,
            "CHUTEFLOW_MAX_QUEUED",
            at_least_one,
            self.max_queued,
        )?;
        require(
            (1..=1000).contains(&self.db_connections),
            "CHUTEFLOW_DB_CONNECTIONS",
            "must be between 1 and 1000",
            self.db_connections,
        )?;
        for origin in &self.cors_origins {
            let o = origin.trim();
            require(
                o.is_empty() || o == "*" || axum::http::HeaderValue::from_str(o).is_ok(),
                "CHUTEFLOW_CORS_ORIGINS",
                "must be origins (scheme://host[:port]) or *, comma-separated",
                format!("{o:?}"),
            )?;
        }
        Ok(())
    }

    /// The checkpoint interval as a duration (at least 10 ms).
    pub fn checkpoint_interval(&self) -> Duration {
        Duration::from_secs_f64(self.checkpoint_interval_s.max(0.01))
    }

    pub fn db_busy_timeout(&self) -> Duration {
        Duration::from_secs_f64(self.db_busy_timeout_s)
    }

    pub fn storage_retry(&self) -> Duration {
        Duration::from_secs_f64(self.storage_retry_s)
    }

    pub fn idle_timeout(&self) -> Duration {
        Duration::from_secs_f64(self.idle_timeout_s)
    }

    pub fn header_read_timeout(&self) -> Duration {
        Duration::from_secs_f64(self.header_read_timeout_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_the_documentation() {
        let args = EnvOnly::parse_from(["chuteflow"]).args;
        // The environment of `cargo test` may set none of these; check the documented ones.
        if std::env::vars().all(|(k, _)| !k.starts_with("CHUTEFLOW_")) {
            assert_eq!(args.bind, "127.0.0.1:8080");
            assert_eq!(args.database, PathBuf::from("chuteflow.db"));
            assert_eq!(args.workers, 1);
            assert_eq!(args.max_cells, 4_000_000);
            assert_eq!(args.max_snapshots, 200);
            assert_eq!(args.max_queued, 100);
            assert_eq!(args.checkpoint_interval_s, 30.0);
            assert!(args.token.is_none());
            assert!(args.tokens_file.is_none());
            assert!(args.cors_origins.is_empty());
            assert!(args.callback_hosts.is_empty());
            assert_eq!(args.header_read_timeout_s, 10.0);
            assert_eq!(args.max_connections, 1024);
            assert_eq!(args.max_encodings, 2);
            assert!(args.threads_per_job() >= 1);
        }
    }

    #[test]
    fn threads_are_shared_among_workers() {
        let mut args = EnvOnly::parse_from(["chuteflow"]).args;
        args.solver_threads = None;
        args.workers = 64;
        assert_eq!(args.threads_per_job(), 1);
        args.solver_threads = Some(3);
        assert_eq!(args.threads_per_job(), 3);
    }
}
