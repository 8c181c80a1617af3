//! Job rows and their state changes.
//!
//! Status transitions are guarded in SQL (`WHERE status = ...`) so that a worker never
//! overwrites a dismissal and two workers never claim the same job.

use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};

use super::StorageError;
use super::blobs::{self, BlobKind, PackedFields};
use super::checkpoints;
use super::executions;
use super::{Db, now, stamp};
use crate::run::{PeakReport, Progress, Sample};
use crate::solver::Fields;

/// OGC API – Processes job status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    Accepted,
    Running,
    Successful,
    Failed,
    Dismissed,
}

impl JobStatus {
    pub const ALL: [JobStatus; 5] = [
        JobStatus::Accepted,
        JobStatus::Running,
        JobStatus::Successful,
        JobStatus::Failed,
        JobStatus::Dismissed,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Accepted => "accepted",
            JobStatus::Running => "running",
            JobStatus::Successful => "successful",
            JobStatus::Failed => "failed",
            JobStatus::Dismissed => "dismissed",
        }
    }

    pub fn parse(s: &str) -> Option<JobStatus> {
        JobStatus::ALL.into_iter().find(|st| st.as_str() == s)
    }
}

/// The status columns of a job (everything but the scenario and the result).
macro_rules! status_columns {
    () => {
        "seq, id, process_id, status, message, created, started, finished, updated, progress, \
         simulated_time_s, end_time_s, step, eta_s, cell_steps_per_s, resumed_from_s, study_id, \
         study_index, owner"
    };
}
pub(super) use status_columns;

/// A job's status row.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct JobRow {
    pub seq: i64,
    pub id: String,
    pub process_id: String,
    pub status: String,
    pub message: Option<String>,
    pub created: String,
    pub started: Option<String>,
    pub finished: Option<String>,
    pub updated: String,
    pub progress: f64,
    pub simulated_time_s: f64,
    pub end_time_s: f64,
    pub step: i64,
    pub eta_s: Option<f64>,
    pub cell_steps_per_s: Option<f64>,
    pub resumed_from_s: Option<f64>,
    /// The study this job is a member of, and its index there.
    pub study_id: Option<String>,
    pub study_index: Option<i64>,
    /// The client that submitted the job (a name of the tokens file), if a named one did.
    pub owner: Option<String>,
}

impl JobRow {
    pub fn status(&self) -> JobStatus {
        JobStatus::parse(&self.status).unwrap_or(JobStatus::Failed)
    }
}

/// A job to insert: its scenario and its execute request (JSON), and whether that names a
/// callback subscriber.
#[derive(Debug, Clone)]
pub struct NewJob<'a> {
    pub id: &'a str,
    pub process_id: &'a str,
    pub scenario_json: &'a str,
    pub end_time_s: f64,
    pub execution_json: &'a str,
    pub subscribed: bool,
    /// The submitting client, if named.
    pub owner: Option<&'a str>,
}

/// Which jobs a listing shows (OGC job-list parameters); empty lists and `None` filter
/// nothing. Durations are in seconds, bounds inclusive.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JobFilter {
    pub statuses: Vec<JobStatus>,
    pub process_ids: Vec<String>,
    pub created_from: Option<DateTime<Utc>>,
    pub created_to: Option<DateTime<Utc>>,
    pub min_duration_s: Option<f64>,
    pub max_duration_s: Option<f64>,
    /// Only the jobs of this owner (a client's own listing, or an admin's `owner=`).
    pub owner: Option<String>,
}

/// A job claimed by a worker: its row, scenario JSON and the worker's lease on it.
#[derive(Debug, Clone)]
pub struct Claimed {
    pub row: JobRow,
    pub scenario: String,
    pub lease: Lease,
}

/// A worker's hold on a running job: the row and the token its claim wrote. Every write of
/// the job's outputs and state checks the token (and `running`) in the same transaction and
/// fails with [`StorageError::Lost`] once the job was dismissed or claimed again.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lease {
    pub seq: i64,
    pub token: String,
}

impl Lease {
    /// Fails with [`StorageError::Lost`] unless the job is still running under this lease
    /// (call it inside the write's transaction).
    pub(super) async fn check(
        &self,
        conn: &mut sqlx::SqliteConnection,
    ) -> Result<(), StorageError> {
        let held: Option<(i64,)> = sqlx::query_as(
            "SELECT seq FROM jobs WHERE seq = ? AND status = 'running' AND lease = ?",
        )
        .bind(self.seq)
        .bind(&self.token)
        .fetch_optional(conn)
        .await?;
        held.map(drop).ok_or(StorageError::Lost(self.seq))
    }
}

