//! Stored snapshots and field downloads: NPY (default), raw little-endian f32 with shape
//! and grid headers, or a PNG picture, chosen by the `Accept` header or named by `?f=`
//! (the links of the results do). Bodies stream in chunks.

use std::convert::Infallible;

use axum::Json;
use axum::body::Body;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, header};
use axum::response::Response;
use bytes::Bytes;
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::auth::Caller;
use super::error::ApiError;
use super::extract::Query;
use super::jobs::{find, find_live};
use super::negotiate::{self, FIELD_TYPES, NPY, PNG, RAW};
use super::results::require_successful;
use super::streamed;
use crate::encodings;
use crate::scenario::Scenario;
use crate::storage::{BlobKind, FIELD_NAMES, FieldBlob, JobRow};

/// Download bodies are sent in chunks of this size.
const CHUNK: usize = 64 * 1024;

fn field_links(id: &str, index: i64) -> Vec<Value> {
    FIELD_NAMES
        .iter()
        .flat_map(|field| {
            FIELD_TYPES.iter().map(move |media| {
                json!({
                    "href": format!("/jobs/{id}/snapshots/{index}/{field}"),
                    "rel": "item",
                    "type": media,
                    "title": format!("field {field} of snapshot {index}"),
                })
            })
        })
        .collect()
}

/// The snapshot index of a job: each stored snapshot with links to its fields.
pub async fn snapshot_list(state: &AppState, row: &JobRow) -> Result<Value, ApiError> {
    let stored = state.db().list_snapshots(row.seq).await?;
    let list: Vec<Value> = stored
        .iter()
        .map(|(index, time_s)| json!({ "index": index, "time_s": time_s, "fields": FIELD_NAMES, "links": field_links(&row.id, *index) }))
        .collect();
    Ok(json!({
        "jobID": row.id,
        "snapshots": list,
        "links": [{ "href": format!("/jobs/{}/snapshots", row.id), "rel": "self", "type": "application/json", "title": "stored snapshots" }],
    }))
}

pub async fn snapshots(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find_live(&state, &caller, &id).await?;
    Ok(Json(snapshot_list(&state, &row).await?))
}

/// `?f=npy|f32|png`: the media type, overriding `Accept` (for links that name one).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormatQuery {
    f: Option<String>,
}

