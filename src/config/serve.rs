//! `chuteflow serve`: the HTTP API and, unless `--workers 0`, solver workers.

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;

use super::{ConfigError, StoreArgs, WorkArgs, require, seconds};
use crate::scenario::plan::Limits;

/// `chuteflow serve` options.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on (`127.0.0.1:0` picks a free port).
    #[arg(long, env = "CHUTEFLOW_BIND", default_value = "127.0.0.1:8080")]
    pub bind: String,
    #[command(flatten)]
    pub store: StoreArgs,
    /// Number of jobs solved at the same time in this process; 0 serves the API only (the
    /// jobs are solved by `chuteflow worker` processes on a shared PostgreSQL database).
    #[arg(long, env = "CHUTEFLOW_WORKERS", default_value_t = 1, value_parser = clap::value_parser!(u32).range(0..=64))]
    pub workers: u32,
    #[command(flatten)]
    pub work: WorkArgs,
    /// Largest accepted request body (bytes).
    #[arg(long, env = "CHUTEFLOW_MAX_BODY_BYTES", default_value_t = 1024 * 1024)]
    pub max_body_bytes: usize,
    /// Largest grid (cells_x × cells_y) a job may have.
    #[arg(long, env = "CHUTEFLOW_MAX_CELLS", default_value_t = 4_000_000)]
    pub max_cells: usize,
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
    /// Hosts (`host` or `host:port`) that callback URLs of execute requests may name,
    /// comma-separated. Unset: every callback is refused, so that requests cannot make the
    /// server call into its own network.
    #[arg(long, env = "CHUTEFLOW_CALLBACK_HOSTS", value_delimiter = ',')]
    pub callback_hosts: Vec<String>,
    /// PEM file of certificate authorities that `https://` callbacks trust besides the
    /// public web roots (an internal CA). Unset: the public roots only (webpki-roots).
    #[arg(long, env = "CHUTEFLOW_CALLBACK_CA_FILE")]
    pub callback_ca_file: Option<PathBuf>,
    /// A second address that serves `GET /metrics` alone, without tokens (for a monitoring
    /// network); `/metrics` on the main address stays as it is. Unset: none.
    #[arg(long, env = "CHUTEFLOW_METRICS_BIND")]
    pub metrics_bind: Option<String>,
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

    /// Solver threads per job of this process's workers (the API's cost estimates use the
    /// same figure, one worker's worth when the process solves none itself).
    pub fn threads_per_job(&self) -> usize {
        self.work.threads_per_job(self.workers.max(1))
    }

    /// The limits on the runs this server accepts.
    pub fn limits(&self) -> Limits {
        Limits {
            max_cells: self.max_cells,
            max_snapshots: self.work.max_snapshots,
            max_job_seconds: self.max_job_seconds,
            solver_threads: self.threads_per_job(),
        }
    }

    /// Checks every setting that clap's parsing lets through (non-finite or out-of-range
    /// numbers, limits of 0, unusable CORS origins, a CPU level this machine lacks), naming
    /// the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.store.validate()?;
        self.work.validate()?;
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
            self.max_queued >= 1,
            "CHUTEFLOW_MAX_QUEUED",
            at_least_one,
            self.max_queued,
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

    /// The defaults as the flags define them, whatever the environment of the test sets
    /// (every argument's environment variable is taken away before parsing).
    fn defaults() -> ServeArgs {
        use clap::{CommandFactory, FromArgMatches};
        let command = EnvOnly::command().mut_args(|a| a.env(None));
        let matches = command.get_matches_from(["chuteflow"]);
        EnvOnly::from_arg_matches(&matches).unwrap().args
    }

    #[test]
    fn defaults_match_the_documentation() {
        let args = defaults();
        {
            assert_eq!(args.bind, "127.0.0.1:8080");
            assert_eq!(args.store.database, "chuteflow.db");
            assert_eq!(args.workers, 1);
            assert_eq!(args.max_cells, 4_000_000);
            assert_eq!(args.work.max_snapshots, 200);
            assert_eq!(args.max_queued, 100);
            assert_eq!(args.work.checkpoint_interval_s, 30.0);
            assert_eq!(args.work.lease_s, 30.0);
            assert_eq!(args.work.lease_renew_s, 5.0);
            assert_eq!(args.work.max_lost_leases, 3);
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
        let mut args = defaults();
        args.work.solver_threads = None;
        args.workers = 64;
        assert_eq!(args.threads_per_job(), 1);
        args.work.solver_threads = Some(3);
        assert_eq!(args.threads_per_job(), 3);
    }
}
