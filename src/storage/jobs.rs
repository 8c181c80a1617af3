//! Job rows and their state changes.
//!
//! Status transitions are guarded in SQL (`WHERE status = ...`) so that a worker never
//! overwrites a dismissal and two workers never claim the same job.

use chrono::{DateTime, Utc};

use super::blobs::{self, BlobKind};
use super::checkpoints;
use super::executions;
use super::fence::Lease;
use super::packed::PackedFields;
use super::rows::{JobRow, status_columns};
use super::{Db, JobStatus, StorageError, now, stamp};
use crate::run::{FieldPatch, PeakReport, Progress, Sample};
use crate::solver::Fields;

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

/// What a successful run leaves behind.
pub struct Completion {
    pub result_json: String,
    pub series: Vec<Sample>,
    pub deposit: Fields,
    /// The deposit on each refinement patch's fine cells (empty on a uniform grid).
    pub deposit_patches: Vec<FieldPatch>,
    /// The peak fields, with each patch's ([`PeakReport::patches`]).
    pub peaks: PeakReport,
    pub end_progress: Progress,
    /// Cell updates solved since the last progress write.
    pub new_cell_steps: u64,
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
        let mut tx = self.write_tx().await?;
        let rows: Vec<JobRow> = sqlx::query_as(concat!(
            "INSERT INTO jobs (id, process_id, status, scenario, message, created, updated, end_time_s, owner) \
             SELECT $1, $2, 'accepted', $3, 'queued', $4, $4, $5, $7 \
             WHERE (SELECT COUNT(*) FROM jobs WHERE status = 'accepted' AND study_id IS NULL) < $6 \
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
            " FROM jobs WHERE id = $1"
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
        let statuses: Vec<&str> = filter.statuses.iter().map(|s| s.as_str()).collect();
        let processes = &filter.process_ids;
        // The fixed parameters are $1..$8; the status and process lists follow them.
        let in_list = |column: &str, first: usize, n: usize| match n {
            0 => String::new(),
            n => format!(" AND {column} IN ({})", super::sql::parameters(first, n)),
        };
        let status_in = in_list("status", 9, statuses.len());
        let process_in = in_list("process_id", 9 + statuses.len(), processes.len());
        // Durations: finished (or now, while running) minus started; jobs that never started
        // or are queued again have none and drop out when a duration bound is given.
        let duration = self
            .backend
            .seconds_between("COALESCE(finished, $5)", "started");
        let sql = format!(
            "SELECT {columns} FROM jobs WHERE ($1 IS NULL OR created >= $1) AND ($2 IS NULL OR created <= $2) \
              AND (($3 IS NULL AND $4 IS NULL) OR (started IS NOT NULL AND status <> 'accepted' \
                   AND {duration} BETWEEN COALESCE($3, 0) AND COALESCE($4, 1e300))) \
              AND ($6 IS NULL OR seq < $6) AND ($8 IS NULL OR owner = $8){status_in}{process_in} \
              ORDER BY seq DESC LIMIT $7",
            columns = status_columns!(),
        );
        let mut query = sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(filter.created_from.map(stamp))
            .bind(filter.created_to.map(stamp))
            .bind(filter.min_duration_s)
            .bind(filter.max_duration_s)
            .bind(now())
            .bind(before_seq)
            .bind(i64::from(limit))
            .bind(filter.owner.clone());
        for s in statuses {
            query = query.bind(s);
        }
        for p in processes {
            query = query.bind(p.clone());
        }
        query
            .fetch_all(&self.pool)
            .await
            .map_err(StorageError::from)
    }

    /// Jobs per status (statuses without jobs left out).
    pub async fn status_counts(&self) -> Result<Vec<(JobStatus, i64)>, StorageError> {
        Ok(
            sqlx::query_as("SELECT status, COUNT(*) FROM jobs GROUP BY status")
                .fetch_all(&self.pool)
                .await?,
        )
    }

    /// Cell updates solved for every job of the store so far (redone work after a lost
    /// lease included): a total that only grows, as jobs are never deleted.
    pub async fn cell_steps_total(&self) -> Result<u64, StorageError> {
        let (total,): (Option<i64>,) =
            sqlx::query_as("SELECT CAST(SUM(cell_steps) AS BIGINT) FROM jobs")
                .fetch_one(&self.pool)
                .await?;
        Ok(total.unwrap_or(0).max(0) as u64)
    }

    /// Queued jobs per group, the queue's unit of fairness: `single` for the single jobs,
    /// else the study's id.
    pub async fn queue_depths(&self) -> Result<Vec<(String, i64)>, StorageError> {
        Ok(sqlx::query_as(
            "SELECT COALESCE(study_id, 'single'), COUNT(*) FROM jobs WHERE status = 'accepted' \
             GROUP BY COALESCE(study_id, 'single') ORDER BY 1",
        )
        .fetch_all(&self.pool)
        .await?)
    }

    /// Numbers of queued and running jobs.
    pub async fn job_counts(&self) -> Result<(i64, i64), StorageError> {
        sqlx::query_as(
            "SELECT COALESCE(SUM(CASE WHEN status = 'accepted' THEN 1 ELSE 0 END), 0), \
             COALESCE(SUM(CASE WHEN status = 'running' THEN 1 ELSE 0 END), 0) FROM jobs \
             WHERE status IN ('accepted', 'running')",
        )
        .fetch_one(&self.pool)
        .await
        .map_err(StorageError::from)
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
            let deposit = PackedFields::pack(&packing.deposit, &packing.deposit_patches);
            (
                deposit,
                PackedFields::pack_peaks(&packing.peaks, &packing.deposit),
            )
        })
        .await?;
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        let t = now();
        let p = &c.end_progress;
        sqlx::query(
            "UPDATE jobs SET status = 'successful', message = 'finished', result = $1, finished = $2, updated = $3, \
             progress = 100, simulated_time_s = $4, step = $5, eta_s = 0, cell_steps_per_s = $6, lease = NULL, \
             cell_steps = cell_steps + $8 WHERE seq = $7",
        )
        .bind(&c.result_json)
        .bind(&t)
        .bind(&t)
        .bind(p.time_s)
        .bind(p.step as i64)
        .bind(p.cell_steps_per_s)
        .bind(seq)
        .bind(c.new_cell_steps as i64)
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
            sqlx::query_as("SELECT result FROM jobs WHERE seq = $1")
                .bind(seq)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.and_then(|(r,)| r))
    }

    /// The scenario JSON of a job.
    pub async fn job_scenario(&self, seq: i64) -> Result<Option<String>, StorageError> {
        let row: Option<(String,)> = sqlx::query_as("SELECT scenario FROM jobs WHERE seq = $1")
            .bind(seq)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|(s,)| s))
    }

    /// Dismisses a job: a queued or running one is marked dismissed (the worker stops it); a
    /// finished one is marked dismissed and its result, blobs and samples are removed.
    /// Returns the updated row, or `None` for an unknown job.
    pub async fn dismiss_job(&self, id: &str) -> Result<Option<JobRow>, StorageError> {
        let mut tx = self.write_tx().await?;
        let row: Option<(i64, JobStatus)> =
            sqlx::query_as("SELECT seq, status FROM jobs WHERE id = $1")
                .bind(id)
                .fetch_optional(&mut *tx)
                .await?;
        let Some((seq, status)) = row else {
            return Ok(None);
        };
        dismiss_in(&mut tx, seq, status).await?;
        let row = sqlx::query_as(concat!(
            "SELECT ",
            status_columns!(),
            " FROM jobs WHERE seq = $1"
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
    conn: &mut sqlx::AnyConnection,
    seq: i64,
    status: JobStatus,
) -> sqlx::Result<()> {
    let message = match status {
        JobStatus::Dismissed => return Ok(()),
        JobStatus::Accepted => "dismissed before it started",
        JobStatus::Running => "dismissed while running",
        JobStatus::Successful | JobStatus::Failed => "dismissed; its results were removed",
    };
    let t = now();
    sqlx::query(
        "UPDATE jobs SET status = 'dismissed', message = $1, result = NULL, eta_s = NULL, \
         finished = COALESCE(finished, $2), updated = $3, lease = NULL WHERE seq = $4",
    )
    .bind(message)
    .bind(&t)
    .bind(&t)
    .bind(seq)
    .execute(&mut *conn)
    .await?;
    blobs::delete_job_data(conn, seq).await
}
