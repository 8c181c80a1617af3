//! Opening the database: which back end a setting names, the SQLite file's exclusive lock,
//! the connection pool, and migrations (run once, by whichever process gets there first,
//! under a lock; a schema newer than this binary is refused).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use sqlx::any::{AnyConnectOptions, AnyPoolOptions};
use sqlx::migrate::Migrator;
use sqlx::{ConnectOptions, Connection};

use super::{Backend, Db, StorageError};

static SQLITE_MIGRATIONS: Migrator = sqlx::migrate!("./migrations/sqlite");
static POSTGRES_MIGRATIONS: Migrator = sqlx::migrate!("./migrations/postgres");

/// Where the database is: `CHUTEFLOW_DATABASE` as a SQLite path (or `sqlite://path`) or a
/// `postgres://` / `postgresql://` URL.
#[derive(Clone, PartialEq, Eq)]
pub enum DatabaseTarget {
    Sqlite(PathBuf),
    /// The URL with its password (from the URL or the password file).
    Postgres(url::Url),
}

impl std::fmt::Debug for DatabaseTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.redacted())
    }
}

impl DatabaseTarget {
    /// Parses the setting; `password_file` (`CHUTEFLOW_DATABASE_PASSWORD_FILE`, for
    /// Kubernetes secrets) supplies a PostgreSQL password kept out of the URL.
    pub fn parse(setting: &str, password_file: Option<&Path>) -> Result<Self, StorageError> {
        let bad = |why: String| StorageError::Target(why);
        if setting.starts_with("postgres://") || setting.starts_with("postgresql://") {
            let mut url =
                url::Url::parse(setting).map_err(|e| bad(format!("not a PostgreSQL URL ({e})")))?;
            if let Some(file) = password_file {
                let password = std::fs::read_to_string(file).map_err(|e| {
                    bad(format!(
                        "reading the password file {} (CHUTEFLOW_DATABASE_PASSWORD_FILE): {e}",
                        file.display()
                    ))
                })?;
                url.set_password(Some(password.trim_end_matches(['\n', '\r'])))
                    .map_err(|()| bad("this URL cannot carry a password".into()))?;
            }
            return Ok(DatabaseTarget::Postgres(url));
        }
        if password_file.is_some() {
            return Err(bad(
                "CHUTEFLOW_DATABASE_PASSWORD_FILE is for a postgres:// database only".into(),
            ));
        }
        let path = setting.strip_prefix("sqlite://").unwrap_or(setting);
        if path.is_empty() {
            return Err(bad("an empty SQLite path".into()));
        }
        Ok(DatabaseTarget::Sqlite(PathBuf::from(path)))
    }

    pub fn backend(&self) -> Backend {
        match self {
            DatabaseTarget::Sqlite(_) => Backend::Sqlite,
            DatabaseTarget::Postgres(_) => Backend::Postgres,
        }
    }

    /// The setting for logs and `/health`: never the password.
    pub fn redacted(&self) -> String {
        match self {
            DatabaseTarget::Sqlite(path) => path.display().to_string(),
            DatabaseTarget::Postgres(url) => {
                let mut shown = url.clone();
                if shown.password().is_some() {
                    let _ = shown.set_password(Some("***"));
                }
                shown.to_string()
            }
        }
    }
}

/// How the pool behaves.
#[derive(Debug, Clone, Copy)]
pub struct StoreSettings {
    /// Connections in the pool.
    pub connections: u32,
    /// SQLite: how long a connection waits for another's write lock before the operation
    /// fails as transient.
    pub busy_timeout: Duration,
}

/// The SQLite file a server holds: an exclusive OS lock (flock) on the database file itself,
/// taken after resolving its real path, so that no second name (a symbolic or hard link)
/// gets round it; and its identity (device, inode), to notice a file deleted or replaced
/// under the server. The OS drops the lock when the process ends, however it ends.
#[derive(Debug)]
pub(super) struct LockedFile {
    file: std::fs::File,
    pub(super) path: PathBuf,
    identity: (u64, u64),
}

/// The (device, inode) of a file.
fn identity(path: &Path) -> std::io::Result<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    let m = std::fs::metadata(path)?;
    Ok((m.dev(), m.ino()))
}

impl LockedFile {
    /// Creates the file if missing and locks it (SQLite's own locks are POSIX record locks,
    /// which flock does not touch). Fails with [`StorageError::InUse`] while another process
    /// holds it, by whatever name.
    fn take(path: &Path) -> Result<LockedFile, StorageError> {
        let file_error = |error| StorageError::LockFile {
            path: path.display().to_string(),
            error,
        };
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(path)
            .map_err(file_error)?;
        let real = std::fs::canonicalize(path).map_err(file_error)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(StorageError::InUse(real.display().to_string()));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(file_error(e)),
        }
        let identity = identity(&real).map_err(file_error)?;
        Ok(LockedFile {
            file,
            path: real,
            identity,
        })
    }

    pub(super) fn check(&self) -> Result<(), StorageError> {
        match identity(&self.path) {
            Ok(id) if id == self.identity => Ok(()),
            _ => Err(StorageError::Gone(self.path.display().to_string())),
        }
    }

    pub(super) fn unlock(&self) {
        let _ = self.file.unlock();
    }
}