/// What a successful run leaves behind.
pub struct Completion {
    pub result_json: String,
    pub series: Vec<Sample>,
    pub deposit: Fields,
    pub peaks: PeakReport,
    pub end_progress: Progress,
}

impl Db {
    /// Inserts a queued job and its execute request unless `max_queued` single jobs are
    /// already waiting (then `None`; study members have their own limit). `Some` means the
    /// row is committed: the insert runs in an explicit transaction whose commit error (disk
    /// full, ...) is returned, where an autocommit `INSERT … RETURNING` read for one row
    /// would drop it.
    pub async fn insert_job(
        &self,
        job: &NewJob<'_>,
        max_queued: usize,
    ) -> Result<Option<JobRow>, StorageError> {
        // A job stored in a deleted database file would be lost: refuse it.
        self.check()?;
        let t = now();
        let mut tx = super::write_tx(&self.pool).await?;
        let rows: Vec<JobRow> = sqlx::query_as(concat!(
            "INSERT INTO jobs (id, process_id, status, scenario, message, created, updated, end_time_s, owner) \
             SELECT ?1, ?2, 'accepted', ?3, 'queued', ?4, ?4, ?5, ?7 \
             WHERE (SELECT COUNT(*) FROM jobs WHERE status = 'accepted' AND study_id IS NULL) < ?6 \
             RETURNING ",
            status_columns!()
        ))
        .bind(job.id)
        .bind(job.process_id)
        .bind(job.scenario_json)
        .bind(&t)
        .bind(job.end_time_s)
        .bind(max_queued as i64)
        .bind(job.owner)
        .fetch_all(&mut *tx)
        .await?;
        let Some(row) = rows.into_iter().next() else {
            return Ok(None);
        };
        let notify_from = job.subscribed.then_some("accepted");
        executions::insert(&mut tx, row.seq, job.execution_json, notify_from).await?;
        tx.commit().await?;
        Ok(Some(row))
    }

    /// The status row of a job.
    pub async fn job(&self, id: &str) -> Result<Option<JobRow>, StorageError> {
        sqlx::query_as(concat!(
            "SELECT ",
            status_columns!(),
            " FROM jobs WHERE id = ?"
        ))
        .bind(id)
        .fetch_optional(&self.pool)
        .await
        .map_err(StorageError::from)
    }

    /// Jobs newest first that pass `filter`, starting below the cursor `before_seq`; at
    /// most `limit`.
    pub async fn list_jobs(
        &self,
        filter: &JobFilter,
        before_seq: Option<i64>,
        limit: u32,
    ) -> Result<Vec<JobRow>, StorageError> {
        let json_list = |items: Vec<&str>| {
            (!items.is_empty()).then(|| serde_json::Value::from(items).to_string())
        };
        let statuses = json_list(filter.statuses.iter().map(|s| s.as_str()).collect());
        let process_ids = json_list(filter.process_ids.iter().map(String::as_str).collect());
        let (min_s, max_s) = (filter.min_duration_s, filter.max_duration_s);
        // Durations: finished (or now, while running) minus started; jobs that never started
        // or are queued again have none and drop out when a duration bound is given.
        sqlx::query_as(concat!(
            "SELECT ",
            status_columns!(),
            " FROM jobs WHERE (?1 IS NULL OR status IN (SELECT value FROM json_each(?1))) \
              AND (?2 IS NULL OR process_id IN (SELECT value FROM json_each(?2))) \
              AND (?3 IS NULL OR created >= ?3) AND (?4 IS NULL OR created <= ?4) \
              AND ((?5 IS NULL AND ?6 IS NULL) OR (started IS NOT NULL AND status <> 'accepted' \
                   AND (julianday(COALESCE(finished, ?7)) - julianday(started)) * 86400.0 \
                       BETWEEN COALESCE(?5, 0) AND COALESCE(?6, 1e300))) \
              AND (?8 IS NULL OR seq < ?8) AND (?10 IS NULL OR owner = ?10) \
              ORDER BY seq DESC LIMIT ?9"
        ))
        .bind(statuses)
        .bind(process_ids)
        .bind(filter.created_from.map(stamp))
        .bind(filter.created_to.map(stamp))
        .bind(min_s)
        .bind(max_s)
        .bind(now())
        .bind(before_seq)
        .bind(i64::from(limit))
        .bind(filter.owner.as_deref())
        .fetch_all(&self.pool)
        .await
        .map_err(StorageError::from)
    }

    /// Numbers of queued and running jobs.
    pub async fn job_counts(&self) -> Result<(i64, i64), StorageError> {
        sqlx::query_as(
            "SELECT COALESCE(SUM(status = 'accepted'), 0), COALESCE(SUM(status = 'running'), 0) FROM jobs \
             WHERE status IN ('accepted', 'running')",
        )
        .fetch_one(&self.pool)
        .await
            .map_err(StorageError::from)
    }

