//! `chuteflow copy-store`: which store to copy from and which into.

use std::path::{Path, PathBuf};

use crate::storage::DatabaseTarget;

/// Copies every study and job (with their fields, samples and checkpoints) from one store
/// into another, e.g. from the embedded SQLite file to a PostgreSQL that several machines
/// share. Idempotent: what the target has already is left as it is and counted.
#[derive(Debug, Clone, clap::Args)]
pub struct CopyStoreArgs {
    /// The store to copy from: a SQLite file (`path` or `sqlite://path`) or a PostgreSQL URL.
    /// A SQLite store must not be in use by a server (its lock refuses the copy then); it
    /// is migrated to this binary's schema first, as a server would.
    #[arg(long)]
    pub from: String,
    /// A file holding the password of the `--from` PostgreSQL.
    #[arg(long)]
    pub from_password_file: Option<PathBuf>,
    /// The store to copy into (created and migrated if new), in the same forms.
    #[arg(long)]
    pub to: String,
    /// A file holding the password of the `--to` PostgreSQL.
    #[arg(long, env = "CHUTEFLOW_DATABASE_PASSWORD_FILE")]
    pub to_password_file: Option<PathBuf>,
}

impl CopyStoreArgs {
    /// The two stores, (from, to), their password files read.
    pub fn targets(&self) -> anyhow::Result<(DatabaseTarget, DatabaseTarget)> {
        let parse = |flag: &str, setting: &str, password: Option<&Path>| {
            DatabaseTarget::parse(setting, password).map_err(|e| {
                let shown = DatabaseTarget::parse(setting, None)
                    .map_or_else(|_| "an unreadable URL".to_string(), |t| t.redacted());
                anyhow::anyhow!("{flag} {shown}: {e}")
            })
        };
        let from = parse("--from", &self.from, self.from_password_file.as_deref())?;
        let to = parse("--to", &self.to, self.to_password_file.as_deref())?;
        anyhow::ensure!(
            from.redacted() != to.redacted(),
            "--to names the same store as --from ({})",
            to.redacted()
        );
        Ok((from, to))
    }
}
