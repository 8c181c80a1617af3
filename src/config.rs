//! Service configuration: flags and environment variables with documented defaults.

/// `chuteflow serve` options.
#[derive(Debug, Clone, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "CHUTEFLOW_BIND", default_value = "127.0.0.1:8080")]
    pub bind: String,
}

impl ServeArgs {
    /// Defaults overridden by the environment (used when no subcommand is given).
    pub fn from_env() -> Self {
        todo!("service helper")
    }
}