    /// Atomically claims the next queued job and marks it running, in one transaction whose
    /// commit error is returned (a claim that did not land is never run). Fair between
    /// groups: the single jobs form one group and each study another; the group served least
    /// recently (its latest start is the oldest, or it has none) goes next, FIFO within a
    /// group. So a 300-member study and a single job submitted after it alternate, and
    /// studies take turns.
    pub async fn claim_next_job(&self) -> Result<Option<Claimed>, StorageError> {
        self.check()?;
        let t = now();
        let token = uuid::Uuid::new_v4().to_string();
        let mut tx = super::write_tx(&self.pool).await?;
        let rows: Vec<JobRow> = sqlx::query_as(concat!(
            "UPDATE jobs SET status = 'running', started = COALESCE(started, ?1), updated = ?1, message = 'running', lease = ?2 \
             WHERE seq = (SELECT j.seq FROM jobs j WHERE j.status = 'accepted' ORDER BY \
               (SELECT MAX(k.started) FROM jobs k \
                WHERE COALESCE(k.study_id, '') = COALESCE(j.study_id, '')), j.created, j.seq LIMIT 1) \
             RETURNING ",
            status_columns!()
        ))
        .bind(&t)
        .bind(&token)
        .fetch_all(&mut *tx)
        .await?;
        let Some(row) = rows.into_iter().next() else {
            tx.rollback().await?;
            return Ok(None);
        };
        let (scenario,): (String,) = sqlx::query_as("SELECT scenario FROM jobs WHERE seq = ?")
            .bind(row.seq)
            .fetch_one(&mut *tx)
            .await?;
        tx.commit().await?;
        let lease = Lease {
            seq: row.seq,
            token,
        };
        Ok(Some(Claimed {
            row,
            scenario,
            lease,
        }))
    }

    /// Records progress of a running job; `false` when the job is no longer held under
    /// `lease` (dismissed, or taken over).
    pub async fn record_progress(
        &self,
        lease: &Lease,
        p: &Progress,
        message: &str,
    ) -> Result<bool, StorageError> {
        let done = sqlx::query(
            "UPDATE jobs SET progress = ?, simulated_time_s = ?, step = ?, eta_s = ?, cell_steps_per_s = ?, \
             message = ?, updated = ? WHERE seq = ? AND status = 'running' AND lease = ?",
        )
        .bind(p.percent)
        .bind(p.time_s)
        .bind(p.step as i64)
        .bind(p.eta_s)
        .bind(p.cell_steps_per_s)
        .bind(message)
        .bind(now())
        .bind(lease.seq)
        .bind(&lease.token)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Notes that a running job resumed from a checkpoint at `time_s`.
    pub async fn record_resume(&self, lease: &Lease, time_s: f64) -> Result<(), StorageError> {
        sqlx::query("UPDATE jobs SET resumed_from_s = ?, updated = ? WHERE seq = ? AND lease = ?")
            .bind(time_s)
            .bind(now())
            .bind(lease.seq)
            .bind(&lease.token)
            .execute(&self.pool)
            .await?;
        Ok(())
    }

    /// Puts jobs left `running` (by a process that died or was stopped) back in the queue.
    pub async fn requeue_running(&self, message: &str) -> Result<u64, StorageError> {
        let done = sqlx::query(
            "UPDATE jobs SET status = 'accepted', message = ?, updated = ?, lease = NULL WHERE status = 'running'",
        )
        .bind(message)
        .bind(now())
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected())
    }

    /// Puts one running job back in the queue (shutdown, or a storage pause; its checkpoint
    /// stays).
    pub async fn requeue(&self, lease: &Lease, message: &str) -> Result<(), StorageError> {
        let mut tx = super::write_tx(&self.pool).await?;
        lease.check(&mut tx).await?;
        sqlx::query("UPDATE jobs SET status = 'accepted', message = ?, eta_s = NULL, updated = ?, lease = NULL WHERE seq = ?")
            .bind(message)
            .bind(now())
            .bind(lease.seq)
            .execute(&mut *tx)
            .await?;
        tx.commit().await?;
        Ok(())
    }

    /// Marks a running job failed with a message (its checkpoint is dropped).
    pub async fn mark_failed(&self, lease: &Lease, message: &str) -> Result<(), StorageError> {
        let mut tx = super::write_tx(&self.pool).await?;
        lease.check(&mut tx).await?;
        let t = now();
        sqlx::query("UPDATE jobs SET status = 'failed', message = ?, finished = ?, updated = ?, eta_s = NULL, lease = NULL WHERE seq = ?")
            .bind(message)
            .bind(&t)
            .bind(&t)
            .bind(lease.seq)
            .execute(&mut *tx)
            .await?;
        checkpoints::delete_checkpoint(&mut tx, lease.seq).await?;
        tx.commit().await.map_err(StorageError::from)
    }

