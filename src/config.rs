//! Service configuration: flags and environment variables with documented defaults.
//!
//! Every option can be given as a `chuteflow serve` flag or as the environment variable
//! named beside it; docs/operations.md's configuration table lists them all. Log verbosity comes
//! from `RUST_LOG` (default `info`).

mod copy;
mod serve;
mod store;
mod work;
mod worker;

pub use copy::CopyStoreArgs;
pub use serve::ServeArgs;
pub use store::StoreArgs;
pub use work::WorkArgs;
pub use worker::WorkerArgs;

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
pub(crate) fn require(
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
pub(crate) fn config_error(
    var: &'static str,
    reason: &str,
    got: impl std::fmt::Display,
) -> ConfigError {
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
pub(crate) fn seconds(
    var: &'static str,
    s: f64,
    positive: bool,
    max: f64,
) -> Result<(), ConfigError> {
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
