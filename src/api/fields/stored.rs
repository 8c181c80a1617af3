//! What storage holds of a job's fields, as the downloads read it: the scenario (its domain
//! places the stored grid) and a stored f32 field as a stream of its bytes.

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::scenario::Scenario;
use crate::storage::{BlobKind, FieldStream};

/// The scenario a job stored (its grid sizes the fields).
pub(super) async fn scenario(state: &AppState, seq: i64) -> Result<Scenario, ApiError> {
    Ok(state
        .db()
        .job_scenario(seq)
        .await?
        .and_then(|s| serde_json::from_str(&s).ok())
        .ok_or_else(|| anyhow::anyhow!("the job's scenario is unreadable"))?)
}

/// A stored f32 field as a stream, with its (rows, cols): 404 when it is gone, an internal
/// error when its length is not 4 bytes a cell.
pub(super) async fn f32_stream(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
) -> Result<(FieldStream, usize, usize), ApiError> {
    let gone = || ApiError::NotFound(format!("field {field} is no longer stored"));
    let stored = state
        .db()
        .field_stream(seq, kind, field)
        .await?
        .ok_or_else(gone)?;
    let (rows, cols) = (stored.rows as usize, stored.cols as usize);
    if stored.raw_len != 4 * (rows * cols) as u64 {
        return Err(anyhow::anyhow!(
            "stored field has {} bytes, expected 4 × {rows} × {cols}",
            stored.raw_len
        )
        .into());
    }
    Ok((stored, rows, cols))
}
