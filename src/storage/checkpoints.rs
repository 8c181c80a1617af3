//! Checkpoints of running jobs: the latest one per job, zlib-compressed at rest, written only
//! under the job's lease (a stale worker cannot overwrite a newer run's checkpoint).

use std::time::Instant;

use sqlx::SqliteConnection;

use super::compress::{compress, decompress};
use super::jobs::Lease;
use super::{Db, StorageError, now, write_tx};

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
        let mut tx = write_tx(&self.pool).await?;
        lease.check(&mut tx).await?;
        sqlx::query(
            "INSERT OR REPLACE INTO checkpoints (job_seq, time_s, created, data) VALUES (?, ?, ?, ?)",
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
            sqlx::query_as("SELECT time_s, data FROM checkpoints WHERE job_seq = ?")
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
pub(super) async fn delete_checkpoint(
    conn: &mut SqliteConnection,
    job_seq: i64,
) -> sqlx::Result<()> {
    sqlx::query("DELETE FROM checkpoints WHERE job_seq = ?")
        .bind(job_seq)
        .execute(conn)
        .await?;
    Ok(())
}
