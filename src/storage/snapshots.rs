//! Storing a snapshot: its packed fields (`packed.rs`, patches included) and the time-series
//! samples since the last one, in one transaction of the lease holder.

use std::time::Instant;

use sqlx::AnyConnection;

use super::blobs::{BlobKind, put_samples, sample_rows};
use super::fence::Lease;
use super::packed::PackedFields;
use super::{Db, StorageError};
use crate::run::{Sample, Snapshot};

/// What storing one snapshot cost.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SnapshotCost {
    /// Bytes stored for the fields (after compression); 0 when the fields were not kept.
    pub stored_bytes: u64,
    /// Encoding and compressing (s, on the blocking pool).
    pub encode_s: f64,
    /// The database transaction (s).
    pub write_s: f64,
}

/// Records snapshot `idx` (its fields are written with [`PackedFields::write`]).
async fn put_snapshot(
    conn: &mut AnyConnection,
    job_seq: i64,
    idx: i64,
    time_s: f64,
) -> sqlx::Result<()> {
    sqlx::query(
        "INSERT INTO snapshots (job_seq, idx, time_s) VALUES ($1, $2, $3) \
         ON CONFLICT (job_seq, idx) DO UPDATE SET time_s = excluded.time_s",
    )
    .bind(job_seq)
    .bind(idx)
    .bind(time_s)
    .execute(conn)
    .await?;
    Ok(())
}

impl Db {
    /// Stores a snapshot (its fields only when `keep_fields`) and the time-series samples
    /// from index `samples_start` on, in one transaction.
    pub async fn store_snapshot(
        &self,
        lease: &Lease,
        snapshot: std::sync::Arc<Snapshot>,
        keep_fields: bool,
        samples_start: usize,
        samples: &[Sample],
    ) -> Result<SnapshotCost, StorageError> {
        let samples = sample_rows(samples)?;
        let (index, time_s) = (snapshot.index as i64, snapshot.time_s);
        let t = Instant::now();
        let packed = if keep_fields {
            let pack = move || PackedFields::pack(&snapshot.fields, &snapshot.patches);
            Some(tokio::task::spawn_blocking(pack).await?)
        } else {
            None
        };
        let encode_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let job_seq = lease.seq;
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        if let Some(packed) = &packed {
            put_snapshot(&mut tx, job_seq, index, time_s).await?;
            packed
                .write(&mut tx, job_seq, BlobKind::Snapshot(index))
                .await?;
        }
        put_samples(&mut tx, job_seq, samples_start, &samples).await?;
        tx.commit().await?;
        Ok(SnapshotCost {
            stored_bytes: packed.map_or(0, |p| p.stored_bytes() as u64),
            encode_s,
            write_s: t.elapsed().as_secs_f64(),
        })
    }
}
