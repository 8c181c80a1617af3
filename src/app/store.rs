//! Opening the store at start-up, for `serve` and `worker` alike: a database that cannot be
//! reached yet (PostgreSQL still starting, a network cut) is retried with backoff and said
//! so in the log; a setting or a schema that cannot work fails at once. A SQLite server then
//! requeues the jobs a previous process left running (it holds the file's exclusive lock, so
//! none can still be solving); on PostgreSQL other workers may be alive, and jobs whose
//! worker was lost are claimed again once their lease expires.

use std::time::Duration;

use anyhow::Context;
use tokio_util::sync::CancellationToken;

use crate::config::StoreArgs;
use crate::storage::{Backend, Db};

/// Longest wait between two attempts to reach the database.
const MAX_BACKOFF: Duration = Duration::from_secs(30);

/// Opens and migrates the store named by `args`, retrying a database that cannot be reached
/// until `stop` is cancelled.
pub(crate) async fn open(args: &StoreArgs, stop: &CancellationToken) -> anyhow::Result<Db> {
    let target = args.target()?;
    let shown = target.redacted();
    let mut backoff = Duration::from_millis(500);
    let db = loop {
        match Db::open(&target, args.settings()).await {
            Ok(db) => break db,
            Err(e) if e.is_transient() && target.backend() == Backend::Postgres => {
                tracing::warn!(database = %shown, error = %e, retry_in_s = backoff.as_secs_f64(),
                    "cannot reach the database; retrying");
                tokio::select! {
                    _ = tokio::time::sleep(backoff) => {}
                    _ = stop.cancelled() => anyhow::bail!("stopped while waiting for the database {shown}"),
                }
                backoff = (backoff * 2).min(MAX_BACKOFF);
            }
            Err(e) => {
                return Err(e).with_context(|| {
                    format!("opening the database {shown} (CHUTEFLOW_DATABASE, --database)")
                });
            }
        }
    };
    tracing::info!(database = %shown, backend = db.backend().name(), "database open");
    if db.backend() == Backend::Sqlite {
        let requeued = db
            .requeue_running("requeued after a server restart")
            .await?;
        if requeued > 0 {
            tracing::info!(
                requeued,
                "jobs left running by a previous process were requeued"
            );
        }
    }
    Ok(db)
}
