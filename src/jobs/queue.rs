//! One worker loop: claim the oldest queued job, run it on a solver thread beside its
//! writer task, and record how it ended.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use serde_json::json;
use tokio::sync::{mpsc, oneshot};
use tokio_util::sync::CancellationToken;

use super::worker::{self, Finished, JobRun, Outcome};
use super::writer::{StoreStats, Writer};
use super::{Shared, WorkerSettings};
use crate::scenario::Scenario;
use crate::storage::{Claimed, Completion, Db};

/// Messages in flight between a solver thread and its writer (each snapshot holds a copy
/// of the fields, so keep this small).
const CHANNEL_CAPACITY: usize = 2;
/// How often an idle worker looks for work it was not told about (another process).
const IDLE_POLL: Duration = Duration::from_secs(1);

pub(crate) struct WorkerLoop {
    pub number: usize,
    pub db: Db,
    pub settings: WorkerSettings,
    pub shared: Arc<Shared>,
    pub shutdown: CancellationToken,
}

impl WorkerLoop {
    pub async fn run(self) {
        tracing::debug!(worker = self.number, "worker started");
        while !self.shutdown.is_cancelled() {
            match self.db.claim_next_job().await {
                Ok(Some(claimed)) => self.run_job(claimed).await,
                Ok(None) => {
                    tokio::select! {
                        _ = self.shared.wake.notified() => {}
                        _ = tokio::time::sleep(IDLE_POLL) => {}
                        _ = self.shutdown.cancelled() => {}
                    }
                }
                Err(e) => {
                    tracing::error!(worker = self.number, error = %e, "claiming a job failed");
                    tokio::time::sleep(IDLE_POLL).await;
                }
            }
        }
        tracing::debug!(worker = self.number, "worker stopped");
    }

    async fn run_job(&self, claimed: Claimed) {
        let (id, seq) = (claimed.row.id.clone(), claimed.row.seq);
        tracing::info!(worker = self.number, job = %id, "job started");
        let cancel = self.shared.register(&id);
        if let Err(e) = self.execute(claimed, cancel).await {
            tracing::error!(job = %id, error = format!("{e:#}"), "job ended with an internal error");
            let message = format!("internal error: {e:#}");
            if let Err(e) = self.db.mark_failed(seq, &message).await {
                tracing::error!(job = %id, error = %e, "could not mark the job failed");
            }
        }
        self.shared.unregister(&id);
    }

    async fn execute(&self, claimed: Claimed, cancel: Arc<AtomicBool>) -> anyhow::Result<()> {
        let seq = claimed.row.seq;
        let db = &self.db;
        let scenario: Scenario = match serde_json::from_str(&claimed.scenario) {
            Ok(s) => s,
            Err(e) => {
                db.mark_failed(seq, &format!("the stored scenario is unreadable: {e}"))
                    .await?;
                return Ok(());
            }
        };
        let checkpoint = db.checkpoint(seq).await?;
        if checkpoint.is_none() {
            // Whatever a previous attempt stored before dying is stale: start clean.
            db.reset_job(seq).await?;
        }
        let (tx, rx) = mpsc::channel(CHANNEL_CAPACITY);
        let writer = Writer {
            db: self.db.clone(),
            seq,
            cancel: cancel.clone(),
            max_snapshots: self.settings.max_snapshots,
        };
        let writer = tokio::spawn(writer.run(rx));
        let job = JobRun {
            scenario,
            threads: self.settings.threads_per_job,
            checkpoint,
            cancel,
            shutdown: self.shutdown.clone(),
            tx,
            checkpoint_interval: self.settings.checkpoint_interval,
        };
        let (done_tx, done_rx) = oneshot::channel();
        std::thread::Builder::new()
            .name(format!("solver-{}", self.number))
            .spawn(move || {
                let _ = done_tx.send(worker::run(job));
            })?;
        let outcome = done_rx
            .await
            .unwrap_or_else(|_| Outcome::Failed("the solver thread vanished".into()));
        // The solver thread dropped its sender: the writer drains and ends.
        let stats = match writer.await? {
            Ok(stats) => stats,
            Err(e) => {
                db.mark_failed(seq, &format!("storing the job's outputs failed: {e:#}"))
                    .await?;
                return Ok(());
            }
        };
        match outcome {
            Outcome::Finished(done) => self.complete(seq, *done, stats).await?,
            Outcome::Cancelled => {
                // The row is already dismissed; remove what was stored meanwhile.
                db.reset_job(seq).await?;
                tracing::info!(job = %claimed.row.id, "job dismissed");
            }
            Outcome::Interrupted { time_s } => {
                let message = format!(
                    "interrupted by a server shutdown at t = {time_s:.3} s; queued to resume"
                );
                db.requeue(seq, &message).await?;
                tracing::info!(job = %claimed.row.id, time_s, "job checkpointed and requeued");
            }
            Outcome::Failed(message) => {
                tracing::warn!(job = %claimed.row.id, %message, "job failed");
                db.mark_failed(seq, &message).await?;
            }
        }
        Ok(())
    }

    async fn complete(&self, seq: i64, done: Finished, stats: StoreStats) -> anyhow::Result<()> {
        let mut result = serde_json::to_value(&done.result)?;
        result["storage"] = storage_report(&stats, done.handover_s, done.wall_s);
        let completion = Completion {
            result_json: result.to_string(),
            series: done.series,
            deposit: done.deposit,
            end_progress: done.progress,
        };
        if self.db.complete_job(seq, completion).await? {
            tracing::info!(
                seq,
                wall_s = done.wall_s,
                handover_s = done.handover_s,
                ?stats,
                "job successful"
            );
        } else {
            // Dismissed just before the end.
            self.db.reset_job(seq).await?;
        }
        Ok(())
    }
}

/// The `storage` group of a result: what storing snapshots and checkpoints cost.
fn storage_report(stats: &StoreStats, handover_s: f64, wall_s: f64) -> serde_json::Value {
    json!({
        "snapshots_stored": stats.snapshots_stored,
        "snapshot_bytes_stored": stats.snapshot_bytes_stored,
        "checkpoints_stored": stats.checkpoints_stored,
        "solver_wait_s": handover_s,
        "background_encode_s": stats.encode_s,
        "background_write_s": stats.write_s,
        "attempt_wall_s": wall_s,
        "solver_wait_fraction": if wall_s > 0.0 { handover_s / wall_s } else { 0.0 },
    })
}
