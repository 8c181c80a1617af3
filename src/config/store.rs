//! Where the store is: shared by `serve`, `worker` and `copy-store`.

use std::path::PathBuf;
use std::time::Duration;

use super::{ConfigError, config_error, require, seconds};
use crate::storage::{DatabaseTarget, StoreSettings};

/// Where the store is and how its connections behave: shared by `serve`, `worker` and
/// `copy-store`.
#[derive(Debug, Clone, clap::Args)]
pub struct StoreArgs {
    /// The database: a SQLite file (`path` or `sqlite://path`; created and migrated at
    /// start-up; one server per file) or a PostgreSQL URL (`postgres://user@host:5432/db`,
    /// `?sslmode=require` or `verify-full` for TLS), which any number of API and worker
    /// processes share.
    #[arg(long, env = "CHUTEFLOW_DATABASE", default_value = "chuteflow.db")]
    pub database: String,
    /// A file holding the PostgreSQL password (a Kubernetes secret), kept out of the URL,
    /// the logs and `/health`.
    #[arg(long, env = "CHUTEFLOW_DATABASE_PASSWORD_FILE")]
    pub database_password_file: Option<PathBuf>,
    /// Connections in the pool (readers run in parallel with the workers' writes).
    #[arg(long, env = "CHUTEFLOW_DB_CONNECTIONS", default_value_t = 8)]
    pub db_connections: u32,
    /// Seconds a SQLite operation waits for another connection's write lock.
    #[arg(long, env = "CHUTEFLOW_DB_BUSY_TIMEOUT_S", default_value_t = 10.0)]
    pub db_busy_timeout_s: f64,
}

impl StoreArgs {
    /// The database the settings name (the password file read).
    pub fn target(&self) -> Result<DatabaseTarget, ConfigError> {
        DatabaseTarget::parse(&self.database, self.database_password_file.as_deref()).map_err(|e| {
            let shown = DatabaseTarget::parse(&self.database, None)
                .map_or_else(|_| "an unreadable URL".to_string(), |t| t.redacted());
            config_error("CHUTEFLOW_DATABASE", &e.to_string(), shown)
        })
    }

    pub fn settings(&self) -> StoreSettings {
        StoreSettings {
            connections: self.db_connections,
            busy_timeout: Duration::from_secs_f64(self.db_busy_timeout_s),
        }
    }

    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        self.target()?;
        seconds(
            "CHUTEFLOW_DB_BUSY_TIMEOUT_S",
            self.db_busy_timeout_s,
            false,
            3600.0,
        )?;
        require(
            (1..=1000).contains(&self.db_connections),
            "CHUTEFLOW_DB_CONNECTIONS",
            "must be between 1 and 1000",
            self.db_connections,
        )
    }
}
