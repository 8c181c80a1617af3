//! The live processes that solve jobs: each registers itself, beats every few seconds, and
//! is listed while its heartbeat is fresh (`GET /workers`, `/health`).

use serde::Serialize;

use super::{Db, StorageError};

/// What a worker process says of itself.
#[derive(Debug, Clone)]
pub struct WorkerInfo {
    /// `host/pid/random`: unique across restarts and machines.
    pub id: String,
    pub host: String,
    pub pid: u32,
    pub version: String,
    pub cpu_level: String,
    /// `serve` (API and workers) or `worker`.
    pub role: String,
    /// Jobs it solves at once.
    pub slots: u32,
}

/// A live worker as listed.
#[derive(Debug, Clone, PartialEq, Serialize, sqlx::FromRow)]
pub struct WorkerRow {
    pub id: String,
    pub host: String,
    pub pid: i64,
    pub version: String,
    pub cpu_level: String,
    pub role: String,
    pub slots: i64,
    /// Jobs it held at its last heartbeat.
    pub jobs: i64,
    /// Seconds since its last heartbeat.
    pub heartbeat_age_s: f64,
    /// Seconds since it started.
    pub uptime_s: f64,
}

impl Db {
    /// Records a heartbeat of `worker` holding `jobs` jobs (registering it on the first).
    pub async fn worker_heartbeat(&self, w: &WorkerInfo, jobs: usize) -> Result<(), StorageError> {
        let clock = self.backend.now_epoch_s();
        let sql = format!(
            "INSERT INTO workers (id, host, pid, version, cpu_level, role, slots, jobs, started, heartbeat) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, {clock}, {clock}) \
             ON CONFLICT (id) DO UPDATE SET jobs = excluded.jobs, heartbeat = excluded.heartbeat"
        );
        sqlx::query(sqlx::AssertSqlSafe(sql))
            .bind(&w.id)
            .bind(&w.host)
            .bind(i64::from(w.pid))
            .bind(&w.version)
            .bind(&w.cpu_level)
            .bind(&w.role)
            .bind(i64::from(w.slots))
            .bind(jobs as i64)
            .execute(&self.pool)
            .await?;
        Ok(())
    }

    /// Removes a worker that stops (its jobs were requeued).
    pub async fn worker_gone(&self, id: &str) -> Result<(), StorageError> {
        sqlx::query("DELETE FROM workers WHERE id = $1")
            .bind(id)
            .execute(&self.pool)
            .await?;
        Ok(())
    }

    /// Workers whose last heartbeat is at most `fresh_s` old, oldest first; the stale rows
    /// of workers that vanished without a word are removed on the way.
    pub async fn live_workers(&self, fresh_s: f64) -> Result<Vec<WorkerRow>, StorageError> {
        let clock = self.backend.now_epoch_s();
        let sql = format!("DELETE FROM workers WHERE heartbeat < {clock} - $1 * 10");
        sqlx::query(sqlx::AssertSqlSafe(sql))
            .bind(fresh_s)
            .execute(&self.pool)
            .await?;
        let sql = format!(
            "SELECT id, host, pid, version, cpu_level, role, slots, jobs, \
             {clock} - heartbeat AS heartbeat_age_s, {clock} - started AS uptime_s \
             FROM workers WHERE heartbeat >= {clock} - $1 ORDER BY started, id"
        );
        Ok(sqlx::query_as(sqlx::AssertSqlSafe(sql))
            .bind(fresh_s)
            .fetch_all(&self.pool)
            .await?)
    }
}
