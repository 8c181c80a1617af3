//! The async side of a running job: stores what the solver thread hands over, in order
//! (so a checkpoint is never stored before the snapshots it has already passed). Storage
//! does the encoding and compression on the blocking pool and writes short transactions.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use serde::Serialize;
use tokio::sync::mpsc;

use crate::run::{Progress, Sample, Snapshot};
use crate::storage::Db;

/// What the solver thread hands over.
pub enum WriterMsg {
    /// The run is set up (resumed from a checkpoint at `resumed_from_s`, or from t = 0).
    Started {
        resumed_from_s: Option<f64>,
        progress: Progress,
    },
    Progress(Progress),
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
}

/// The writer of one job.
pub struct Writer {
    pub db: Db,
    pub seq: i64,
    pub cancel: Arc<AtomicBool>,
    pub max_snapshots: usize,
}

impl Writer {
    /// Stores messages until the solver thread drops its sender.
    pub async fn run(self, mut rx: mpsc::Receiver<WriterMsg>) -> anyhow::Result<StoreStats> {
        let mut stats = StoreStats::default();
        while let Some(msg) = rx.recv().await {
            match msg {
                WriterMsg::Started {
                    resumed_from_s,
                    progress,
                } => {
                    if let Some(t) = resumed_from_s {
                        self.db.record_resume(self.seq, t).await?;
                    }
                    self.progress(&progress).await?;
                }
                WriterMsg::Progress(p) => self.progress(&p).await?,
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
                    let encode_s = self.db.store_checkpoint(self.seq, time_s, bytes).await?;
                    stats.encode_s += encode_s;
                    stats.write_s += t.elapsed().as_secs_f64() - encode_s;
                    stats.checkpoints_stored += 1;
                }
            }
        }
        Ok(stats)
    }

    async fn progress(&self, p: &Progress) -> anyhow::Result<()> {
        let message = format!("running: t = {:.3} s of {:.3} s", p.time_s, p.end_time_s);
        if !self.db.record_progress(self.seq, p, &message).await? {
            // Dismissed (possibly by another process sharing the database).
            self.cancel.store(true, Ordering::SeqCst);
        }
        Ok(())
    }

    async fn snapshot(
        &self,
        snapshot: Snapshot,
        samples_start: usize,
        samples: &[Sample],
        stats: &mut StoreStats,
    ) -> anyhow::Result<()> {
        let keep = snapshot.index < self.max_snapshots;
        let cost = self
            .db
            .store_snapshot(self.seq, snapshot, keep, samples_start, samples)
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
