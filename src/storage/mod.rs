//! Persistence behind one handle, [`Db`]: every operation the service needs is a whole
//! operation on it (insert a job, claim the next, store a snapshot with its samples, store
//! or read a checkpoint, complete a job, ...), so callers never see connections,
//! transactions, SQL or the at-rest encoding. That is the seam a second back end
//! (PostgreSQL) fills in.
//!
//! Today's back end is one SQLite file in WAL mode (sqlx, runtime-checked queries only):
//! readers (the API) never wait for the workers' writes, which are short transactions.
//! [`jobs`] holds the job rows and their state changes, [`blobs`] the field arrays
//! (snapshots, deposit, solid mask), the time-series samples and the checkpoints, [`studies`]
//! the studies and their members, [`executions`] the execute requests and their callback
//! bookkeeping, [`compress`] the zlib encoding of large blobs at rest, [`chunks`] the pieces
//! large blobs are stored and streamed in.

mod blobs;
mod checkpoints;
mod chunks;
mod compress;
mod executions;
mod jobs;
mod studies;

pub use blobs::{BlobKind, FIELD_NAMES, FieldBlob};
pub use executions::PendingNotification;
pub use jobs::{Claimed, Completion, JobFilter, JobRow, JobStatus, Lease, NewJob};
pub use studies::{MemberRow, NewMember, NewStudy, StudyRow};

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
        "the database {0} is in use by another chuteflow server (it holds the lock file {0}.lock); stop that server or choose another CHUTEFLOW_DATABASE"
    )]
    InUse(String),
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

impl StorageError {
    /// Whether the operation may succeed if retried later: a busy or locked database, a
    /// full disk, or no free connection. Writers retry these with backoff instead of
    /// failing the job.
    pub fn is_transient(&self) -> bool {
        match self {
            StorageError::Database(sqlx::Error::Database(e)) => e
                .code()
                .and_then(|c| c.parse::<i64>().ok())
                .is_some_and(|c| matches!(c & 0xff, SQLITE_BUSY | SQLITE_LOCKED | SQLITE_FULL)),
            StorageError::Database(sqlx::Error::PoolTimedOut) => true,
            _ => false,
        }
    }

    /// Whether retrying can help at all (not for unreadable data, nor a lost job).
    pub fn is_retryable(&self) -> bool {
        !matches!(self, StorageError::Corrupt(_) | StorageError::Lost(_))
    }
}

use std::path::Path;
use std::str::FromStr;
use std::sync::Arc;
use std::time::Duration;

use sqlx::SqlitePool;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};

/// The service's database.
#[derive(Debug, Clone)]
pub struct Db {
    pool: SqlitePool,
    /// The exclusive OS lock on `<database>.lock`, held while this handle lives.
    lock: Arc<std::fs::File>,
    /// The database file and its identity (device, inode) when it was opened.
    path: Arc<std::path::PathBuf>,
    identity: (u64, u64),
}

/// The (device, inode) of a file.
fn identity(path: &Path) -> std::io::Result<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    let m = std::fs::metadata(path)?;
    Ok((m.dev(), m.ino()))
}

/// Takes the exclusive OS file lock beside the database (`<database>.lock`, flock on Unix),
/// so that two servers never run jobs on one database: the second refuses to start. The OS
/// drops the lock when the process ends, however it ends.
fn lock_beside(path: &Path) -> Result<std::fs::File, StorageError> {
    let mut name = path.as_os_str().to_owned();
    name.push(".lock");
    let lock_path = std::path::PathBuf::from(name);
    let file_error = |error| StorageError::LockFile {
        path: lock_path.display().to_string(),
        error,
    };
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(file_error)?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => {
            Err(StorageError::InUse(path.display().to_string()))
        }
        Err(std::fs::TryLockError::Error(e)) => Err(file_error(e)),
    }
}

impl Db {
    /// Opens (creating if missing) and migrates the database file. A connection waits up to
    /// `busy_timeout` for another's write lock before the operation fails as transient.
    pub async fn open(
        path: &Path,
        connections: u32,
        busy_timeout: Duration,
    ) -> Result<Db, StorageError> {
        let lock = lock_beside(path)?;
        let options = SqliteConnectOptions::from_str("sqlite:")?
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Normal)
            .foreign_keys(true)
            .busy_timeout(busy_timeout);
        // Only this first connection may create the file; the pool's may not, so a database
        // deleted while the server runs fails loudly instead of coming back empty.
        {
            use sqlx::{ConnectOptions, Connection};
            let mut first = options.clone().connect().await?;
            sqlx::migrate!("./migrations").run(&mut first).await?;
            first.close().await?;
        }
        let identity =
            identity(path).map_err(|e| StorageError::Gone(format!("{} ({e})", path.display())))?;
        let pool = SqlitePoolOptions::new()
            .max_connections(connections.max(2))
            .min_connections(1)
            .acquire_timeout(Duration::from_secs(30))
            .connect_with(options.create_if_missing(false))
            .await?;
        Ok(Db {
            pool,
            lock: Arc::new(lock),
            path: Arc::new(path.to_path_buf()),
            identity,
        })
    }

    /// Fails with [`StorageError::Gone`] when the database file is no longer the one opened
    /// (deleted or replaced): connections already open would go on with the old file.
    pub fn check(&self) -> Result<(), StorageError> {
        match identity(&self.path) {
            Ok(id) if id == self.identity => Ok(()),
            _ => Err(StorageError::Gone(self.path.display().to_string())),
        }
    }

    /// Closes the pool (waits for connections to be returned) and releases the lock, so
    /// that a new server may open the database in this process.
    pub async fn close(&self) {
        self.pool.close().await;
        let _ = self.lock.unlock();
    }
}

/// Begins a write transaction. `BEGIN IMMEDIATE` takes the write lock up front, so a
/// transaction that reads before it writes waits (busy timeout) for other writers instead of
/// failing with SQLITE_BUSY when it upgrades its lock.
async fn write_tx(pool: &SqlitePool) -> sqlx::Result<sqlx::Transaction<'static, sqlx::Sqlite>> {
    pool.begin_with("BEGIN IMMEDIATE").await
}

/// Now as stored.
fn now() -> String {
    stamp(chrono::Utc::now())
}

/// A time as stored: RFC 3339 UTC with microseconds, so that text order is time order.
fn stamp(t: chrono::DateTime<chrono::Utc>) -> String {
    t.format("%Y-%m-%dT%H:%M:%S%.6fZ").to_string()
}
