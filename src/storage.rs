//! Persistence behind one handle, [`Db`]: every operation the service needs is a whole
//! operation on it (insert a job, claim the next, store a snapshot with its samples, store
//! or read a checkpoint, complete a job, ...), so callers never see connections,
//! transactions, SQL or the at-rest encoding. That is the seam a second back end
//! (PostgreSQL) fills in.
//!
//! Two back ends behind the same operations ([`open`]): one SQLite file in WAL mode, the
//! embedded default (readers never wait for the workers' short write transactions; one
//! server per file, held by an OS lock), and PostgreSQL (`postgres://…`), the store and queue
//! that any number of API and worker processes share. Both go through sqlx's `Any` driver
//! with runtime-checked queries, so one SQL text (`$N` parameters, which SQLite reads too)
//! serves both; the few phrases that differ live in [`sql`]. [`leases`] holds claiming and
//! the leases that fence a worker's writes, [`workers`] the live processes.
//! [`jobs`] holds the job rows and their state changes, [`blobs`] the field arrays
//! (snapshots, deposit, solid mask), the time-series samples and the checkpoints, [`studies`]
//! the studies and their members, [`executions`] the execute requests and their callback
//! bookkeeping, [`compress`] the zlib encoding of large blobs at rest, [`chunks`] the pieces
//! large blobs are stored and streamed in.

mod blobs;
mod checkpoints;
mod chunks;
mod compress;
mod copy;
mod executions;
mod fence;
mod jobs;
mod leases;
mod open;
mod packed;
mod rows;
mod snapshots;
mod sql;
mod status;
mod studies;
#[cfg(test)]
mod tests;
mod workers;

pub use blobs::{BlobKind, FIELD_NAMES, FieldBlob, FieldStream};
pub use executions::PendingNotification;
pub use fence::Lease;
pub use jobs::{Completion, JobFilter, NewJob};
pub use leases::{Claimed, LeaseSettings};
pub use open::{DatabaseTarget, StoreSettings};
pub use packed::patch_field;
pub use rows::JobRow;
pub use sql::Backend;
pub use status::JobStatus;
pub use studies::{MemberRow, NewMember, NewStudy, StudyRow};
pub use workers::WorkerInfo;

/// What storage operations fail with.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    #[error("{0}")]
    Database(#[from] sqlx::Error),
    #[error("migrating the database: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    #[error("stored data is unreadable: {0}")]
    Corrupt(String),
    #[error("job {0} is no longer held by this worker (dismissed, or claimed again)")]
    Lost(i64),
    #[error(
        "the database {0} is in use by another chuteflow server (it holds an exclusive lock on that file, whatever name it was opened by); stop that server or choose another CHUTEFLOW_DATABASE"
    )]
    InUse(String),
    #[error("{0}")]
    Schema(String),
    #[error("the database setting: {0}")]
    Target(String),
    #[error("the database file {0} was deleted or replaced while the server runs; restart it")]
    Gone(String),
    #[error("the lock file {path}: {error}")]
    LockFile { path: String, error: std::io::Error },
    #[error("a storage task failed: {0}")]
    Task(#[from] tokio::task::JoinError),
}

/// SQLite primary result codes that pass: the database is busy or locked by another
/// connection, or the disk (or the database's size limit) is full.
const SQLITE_BUSY: i64 = 5;
const SQLITE_LOCKED: i64 = 6;
const SQLITE_FULL: i64 = 13;
/// PostgreSQL SQLSTATE classes and codes that pass: a lost or refused connection (08),
/// serialization failure and deadlock (40001, 40P01), insufficient resources such as a full
/// disk (53), the server shutting down or restarting (57P01-57P03), lock not available
/// (55P03).
fn postgres_transient(state: &str) -> bool {
    state.starts_with("08")
        || state.starts_with("53")
        || matches!(
            state,
            "40001" | "40P01" | "55P03" | "57P01" | "57P02" | "57P03"
        )
}

impl StorageError {
    /// Whether the operation may succeed if retried later: a busy or locked database, a
    /// full disk, or no free connection. Writers retry these with backoff instead of
    /// failing the job.
    pub fn is_transient(&self) -> bool {
        match self {
            StorageError::Database(sqlx::Error::Database(e)) => {
                e.code().is_some_and(|c| match c.parse::<i64>() {
                    Ok(c) => matches!(c & 0xff, SQLITE_BUSY | SQLITE_LOCKED | SQLITE_FULL),
                    Err(_) => postgres_transient(&c),
                })
            }
            StorageError::Database(
                sqlx::Error::PoolTimedOut | sqlx::Error::Io(_) | sqlx::Error::Tls(_),
            ) => true,
            _ => false,
        }
    }

    /// Whether retrying can help at all (not for unreadable data, nor a lost job).
    pub fn is_retryable(&self) -> bool {
        !matches!(self, StorageError::Corrupt(_) | StorageError::Lost(_))
    }
}

use std::sync::Arc;

use sqlx::AnyPool;

/// The service's database.
#[derive(Debug, Clone)]
pub struct Db {
    pool: AnyPool,
    backend: Backend,
    /// The SQLite file this handle holds locked, and its identity; `None` on PostgreSQL.
    file: Option<Arc<open::LockedFile>>,
}

impl Db {
    /// Which back end this is.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// The SQLite file (its real path); `None` on PostgreSQL.
    pub fn file_path(&self) -> Option<&std::path::Path> {
        self.file.as_deref().map(|f| f.path.as_path())
    }

    /// Fails with [`StorageError::Gone`] when the SQLite file is no longer the one opened
    /// (deleted or replaced): connections already open would go on with the old file.
    pub fn check(&self) -> Result<(), StorageError> {
        self.file.as_ref().map_or(Ok(()), |f| f.check())
    }

    /// Closes the pool (waits for connections to be returned) and releases the file lock,
    /// so that a new server may open the database in this process.
    pub async fn close(&self) {
        self.pool.close().await;
        if let Some(f) = &self.file {
            f.unlock();
        }
    }

    /// Begins a write transaction ([`Backend::begin_write`]).
    async fn write_tx(&self) -> sqlx::Result<sqlx::Transaction<'static, sqlx::Any>> {
        self.pool.begin_with(self.backend.begin_write()).await
    }
}

/// Now as stored.
fn now() -> String {
    stamp(chrono::Utc::now())
}

/// A time as stored: RFC 3339 UTC with microseconds, so that text order is time order.
fn stamp(t: chrono::DateTime<chrono::Utc>) -> String {
    t.format("%Y-%m-%dT%H:%M:%S%.6fZ").to_string()
}
