//! The async side of a running job: stores what the solver thread hands over, in order
//! (so a checkpoint is never stored before the snapshots it has already passed). Storage
//! does the encoding and compression on the blocking pool and writes short transactions.
//!
//! Progress is best effort (a failed write is logged and skipped). Snapshots and
//! checkpoints that fail for a passing reason are retried with backoff for the storage
//! retry budget (the solver waits on the full channel meanwhile); past it the writer ends
//! with the error and the job is paused and requeued with its last checkpoint.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use bytes::Bytes;
use serde::Serialize;
use tokio::sync::mpsc;
use tokio_util::sync::CancellationToken;

use super::retry::{Budget, retry};
use crate::run::{Progress, Sample, Snapshot};
use crate::storage::{Db, Lease, StorageError};

/// What the solver thread hands over.
pub enum WriterMsg {
    /// The run is set up (resumed from a checkpoint at `resumed_from_s`, or from t = 0).
    Started {
        resumed_from_s: Option<f64>,
        progress: Progress,
    },
    Progress(Progress),
    /// Progress with its own status message (e.g. which convergence grid is running).
    Noted {
        progress: Progress,
        message: String,
    },
    Snapshot {
        snapshot: Box<Snapshot>,
        samples_start: usize,
        samples: Vec<Sample>,
    },
    Checkpoint {
        time_s: f64,
        bytes: Vec<u8>,
    },
}

/// Costs of storing a job's outputs while it ran (this attempt).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StoreStats {
    pub snapshots_stored: usize,
    pub snapshot_bytes_stored: u64,
    /// Encoding and compressing snapshots and checkpoints (s, on the blocking pool).
    pub encode_s: f64,
    /// Database writes of snapshots, samples and checkpoints (s).
    pub write_s: f64,
    pub checkpoints_stored: usize,
    /// The run's cell updates ([`Progress::cell_steps`]) at the last progress written.
    #[serde(skip)]
    pub cell_steps_recorded: u64,
}

/// Cell updates solved since `recorded` when the run reports `now`: a count that went down
/// is a new run's (the next convergence grid), counted whole.
pub fn new_cell_steps(recorded: u64, now: u64) -> u64 {
    if now >= recorded { now - recorded } else { now }
}

/// The writer of one job.
pub struct Writer {
    pub db: Db,
    pub lease: Lease,
    pub cancel: Arc<AtomicBool>,
    pub max_snapshots: usize,
    /// How long a failing snapshot or checkpoint write is retried.
    pub storage_retry: Duration,
    pub shutdown: CancellationToken,
}

impl Writer {
    /// Stores messages until the solver thread drops its sender.
    pub async fn run(self, rx: mpsc::Receiver<WriterMsg>) -> Result<StoreStats, StorageError> {
        let stored = self.store_all(rx).await;
        if let Err(StorageError::Lost(_)) = stored {
            // Nothing more of this job is ours to store: the solver stops.
            self.cancel.store(true, Ordering::SeqCst);
        }
        stored
    }

    async fn store_all(
        &self,
        mut rx: mpsc::Receiver<WriterMsg>,
    ) -> Result<StoreStats, StorageError> {
        let mut stats = StoreStats::default();
        while let Some(msg) = rx.recv().await {
            match msg {
                WriterMsg::Started {
                    resumed_from_s,
                    progress,
                } => {
                    if let Some(t) = resumed_from_s
                        && let Err(e) = self.db.record_resume(&self.lease, t).await
                    {
                        tracing::warn!(seq = self.lease.seq, error = %e, "could not note the resume");
                    }
                    self.progress(&progress, &mut stats).await;
                }
                WriterMsg::Progress(p) => self.progress(&p, &mut stats).await,
                WriterMsg::Noted { progress, message } => {
                    self.record_progress(&progress, &message, &mut stats).await
                }
                WriterMsg::Snapshot {
                    snapshot,
                    samples_start,
                    samples,
                } => {
                    self.snapshot(*snapshot, samples_start, &samples, &mut stats)
                        .await?;
                }
                WriterMsg::Checkpoint { time_s, bytes } => {
                    let t = Instant::now();
                    let bytes = Bytes::from(bytes);
                    let encode_s = retry(
                        "storing a checkpoint",
                        self.budget(),
                        &self.shutdown,
                        || self.db.store_checkpoint(&self.lease, time_s, bytes.clone()),
                    )
                    .await?;
                    stats.encode_s += encode_s;
                    stats.write_s += t.elapsed().as_secs_f64() - encode_s;
                    stats.checkpoints_stored += 1;
                }
            }
        }
        Ok(stats)
    }

    fn budget(&self) -> Budget {
        Budget::Transient(self.storage_retry)
    }

    /// Records progress, best effort: a failed write is logged and skipped.
    async fn progress(&self, p: &Progress, stats: &mut StoreStats) {
        let message = format!("running: t = {:.3} s of {:.3} s", p.time_s, p.end_time_s);
        self.record_progress(p, &message, stats).await
    }

    /// Records progress with `message`, best effort.
    async fn record_progress(&self, p: &Progress, message: &str, stats: &mut StoreStats) {
        let new = new_cell_steps(stats.cell_steps_recorded, p.cell_steps);
        match self.db.record_progress(&self.lease, p, new, message).await {
            Ok(true) => stats.cell_steps_recorded = p.cell_steps,
            // Dismissed, or claimed again: the solver stops.
            Ok(false) => self.cancel.store(true, Ordering::SeqCst),
            Err(e) => tracing::warn!(seq = self.lease.seq, error = %e, "progress not recorded"),
        }
    }

    async fn snapshot(
        &self,
        snapshot: Snapshot,
        samples_start: usize,
        samples: &[Sample],
        stats: &mut StoreStats,
    ) -> Result<(), StorageError> {
        let keep = snapshot.index < self.max_snapshots;
        let snapshot = Arc::new(snapshot);
        let cost = retry("storing a snapshot", self.budget(), &self.shutdown, || {
            self.db
                .store_snapshot(&self.lease, snapshot.clone(), keep, samples_start, samples)
        })
        .await?;
        if keep {
            stats.snapshots_stored += 1;
            stats.snapshot_bytes_stored += cost.stored_bytes;
        }
        stats.encode_s += cost.encode_s;
        stats.write_s += cost.write_s;
        Ok(())
    }
}