    /// Commits the result, the time series and the deposit together with the status change.
    /// Fails with [`StorageError::Lost`] (and changes nothing) when the job is no longer
    /// held under `lease`.
    pub async fn complete_job(
        &self,
        lease: &Lease,
        c: std::sync::Arc<Completion>,
    ) -> Result<(), StorageError> {
        let seq = lease.seq;
        let samples = blobs::sample_rows(&c.series)?;
        let packing = c.clone();
        let (deposit, peaks) = tokio::task::spawn_blocking(move || {
            let deposit = PackedFields::pack(&packing.deposit);
            (
                deposit,
                PackedFields::pack_peaks(&packing.peaks, &packing.deposit),
            )
        })
        .await?;
        let mut tx = super::write_tx(&self.pool).await?;
        lease.check(&mut tx).await?;
        let t = now();
        let p = &c.end_progress;
        sqlx::query(
            "UPDATE jobs SET status = 'successful', message = 'finished', result = ?, finished = ?, updated = ?, \
             progress = 100, simulated_time_s = ?, step = ?, eta_s = 0, cell_steps_per_s = ?, lease = NULL \
             WHERE seq = ?",
        )
        .bind(&c.result_json)
        .bind(&t)
        .bind(&t)
        .bind(p.time_s)
        .bind(p.step as i64)
        .bind(p.cell_steps_per_s)
        .bind(seq)
        .execute(&mut *tx)
        .await?;
        blobs::replace_samples(&mut tx, seq, &samples).await?;
        deposit.write(&mut tx, seq, BlobKind::Deposit).await?;
        peaks.write(&mut tx, seq, BlobKind::Peak).await?;
        checkpoints::delete_checkpoint(&mut tx, seq).await?;
        tx.commit().await?;
        Ok(())
    }

    /// The result JSON of a job, if it has one.
    pub async fn job_result(&self, seq: i64) -> Result<Option<String>, StorageError> {
        let row: Option<(Option<String>,)> =
            sqlx::query_as("SELECT result FROM jobs WHERE seq = ?")
                .bind(seq)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.and_then(|(r,)| r))
    }

    /// The scenario JSON of a job.
    pub async fn job_scenario(&self, seq: i64) -> Result<Option<String>, StorageError> {
        let row: Option<(String,)> = sqlx::query_as("SELECT scenario FROM jobs WHERE seq = ?")
            .bind(seq)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|(s,)| s))
    }

    /// Dismisses a job: a queued or running one is marked dismissed (the worker stops it); a
    /// finished one is marked dismissed and its result, blobs and samples are removed.
    /// Returns the updated row, or `None` for an unknown job.
    pub async fn dismiss_job(&self, id: &str) -> Result<Option<JobRow>, StorageError> {
        let mut tx = super::write_tx(&self.pool).await?;
        let row: Option<(i64, String)> =
            sqlx::query_as("SELECT seq, status FROM jobs WHERE id = ?")
                .bind(id)
                .fetch_optional(&mut *tx)
                .await?;
        let Some((seq, status)) = row else {
            return Ok(None);
        };
        dismiss_in(&mut tx, seq, &status).await?;
        let row = sqlx::query_as(concat!(
            "SELECT ",
            status_columns!(),
            " FROM jobs WHERE seq = ?"
        ))
        .bind(seq)
        .fetch_one(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(Some(row))
    }
}

/// Dismisses job `seq` (now `status`) inside a transaction: a queued or running one is marked
/// dismissed (its worker stops it); a finished one also loses its result, blobs and samples.
pub(super) async fn dismiss_in(
    conn: &mut sqlx::SqliteConnection,
    seq: i64,
    status: &str,
) -> sqlx::Result<()> {
    if status == "dismissed" {
        return Ok(());
    }
    let t = now();
    let message = match status {
        "accepted" => "dismissed before it started",
        "running" => "dismissed while running",
        _ => "dismissed; its results were removed",
    };
    sqlx::query(
        "UPDATE jobs SET status = 'dismissed', message = ?, result = NULL, eta_s = NULL, \
         finished = COALESCE(finished, ?), updated = ?, lease = NULL WHERE seq = ?",
    )
    .bind(message)
    .bind(&t)
    .bind(&t)
    .bind(seq)
    .execute(&mut *conn)
    .await?;
    blobs::delete_job_data(conn, seq).await
}
