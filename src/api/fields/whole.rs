//! Bounded whole-field work (issue 31.2). A download that needs a field whole in memory —
//! a PNG picture (its colour scale and figure), an `.npz` (the zip's CRC), an ESRI ASCII grid
//! (its rows go north first, the reverse of the stored order, which a zlib stream cannot be
//! read in) — takes one of `CHUTEFLOW_MAX_ENCODINGS` permits, or is refused `503` with
//! `Retry-After`; the permit lives as long as the field's memory does, i.e. until its body
//! has been sent or its client has gone (a stalled client holds it until the idle timeout).
//!
//! ESRI ASCII downloads of one field share its decoded values ([`WholeFields::shared`]): 50
//! clients of the same field hold one copy and one permit, and each streams its text a piece
//! at a time. NPY, raw f32 and GeoTIFF need no whole field: they stream from storage
//! (`streamed.rs`).

use std::collections::HashMap;
use std::sync::{Arc, Mutex, Weak};

use futures_util::StreamExt;
use tokio::sync::{OnceCell, OwnedSemaphorePermit, Semaphore};

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::encodings::Grid;
use crate::storage::BlobKind;

/// A field decoded whole, with the permit its memory takes.
pub struct Decoded {
    pub values: Vec<f32>,
    pub grid: Grid,
    _permit: OwnedSemaphorePermit,
}

/// A decoded field shared by the downloads that need it (decoded by the first).
pub type Shared = Arc<OnceCell<Decoded>>;

/// (job seq, blob kind, field name): which field a decode is of.
type FieldKey = (i64, String, String);

/// The permits of whole-field work and the fields decoded for sharing.
pub struct WholeFields {
    permits: Arc<Semaphore>,
    max: usize,
    shared: Mutex<HashMap<FieldKey, Weak<OnceCell<Decoded>>>>,
}

impl WholeFields {
    pub fn new(max: usize) -> WholeFields {
        WholeFields {
            permits: Arc::new(Semaphore::new(max)),
            max,
            shared: Mutex::new(HashMap::new()),
        }
    }

    /// A permit for one whole-field encoding, or 503 when all are taken.
    pub fn permit(&self) -> Result<OwnedSemaphorePermit, ApiError> {
        self.permits
            .clone()
            .try_acquire_owned()
            .map_err(|_| ApiError::Busy(self.max))
    }

    /// Field `field` of `kind` of job `seq`, decoded once for every download that asks for
    /// it while one holds it.
    pub async fn shared(
        &self,
        state: &AppState,
        seq: i64,
        kind: BlobKind,
        field: &str,
    ) -> Result<Shared, ApiError> {
        let key = (seq, format!("{kind:?}"), field.to_string());
        let slot = {
            let mut map = self.shared.lock().unwrap_or_else(|e| e.into_inner());
            match map.get(&key).and_then(Weak::upgrade) {
                Some(slot) => slot,
                None => {
                    map.retain(|_, w| w.strong_count() > 0);
                    let slot = Arc::new(OnceCell::new());
                    map.insert(key, Arc::downgrade(&slot));
                    slot
                }
            }
        };
        slot.get_or_try_init(|| async {
            let permit = self.permit()?;
            let (values, grid) = decode(state, seq, kind, field).await?;
            Ok::<_, ApiError>(Decoded {
                values,
                grid,
                _permit: permit,
            })
        })
        .await?;
        Ok(slot)
    }
}

/// The values of a stored field and its grid, read and inflated off the async runtime.
async fn decode(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
) -> Result<(Vec<f32>, Grid), ApiError> {
    let (stored, rows, cols) =
        crate::api::fields::stored::f32_stream(state, seq, kind, field).await?;
    let scenario = crate::api::fields::stored::scenario(state, seq).await?;
    let d = &scenario.domain;
    let grid = Grid::of_domain(rows, cols, d.length_m, d.width_m);
    let runtime = tokio::runtime::Handle::current();
    let mut pieces = stored.bytes;
    let values = tokio::task::spawn_blocking(move || {
        runtime.block_on(async move {
            let mut values: Vec<f32> = Vec::with_capacity(rows * cols);
            let mut carry: Vec<u8> = Vec::new();
            while let Some(piece) = pieces.next().await {
                let piece = piece?;
                carry.extend_from_slice(&piece);
                let whole = carry.len() / 4 * 4;
                values.extend(
                    carry[..whole]
                        .chunks_exact(4)
                        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                );
                carry.drain(..whole);
            }
            Ok::<_, ApiError>(values)
        })
    })
    .await
    .map_err(anyhow::Error::from)??;
    if values.len() != rows * cols {
        return Err(anyhow::anyhow!(
            "stored field decoded to {} values, expected {rows} × {cols}",
            values.len()
        )
        .into());
    }
    Ok((values, grid))
}
