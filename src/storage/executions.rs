//! The execute request of a job beyond its inputs (how its results are presented, its
//! callback subscriber) and the callback bookkeeping.
//!
//! A subscriber is told of each status change once: [`Db::claim_notification`] moves the
//! row's `notified` status in SQL (`WHERE notified = ...`), so two pollers (or two server
//! processes) never send the same callback twice.

use sqlx::AnyConnection;

use super::rows::{JobRow, status_columns};
use super::{Db, StorageError};

/// A job whose subscriber has not been told of its current status.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct PendingNotification {
    #[sqlx(flatten)]
    pub row: JobRow,
    /// The status the subscriber was last told of.
    pub notified: String,
    /// The stored execute request (JSON).
    pub request: String,
}

/// Statuses after which nothing more is told.
const FINAL: [&str; 3] = ["successful", "failed", "dismissed"];

/// Stores a new job's execute request; `notify_from` is its status when it has a subscriber.
pub(super) async fn insert(
    conn: &mut AnyConnection,
    job_seq: i64,
    request_json: &str,
    notify_from: Option<&str>,
) -> sqlx::Result<()> {
    sqlx::query("INSERT INTO executions (job_seq, request, notified) VALUES ($1, $2, $3)")
        .bind(job_seq)
        .bind(request_json)
        .bind(notify_from)
        .execute(conn)
        .await?;
    Ok(())
}

impl Db {
    /// The stored execute request of a job (JSON), if it has one (jobs created before
    /// execute requests were stored have none).
    pub async fn execution(&self, job_seq: i64) -> Result<Option<String>, StorageError> {
        let row: Option<(String,)> =
            sqlx::query_as("SELECT request FROM executions WHERE job_seq = $1")
                .bind(job_seq)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.map(|(r,)| r))
    }

    /// Jobs whose status changed since their subscriber was last told, oldest first.
    pub async fn pending_notifications(&self) -> Result<Vec<PendingNotification>, StorageError> {
        sqlx::query_as(concat!(
            "SELECT ",
            status_columns!(),
            ", notified, request FROM jobs JOIN executions ON job_seq = seq \
             WHERE notified IS NOT NULL AND notified <> status ORDER BY seq"
        ))
        .fetch_all(&self.pool)
        .await
        .map_err(StorageError::from)
    }

    /// Records that the subscriber is being told of `status` (nothing more after a final
    /// one). `false` when another poller already claimed this change.
    pub async fn claim_notification(
        &self,
        job_seq: i64,
        from: &str,
        status: &str,
    ) -> Result<bool, StorageError> {
        let next = (!FINAL.contains(&status)).then_some(status);
        let done =
            sqlx::query("UPDATE executions SET notified = $1 WHERE job_seq = $2 AND notified = $3")
                .bind(next)
                .bind(job_seq)
                .bind(from)
                .execute(&self.pool)
                .await?;
        Ok(done.rows_affected() == 1)
    }
}
