//! One worker loop: claim the oldest queued job, run it on a solver thread beside its
//! writer task, and record how it ended. Storage that keeps failing (past the retry
//! budget) pauses the job: it goes back to the queue with its last checkpoint instead of
//! failing, and the worker waits a moment before claiming again.

use std::future::Future;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use serde_json::json;
use tokio::sync::{mpsc, oneshot};
use tokio_util::sync::CancellationToken;

use super::retry::{Budget, retry};
use super::worker::{self, Finished, JobRun, Outcome};
use super::writer::{StoreStats, Writer, new_cell_steps};
use super::{Shared, WorkerSettings};
use crate::scenario::Scenario;
use crate::storage::{Claimed, Completion, Db, Lease, LeaseSettings, StorageError};

/// Messages in flight between a solver thread and its writer (each snapshot holds a copy
/// of the fields, so keep this small).
const CHANNEL_CAPACITY: usize = 2;
/// How often an idle worker looks for work it was not told about (queued through another
/// process: the API on another machine). One claim query per idle worker and period.
const IDLE_POLL: Duration = Duration::from_millis(250);
/// Longest wait after a storage pause before claiming again.
const PAUSE: Duration = Duration::from_secs(5);

pub(crate) struct WorkerLoop {
    pub number: usize,
    /// `host/pid`, written into the jobs it claims.
    pub name: String,
    pub db: Db,
    pub settings: WorkerSettings,
    pub shared: Arc<Shared>,
    pub shutdown: CancellationToken,
}

/// Why a job stopped before an outcome could be recorded normally.
enum Stop {
    /// Storage kept failing: the job is paused and requeued with its last checkpoint.
    Storage(StorageError),
    /// Anything else that went wrong in the service (the job is marked failed).
    Internal(anyhow::Error),
}

impl From<StorageError> for Stop {
    fn from(e: StorageError) -> Stop {
        Stop::Storage(e)
    }
}

impl WorkerLoop {
    pub async fn run(self) {
        tracing::debug!(worker = self.number, "worker started");
        while !self.shutdown.is_cancelled() {
            if !self.shared.reserve_claim() {
                tracing::info!(
                    worker = self.number,
                    "claimed as many jobs as --max-jobs allows"
                );
                break;
            }
            let claim = self
                .db
                .claim_next_job(&self.name, &self.settings.leases)
                .await;
            if !matches!(claim, Ok(Some(_))) {
                self.shared.unreserve_claim();
            }
            let idle = match claim {
                Ok(Some(claimed)) => {
                    if self.run_job(claimed).await {
                        // A storage pause: let the fault pass before claiming again.
                        self.settings.storage_retry.min(PAUSE)
                    } else {
                        Duration::ZERO
                    }
                }
                Ok(None) => IDLE_POLL,
                Err(e) => {
                    tracing::warn!(worker = self.number, error = %e, "claiming a job failed");
                    IDLE_POLL
                }
            };
            if !idle.is_zero() {
                tokio::select! {
                    _ = self.shared.wake.notified() => {}
                    _ = tokio::time::sleep(idle) => {}
                    _ = self.shutdown.cancelled() => {}
                }
            }
        }
        tracing::debug!(worker = self.number, "worker stopped");
    }

    /// Runs one claimed job to a recorded end; `true` when it was paused for storage.
    async fn run_job(&self, claimed: Claimed) -> bool {
        let id = claimed.row.id.clone();
        let lease = claimed.lease.clone();
        tracing::info!(worker = self.number, job = %id, "job started");
        let cancel = self.shared.register(&id);
        let paused = match self.execute(claimed, cancel).await {
            Ok(()) => false,
            Err(Stop::Storage(e @ StorageError::Lost(_))) => {
                // Dismissed or claimed again meanwhile: nothing of it is ours to change.
                tracing::info!(job = %id, reason = %e, "job left to its new state");
                false
            }
            Err(Stop::Storage(e)) => {
                tracing::warn!(job = %id, error = %e, "storage failed; job paused and requeued");
                let message = format!(
                    "paused: storing the job's outputs failed ({e}); queued to resume from its last checkpoint"
                );
                self.final_write(&id, "requeue", || self.db.requeue(&lease, &message))
                    .await;
                true
            }
            Err(Stop::Internal(e)) => {
                tracing::error!(job = %id, error = format!("{e:#}"), "job ended with an internal error");
                self.fail(&id, &lease, &format!("internal error: {e:#}"))
                    .await;
                false
            }
        };
        self.shared.unregister(&id);
        paused
    }

    /// A job's final state change: retried until it lands or the server stops (then the
    /// row stays `running` and the next start requeues it).
    async fn final_write<F, Fut>(&self, id: &str, what: &str, op: F)
    where
        F: FnMut() -> Fut,
        Fut: Future<Output = Result<(), StorageError>>,
    {
        if let Err(e) = retry(what, Budget::UntilStopped, &self.shutdown, op).await {
            tracing::error!(job = %id, error = %e, what, "could not record the job's state; the next start requeues it");
        }
    }

    async fn fail(&self, id: &str, lease: &Lease, message: &str) {
        self.final_write(id, "mark failed", || self.db.mark_failed(lease, message))
            .await;
    }

