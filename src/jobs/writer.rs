//! The async side of a running job: stores what the solver thread hands over, in order
//! (so a checkpoint is never stored before the snapshots it has already passed). CPU work
//! (encoding, compression) runs on the blocking pool, database writes are short
//! transactions.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use serde::Serialize;
use tokio::sync::mpsc;

use crate::fields;
use crate::runner::{Progress, Sample, Snapshot};
use crate::storage::blobs::{self, BlobKind, PackedFields};
use crate::storage::{Db, jobs};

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
                        jobs::record_resume(self.db.pool(), self.seq, t).await?;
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
                    let packed =
                        tokio::task::spawn_blocking(move || fields::compress(&bytes)).await?;
                    stats.encode_s += t.elapsed().as_secs_f64();
                    let t = Instant::now();
                    blobs::put_checkpoint(self.db.pool(), self.seq, time_s, &packed).await?;
                    stats.write_s += t.elapsed().as_secs_f64();
                    stats.checkpoints_stored += 1;
                }
            }
        }
        Ok(stats)
    }

    async fn progress(&self, p: &Progress) -> anyhow::Result<()> {
        let message = format!("running: t = {:.3} s of {:.3} s", p.time_s, p.end_time_s);
        if !jobs::record_progress(self.db.pool(), self.seq, p, &message).await? {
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
        let samples = samples
            .iter()
            .map(serde_json::to_string)
            .collect::<Result<Vec<_>, _>>()?;
        let keep = snapshot.index < self.max_snapshots;
        let t = Instant::now();
        let (index, time_s) = (snapshot.index as i64, snapshot.time_s);
        let packed = if keep {
            Some(tokio::task::spawn_blocking(move || PackedFields::pack(&snapshot.fields)).await?)
        } else {
            None
        };
        stats.encode_s += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let mut tx = crate::storage::write_tx(self.db.pool()).await?;
        if let Some(packed) = &packed {
            blobs::put_snapshot(&mut tx, self.seq, index, time_s).await?;
            packed
                .write(&mut tx, self.seq, BlobKind::Snapshot(index))
                .await?;
            stats.snapshots_stored += 1;
            stats.snapshot_bytes_stored += packed.stored_bytes() as u64;
        }
        blobs::put_samples(&mut tx, self.seq, samples_start, &samples).await?;
        tx.commit().await?;
        stats.write_s += t.elapsed().as_secs_f64();
        Ok(())
    }
}
