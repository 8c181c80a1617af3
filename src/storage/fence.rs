//! Fencing: the token a claim wrote, checked by every write of a running job's state and
//! outputs in the same transaction (see `leases.rs` for the whole contract).

use super::StorageError;

/// A worker's hold on a running job: the row and the token its claim wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lease {
    pub seq: i64,
    pub token: String,
}

impl Lease {
    /// Fails with [`StorageError::Lost`] unless the job is still running under this lease
    /// (call it inside the write's transaction).
    pub(super) async fn check(&self, conn: &mut sqlx::AnyConnection) -> Result<(), StorageError> {
        let held: Option<(i64,)> = sqlx::query_as(
            "SELECT seq FROM jobs WHERE seq = $1 AND status = 'running' AND lease = $2",
        )
        .bind(self.seq)
        .bind(&self.token)
        .fetch_optional(conn)
        .await?;
        held.map(drop).ok_or(StorageError::Lost(self.seq))
    }
}
