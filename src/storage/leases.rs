//! The queue's contract in one place: claiming, leases and fencing.
//!
//! - **Claim.** [`Db::claim_next_job`] marks the next eligible job running in one
//!   transaction: a queued job, or a running one whose lease has expired (its worker was
//!   killed, lost its machine or network, or was paused past the lease). Fair between
//!   groups: the single jobs form one group and each study another; the group served least
//!   recently goes next (one never served first: `''` sorts before every time, where NULL
//!   would sort first on SQLite and last on PostgreSQL), FIFO within a group. On PostgreSQL competing workers skip each
//!   other's candidate rows (`FOR UPDATE SKIP LOCKED`); on SQLite writers are serialised.
//! - **Lease.** A claim writes a fresh token and an expiry (`lease_expires`, database clock);
//!   the holder renews it ([`Db::renew_lease`], and with every progress write) well before
//!   it expires. A job whose lease expired [`LeaseSettings::max_lost_leases`] times is failed
//!   with a message naming its workers instead of being claimed again.
//! - **Fencing.** Every write of a running job's state and outputs checks the token and
//!   `running` in the same transaction ([`Lease::check`]) and fails with
//!   [`StorageError::Lost`] once the job was dismissed or claimed by another worker, so a
//!   worker that wakes up after its lease expired writes nothing more.

use std::time::Duration;

use super::fence::Lease;
use super::rows::{JobRow, status_columns};
use super::{Db, StorageError, checkpoints, now};
use crate::run::Progress;

/// How leases behave: how long one lasts, how often its holder renews it, and how many
/// lost leases make a job fail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeaseSettings {
    pub lease: Duration,
    pub renew: Duration,
    pub max_lost_leases: u32,
}

impl Default for LeaseSettings {
    /// 30 s leases renewed every 5 s; a job whose worker is lost 3 times fails.
    fn default() -> Self {
        LeaseSettings {
            lease: Duration::from_secs(30),
            renew: Duration::from_secs(5),
            max_lost_leases: 3,
        }
    }
}

/// A job claimed by a worker: its row, scenario JSON and the worker's lease on it.
#[derive(Debug, Clone)]
pub struct Claimed {
    pub row: JobRow,
    pub scenario: String,
    pub lease: Lease,
}

