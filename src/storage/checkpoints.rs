//! Checkpoints of running jobs: the latest one per job, zlib-compressed at rest, written only
//! under the job's lease (a stale worker cannot overwrite a newer run's checkpoint).

use std::time::Instant;

use sqlx::AnyConnection;

use super::compress::{compress, decompress};
use super::fence::Lease;
use super::{Db, StorageError, now};

impl Db {
    /// Stores the latest checkpoint of a job (replacing the previous one), compressed.
    /// Returns the time spent compressing (s, on the blocking pool).
    pub async fn store_checkpoint(
        &self,
        lease: &Lease,
        time_s: f64,
        bytes: bytes::Bytes,
    ) -> Result<f64, StorageError> {
        let t = Instant::now();
        let packed = tokio::task::spawn_blocking(move || compress(&bytes)).await?;
        let encode_s = t.elapsed().as_secs_f64();
        let mut tx = self.write_tx().await?;
        lease.check(&mut tx).await?;
        sqlx::query(
            "INSERT INTO checkpoints (job_seq, time_s, created, data) VALUES ($1, $2, $3, $4) \
             ON CONFLICT (job_seq) DO UPDATE SET time_s = excluded.time_s, created = excluded.created, \
             data = excluded.data",
        )
        .bind(lease.seq)
        .bind(time_s)
        .bind(now())
        .bind(packed)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(encode_s)
    }

    /// The latest checkpoint of a job: (simulated time, checkpoint bytes as stored by
    /// [`Db::store_checkpoint`], decompressed).
    pub async fn checkpoint(&self, job_seq: i64) -> Result<Option<(f64, Vec<u8>)>, StorageError> {
        let row: Option<(f64, Vec<u8>)> =
            sqlx::query_as("SELECT time_s, data FROM checkpoints WHERE job_seq = $1")
                .bind(job_seq)
                .fetch_optional(&self.pool)
                .await?;
        let Some((time_s, packed)) = row else {
            return Ok(None);
        };
        let bytes = tokio::task::spawn_blocking(move || decompress(&packed)).await??;
        Ok(Some((time_s, bytes)))
    }
}

/// Deletes a job's checkpoint.
pub(super) async fn delete_checkpoint(conn: &mut AnyConnection, job_seq: i64) -> sqlx::Result<()> {
    sqlx::query("DELETE FROM checkpoints WHERE job_seq = $1")
        .bind(job_seq)
        .execute(conn)
        .await?;
    Ok(())
}