    /// Retries a running job's storage operation for the storage retry budget.
    async fn patient<T, F, Fut>(&self, what: &str, op: F) -> Result<T, StorageError>
    where
        F: FnMut() -> Fut,
        Fut: Future<Output = Result<T, StorageError>>,
    {
        let budget = Budget::Transient(self.settings.storage_retry);
        retry(what, budget, &self.shutdown, op).await
    }

    async fn execute(&self, claimed: Claimed, cancel: Arc<AtomicBool>) -> Result<(), Stop> {
        let renewal = tokio::spawn(renew(
            self.db.clone(),
            claimed.lease.clone(),
            self.settings.leases,
            cancel.clone(),
        ));
        let done = self.solve(claimed, cancel).await;
        renewal.abort();
        done
    }

    async fn solve(&self, claimed: Claimed, cancel: Arc<AtomicBool>) -> Result<(), Stop> {
        let (seq, lease) = (claimed.row.seq, &claimed.lease);
        let id = &claimed.row.id;
        let db = &self.db;
        let scenario: Scenario = match serde_json::from_str(&claimed.scenario) {
            Ok(s) => s,
            Err(e) => {
                self.fail(
                    id,
                    lease,
                    &format!("the stored scenario is unreadable: {e}"),
                )
                .await;
                return Ok(());
            }
        };
        let checkpoint = self
            .patient("reading the checkpoint", || db.checkpoint(seq))
            .await?;
        if checkpoint.is_none() {
            // Whatever a previous attempt stored before dying is stale: start clean.
            self.patient("clearing stale outputs", || db.reset_job(lease))
                .await?;
        }
        let (tx, rx) = mpsc::channel(CHANNEL_CAPACITY);
        let writer = Writer {
            db: self.db.clone(),
            lease: lease.clone(),
            cancel: cancel.clone(),
            max_snapshots: self.settings.max_snapshots,
            storage_retry: self.settings.storage_retry,
            shutdown: self.shutdown.clone(),
        };
        let writer = tokio::spawn(writer.run(rx));
        let job = JobRun {
            scenario,
            threads: self.settings.threads_per_job,
            cpu_level: self.settings.cpu_level,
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
            })
            .map_err(|e| Stop::Internal(e.into()))?;
        let outcome = done_rx
            .await
            .unwrap_or_else(|_| Outcome::Failed("the solver thread vanished".into()));
        // The solver thread dropped its sender: the writer drains and ends. A writer that
        // gave up pauses the job, whatever the solver thread made of its going away.
        let stats = writer.await.map_err(|e| Stop::Internal(e.into()))??;
        match outcome {
            Outcome::Finished(done) => self.complete(lease, *done, stats).await?,
            Outcome::Cancelled => {
                // Dismissed (the dismissal removed the outputs; none can be written after it,
                // the lease no longer holds) or claimed again: nothing to change here.
                tracing::info!(job = %id, "job stopped: dismissed or claimed again");
            }
            Outcome::Interrupted { time_s } => {
                let message = format!(
                    "interrupted by a server shutdown at t = {time_s:.3} s; queued to resume"
                );
                self.final_write(id, "requeue", || db.requeue(lease, &message))
                    .await;
                tracing::info!(job = %id, time_s, "job checkpointed and requeued");
            }
            Outcome::Failed(message) => {
                tracing::warn!(job = %id, %message, "job failed");
                self.fail(id, lease, &message).await;
            }
        }
        Ok(())
    }

    async fn complete(&self, lease: &Lease, done: Finished, stats: StoreStats) -> Result<(), Stop> {
        let mut result =
            serde_json::to_value(&done.result).map_err(|e| Stop::Internal(e.into()))?;
        result["storage"] = storage_report(&stats, done.handover_s, done.wall_s);
        let completion = Arc::new(Completion {
            result_json: result.to_string(),
            series: done.series,
            deposit: done.deposit,
            deposit_patches: done.deposit_patches,
            peaks: done.peaks,
            new_cell_steps: new_cell_steps(stats.cell_steps_recorded, done.progress.cell_steps),
            end_progress: done.progress,
        });
        self.patient("storing the results", || {
            self.db.complete_job(lease, completion.clone())
        })
        .await?;
        tracing::info!(
            seq = lease.seq,
            wall_s = done.wall_s,
            handover_s = done.handover_s,
            ?stats,
            "job successful"
        );
        Ok(())
    }
}

/// Renews `lease` every renewal period while its job runs; raises `cancel` once the lease no
/// longer holds (dismissed on any process, or claimed by another worker after this one was
/// paused past its lease), so the solver stops and writes nothing more.
async fn renew(db: Db, lease: Lease, settings: LeaseSettings, cancel: Arc<AtomicBool>) {
    let mut tick = tokio::time::interval(settings.renew);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    tick.tick().await;
    loop {
        tick.tick().await;
        match db.renew_lease(&lease, &settings).await {
            Ok(true) => {}
            Ok(false) => {
                tracing::info!(
                    seq = lease.seq,
                    "the job's lease no longer holds: stopping it"
                );
                cancel.store(true, std::sync::atomic::Ordering::SeqCst);
                return;
            }
            Err(e) => tracing::warn!(seq = lease.seq, error = %e, "renewing a lease failed"),
        }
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