impl Db {
    /// Opens and migrates the database named by `target`.
    pub async fn open(
        target: &DatabaseTarget,
        settings: StoreSettings,
    ) -> Result<Db, StorageError> {
        sqlx::any::install_default_drivers();
        match target {
            DatabaseTarget::Sqlite(path) => open_sqlite(path, settings).await,
            DatabaseTarget::Postgres(url) => open_postgres(url, settings).await,
        }
    }
}

async fn open_sqlite(path: &Path, settings: StoreSettings) -> Result<Db, StorageError> {
    let file = LockedFile::take(path)?;
    // The file exists (the lock created it): connections open it read-write and never
    // create it, so a database deleted while the server runs fails loudly instead of
    // coming back empty.
    let url = sqlx::sqlite::SqliteConnectOptions::new()
        .filename(&file.path)
        .create_if_missing(false)
        .to_url_lossy();
    let options = AnyConnectOptions::from_url(&url)?;
    let busy_ms = settings.busy_timeout.as_millis().min(i32::MAX as u128);
    let pragmas: Arc<[String]> = Arc::from(vec![
        "PRAGMA journal_mode = WAL".to_string(),
        "PRAGMA synchronous = NORMAL".to_string(),
        "PRAGMA foreign_keys = ON".to_string(),
        format!("PRAGMA busy_timeout = {busy_ms}"),
    ]);
    let mut first = options.connect().await?;
    for pragma in pragmas.iter() {
        sqlx::query(sqlx::AssertSqlSafe(pragma.clone()))
            .execute(&mut first)
            .await?;
    }
    migrate(
        &mut first,
        &SQLITE_MIGRATIONS,
        &file.path.display().to_string(),
    )
    .await?;
    first.close().await?;
    let pool = AnyPoolOptions::new()
        .max_connections(settings.connections.max(2))
        .min_connections(1)
        .acquire_timeout(Duration::from_secs(30))
        .after_connect(move |conn, _meta| {
            let pragmas = pragmas.clone();
            Box::pin(async move {
                for pragma in pragmas.iter() {
                    sqlx::query(sqlx::AssertSqlSafe(pragma.clone()))
                        .execute(&mut *conn)
                        .await?;
                }
                Ok(())
            })
        })
        .connect_with(options)
        .await?;
    Ok(Db {
        pool,
        backend: Backend::Sqlite,
        file: Some(Arc::new(file)),
    })
}

async fn open_postgres(url: &url::Url, settings: StoreSettings) -> Result<Db, StorageError> {
    let options = AnyConnectOptions::from_url(url)?;
    let shown = DatabaseTarget::Postgres(url.clone()).redacted();
    let mut first = options.connect().await?;
    migrate(&mut first, &POSTGRES_MIGRATIONS, &shown).await?;
    first.close().await?;
    let pool = AnyPoolOptions::new()
        .max_connections(settings.connections.max(2))
        .min_connections(1)
        .acquire_timeout(Duration::from_secs(30))
        .connect_with(options)
        .await?;
    Ok(Db {
        pool,
        backend: Backend::Postgres,
        file: None,
    })
}

/// Runs the migrations this binary has and the database lacks. sqlx's migrator holds a
/// database lock meanwhile on PostgreSQL (an advisory lock), so processes that start
/// together migrate once; on SQLite the file lock already excludes every other process.
/// A database migrated by a newer chuteflow is refused, naming both versions.
async fn migrate(
    conn: &mut sqlx::AnyConnection,
    migrator: &Migrator,
    shown: &str,
) -> Result<(), StorageError> {
    let known = migrator.iter().map(|m| m.version).max().unwrap_or(0);
    let applied: Option<(Option<i64>,)> =
        sqlx::query_as("SELECT MAX(version) FROM _sqlx_migrations WHERE success = TRUE")
            .fetch_optional(&mut *conn)
            .await
            .unwrap_or(None);
    if let Some((Some(version),)) = applied
        && version > known
    {
        return Err(StorageError::Schema(format!(
            "the database {shown} has schema version {version}, newer than this chuteflow \
             ({}) knows (version {known}): run the chuteflow version that migrated it or a newer \
             one, or point CHUTEFLOW_DATABASE at another database",
            env!("CARGO_PKG_VERSION")
        )));
    }
    migrator.run(conn).await?;
    Ok(())
}