pub async fn snapshot_field(
    State(state): State<AppState>,
    caller: Caller,
    Path((id, index, field)): Path<(String, String, String)>,
    Query(q): Query<FormatQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find_live(&state, &caller, &id).await?;
    let missing = || {
        ApiError::NotFound(format!(
            "job {} has no snapshot {index:?} with a field {field:?}",
            row.id
        ))
    };
    let index: i64 = index.parse().ok().filter(|i| *i >= 0).ok_or_else(missing)?;
    if !FIELD_NAMES.contains(&field.as_str()) || !state.db().snapshot_exists(row.seq, index).await?
    {
        return Err(missing());
    }
    let media = negotiate::choose_field(q.f.as_deref(), &headers)?;
    let name = format!("{}-snapshot{index}-{field}", row.id);
    streamed::download(
        &state,
        row.seq,
        BlobKind::Snapshot(index),
        &field,
        media,
        &name,
    )
    .await
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepositQuery {
    field: Option<String>,
    f: Option<String>,
}

pub async fn deposit(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    Query(q): Query<DepositQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let field = q.field.unwrap_or_else(|| "h".into());
    if !FIELD_NAMES.contains(&field.as_str()) {
        return Err(ApiError::BadRequest(format!(
            "field must be one of {}",
            FIELD_NAMES.join(", ")
        )));
    }
    require_successful(&row)?;
    let media = negotiate::choose_field(q.f.as_deref(), &headers)?;
    let name = format!("{}-deposit-{field}", row.id);
    streamed::download(&state, row.seq, BlobKind::Deposit, &field, media, &name).await
}

/// A stored field encoded in one media type, with the grid its headers describe.
pub struct EncodedField {
    pub bytes: Bytes,
    pub media: &'static str,
    rows: usize,
    cols: usize,
    /// Cell sizes and the centre of cell (0, 0), metres.
    spacing: (f64, f64),
    origin: (f64, f64),
}

/// Encodes a stored field as `media`.
pub async fn encode_field(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
    media: &'static str,
) -> Result<EncodedField, ApiError> {
    let db = state.db();
    let gone = || ApiError::NotFound(format!("field {field} is no longer stored"));
    let blob = db.field_blob(seq, kind, field).await?.ok_or_else(gone)?;
    let scenario = streamed::stored_scenario(state, seq).await?;
    let solid = if media == PNG {
        db.field_blob(seq, BlobKind::Solid, "solid").await?
    } else {
        None
    };
    let field_name = field.to_string();
    let grain = scenario.material.material().grain_diameter_m;
    let (rows, cols) = (blob.rows as usize, blob.cols as usize);
    let bytes = tokio::task::spawn_blocking(move || encode(blob, solid, &field_name, media, grain))
        .await
        .map_err(anyhow::Error::from)??;
    Ok(EncodedField {
        bytes,
        ..EncodedField::described(media, rows, cols, &scenario)
    })
}

impl EncodedField {
    /// A `rows` × `cols` field of `scenario` in `media`, without its bytes yet (for a body
    /// that streams them).
    pub(super) fn described(
        media: &'static str,
        rows: usize,
        cols: usize,
        scenario: &Scenario,
    ) -> EncodedField {
        let dx = scenario.domain.length_m / cols as f64;
        let dy = scenario.domain.width_m / rows as f64;
        EncodedField {
            bytes: Bytes::new(),
            media,
            rows,
            cols,
            spacing: (dx, dy),
            origin: (0.5 * dx, -0.5 * scenario.domain.width_m + 0.5 * dy),
        }
    }

    /// The field as a streamed download named `name` (plus the media type's extension).
    pub fn into_response(self, name: &str) -> Result<Response, ApiError> {
        let body = stream(self.bytes.clone());
        self.respond(body, name)
    }

    /// A download of `body` (this field's bytes however they come) with the field's
    /// headers.
    pub(super) fn respond(&self, body: Body, name: &str) -> Result<Response, ApiError> {
        let extension = negotiate::field_format(self.media).unwrap_or("bin");
        let mut response = Response::new(body);
        let h = response.headers_mut();
        let value = |s: String| HeaderValue::from_str(&s).map_err(anyhow::Error::from);
        h.insert(header::CONTENT_TYPE, HeaderValue::from_static(self.media));
        h.insert(
            header::CONTENT_DISPOSITION,
            value(format!("attachment; filename=\"{name}.{extension}\""))?,
        );
        h.insert(
            "x-array-shape",
            value(format!("{},{}", self.rows, self.cols))?,
        );
        h.insert("x-array-dtype", HeaderValue::from_static("<f4"));
        let ((dx, dy), (x0, y0)) = (self.spacing, self.origin);
        h.insert("x-grid-spacing", value(format!("{dx},{dy}"))?);
        h.insert("x-grid-origin", value(format!("{x0},{y0}"))?);
        h.insert(header::VARY, HeaderValue::from_static("accept"));
        Ok(response)
    }
}

fn encode(
    blob: FieldBlob,
    solid: Option<FieldBlob>,
    field: &str,
    media: &str,
    grain: f64,
) -> anyhow::Result<Bytes> {
    let (rows, cols) = (blob.rows as usize, blob.cols as usize);
    let values = blob.into_f32()?;
    anyhow::ensure!(
        values.len() == rows * cols,
        "stored field has {} values, expected {rows} × {cols}",
        values.len()
    );
    Ok(Bytes::from(match media {
        NPY => encodings::encode_npy(&values, rows, cols),
        RAW => encodings::encode_raw_le(&values),
        _ => {
            let solid = match solid {
                Some(b) => b.into_mask()?,
                None => vec![false; values.len()],
            };
            let scale = encodings::auto_scale(field, &values, grain);
            encodings::encode_png(&values, rows, cols, &solid, scale)
        }
    }))
}

/// A body that streams `bytes` in [`CHUNK`]-sized pieces.
fn stream(bytes: Bytes) -> Body {
    let chunks: Vec<Result<Bytes, Infallible>> = (0..bytes.len())
        .step_by(CHUNK)
        .map(|start| Ok(bytes.slice(start..(start + CHUNK).min(bytes.len()))))
        .collect();
    Body::from_stream(futures_util::stream::iter(chunks))
}