impl Db {
    /// Atomically claims the next eligible job for `worker` (`host/pid`) and marks it
    /// running, in one transaction whose commit error is returned (a claim that did not land
    /// is never run). Jobs whose lease expired too often are failed first.
    pub async fn claim_next_job(
        &self,
        worker: &str,
        settings: &LeaseSettings,
    ) -> Result<Option<Claimed>, StorageError> {
        self.check()?;
        self.fail_lost_jobs(settings).await?;
        let t = now();
        let token = uuid::Uuid::new_v4().to_string();
        let clock = self.backend.now_epoch_s();
        // Queued, or running under a lease that has expired; `t` names the table.
        let eligible = |t: &str| {
            format!(
                "({t}status = 'accepted' OR ({t}status = 'running' AND {t}lease_expires < {clock}))"
            )
        };
        let sql = format!(
            "UPDATE jobs SET status = 'running', started = COALESCE(started, $1), updated = $1, \
             message = 'running', lease = $2, lease_expires = {clock} + $3, attempts = attempts + 1, \
             lost_leases = lost_leases + CASE WHEN status = 'running' THEN 1 ELSE 0 END, \
             worker = $4, attempt_workers = COALESCE(attempt_workers || ', ', '') || $4 \
             WHERE seq = (SELECT j.seq FROM jobs j WHERE {eligible_j} ORDER BY \
               COALESCE((SELECT MAX(k.started) FROM jobs k \
                WHERE COALESCE(k.study_id, '') = COALESCE(j.study_id, '')), ''), j.created, j.seq \
               LIMIT 1{skip}) AND {eligible_here} \
             RETURNING {columns}",
            eligible_j = eligible("j."),
            eligible_here = eligible(""),
            skip = self.backend.skip_locked(),
            columns = status_columns!(),
        );
        let mut tx = self.write_tx().await?;
        let rows: Vec<JobRow> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(&t)
            .bind(&token)
            .bind(settings.lease.as_secs_f64())
            .bind(worker)
            .fetch_all(&mut *tx)
            .await?;
        let Some(row) = rows.into_iter().next() else {
            tx.rollback().await?;
            return Ok(None);
        };
        let (scenario,): (String,) = sqlx::query_as("SELECT scenario FROM jobs WHERE seq = $1")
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

    /// Fails the running jobs whose lease expired and whose workers were lost
    /// `max_lost_leases` times already (counting this expiry), naming them.
    async fn fail_lost_jobs(&self, settings: &LeaseSettings) -> Result<(), StorageError> {
        let clock = self.backend.now_epoch_s();
        let sql = format!(
            "SELECT seq FROM jobs WHERE status = 'running' AND lease_expires < {clock} \
             AND lost_leases + 1 >= $1"
        );
        let lost: Vec<(i64,)> = sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(i64::from(settings.max_lost_leases))
            .fetch_all(&self.pool)
            .await?;
        for (seq,) in lost {
            let mut tx = self.write_tx().await?;
            let t = now();
            let sql = format!(
                "UPDATE jobs SET status = 'failed', finished = $1, updated = $1, eta_s = NULL, \
                 lease = NULL, lost_leases = lost_leases + 1, \
                 message = 'failed: its worker was lost ' || (lost_leases + 1) || ' times (attempts by ' \
                 || COALESCE(attempt_workers, 'unknown workers') || '); it is not tried again' \
                 WHERE seq = $2 AND status = 'running' AND lease_expires < {clock}"
            );
            let done = sqlx::query(sqlx::AssertSqlSafe(sql))
                .bind(&t)
                .bind(seq)
                .execute(&mut *tx)
                .await?;
            if done.rows_affected() == 1 {
                checkpoints::delete_checkpoint(&mut tx, seq).await?;
                tracing::warn!(seq, "job failed: its workers were lost too often");
            }
            tx.commit().await?;
        }
        Ok(())
    }

    /// Extends the lease of a running job by the lease length; `false` when it is no
    /// longer held under `lease` (dismissed, or taken over).
    pub async fn renew_lease(
        &self,
        lease: &Lease,
        settings: &LeaseSettings,
    ) -> Result<bool, StorageError> {
        let sql = format!(
            "UPDATE jobs SET lease_expires = {} + $1 WHERE seq = $2 AND status = 'running' AND lease = $3",
            self.backend.now_epoch_s()
        );
        let done = sqlx::query(sqlx::AssertSqlSafe(sql))
            .bind(settings.lease.as_secs_f64())
            .bind(lease.seq)
            .bind(&lease.token)
            .execute(&self.pool)
            .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Records progress of a running job and `new_cell_steps` more cell updates solved;
    /// `false` when the job is no longer held under `lease` (dismissed, or taken over).
    pub async fn record_progress(
        &self,
        lease: &Lease,
        p: &Progress,
        new_cell_steps: u64,
        message: &str,
    ) -> Result<bool, StorageError> {
        let done = sqlx::query(
            "UPDATE jobs SET progress = $1, simulated_time_s = $2, step = $3, eta_s = $4, cell_steps_per_s = $5, \
             message = $6, updated = $7, cell_steps = cell_steps + $10 \
             WHERE seq = $8 AND status = 'running' AND lease = $9",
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
        .bind(new_cell_steps as i64)
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    /// Notes that a running job resumed from a checkpoint at `time_s`.
    pub async fn record_resume(&self, lease: &Lease, time_s: f64) -> Result<(), StorageError> {
        sqlx::query(
            "UPDATE jobs SET resumed_from_s = $1, updated = $2 WHERE seq = $3 AND lease = $4",
        )
        .bind(time_s)
        .bind(now())
        .bind(lease.seq)
        .bind(&lease.token)
        .execute(&self.pool)
        .await?;
        Ok(())
    }

    /// Puts every job left `running` back in the queue at once. Only for a SQLite server at
    /// start-up, which holds the file's exclusive lock (no other process can be solving);
    /// on PostgreSQL other workers may be alive, and expired leases are claimed instead.
    pub async fn requeue_running(&self, message: &str) -> Result<u64, StorageError> {
        let done = sqlx::query(
            "UPDATE jobs SET status = 'accepted', message = $1, updated = $2, lease = NULL, \
             lease_expires = NULL WHERE status = 'running'",
        )
        .bind(message)
        .bind(now())
        .execute(&self.pool)
        .await?;
        Ok(done.rows_affected())
    }

    /// Puts one running job back in the queue at once (shutdown, or a storage pause; its
    /// checkpoint stays).
    pub async fn requeue(&self, lease: &Lease, message: &str) -> Result<(), StorageError> {
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        sqlx::query(
            "UPDATE jobs SET status = 'accepted', message = $1, eta_s = NULL, updated = $2, \
             lease = NULL, lease_expires = NULL WHERE seq = $3",
        )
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
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        let t = now();
        sqlx::query(
            "UPDATE jobs SET status = 'failed', message = $1, finished = $2, updated = $2, \
             eta_s = NULL, lease = NULL WHERE seq = $3",
        )
        .bind(message)
        .bind(&t)
        .bind(lease.seq)
        .execute(&mut *tx)
        .await?;
        checkpoints::delete_checkpoint(&mut tx, lease.seq).await?;
        tx.commit().await.map_err(StorageError::from)
    }
}
