//! Stored snapshots and field downloads: NPY (default), raw little-endian f32 with shape
//! and grid headers, a PNG picture (a figure, or bare for programs: [`field_picture`]), an
//! ESRI ASCII grid, a GeoTIFF or an `.npz` with coordinates, chosen by the `Accept` header
//! or named by `?f=` (the links of the results do), on the grid `?grid=` names (`base`, the
//! default, or `finest`: [`finest`]). Bodies stream in chunks.

use axum::Json;

use axum::extract::{Path, State};
use axum::http::HeaderMap;
use axum::response::Response;
use bytes::Bytes;
use serde_json::{Value, json};
use tokio::sync::OwnedSemaphorePermit;

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::extract::Query;
use crate::api::fields::finest::{self, Layered};
use crate::api::fields::picture::{self, Picture};
use crate::api::fields::query::{FieldQuery, GridChoice, PictureOptions, Style};
use crate::api::fields::response::{field_response, stream};
use crate::api::fields::{stored, streamed};
use crate::api::jobs::status::{find, find_live, require_successful};
use crate::api::negotiate::{self, ASC, FIELD_TYPES, NPY, NPZ, PNG, RAW, TIFF};
use crate::encodings::{self, Grid, geotiff::FieldInfo};
use crate::run::{PEAK_FIELD_NAMES, PatchGeometry};
use crate::scenario::Scenario;
use crate::storage::{BlobKind, FIELD_NAMES, JobRow};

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

/// The snapshot index of a job: each stored snapshot with links to its fields, and where
/// the refinement patches of its fields lie (`grid=finest`).
pub async fn snapshot_list(state: &AppState, row: &JobRow) -> Result<Value, ApiError> {
    let stored = state.db().list_snapshots(row.seq).await?;
    let patches = state.db().field_patches(row.seq).await?;
    let list: Vec<Value> = stored
        .iter()
        .map(|(index, time_s)| json!({ "index": index, "time_s": time_s, "fields": FIELD_NAMES, "links": field_links(&row.id, *index) }))
        .collect();
    Ok(json!({
        "jobID": row.id,
        "snapshots": list,
        "patches": finest::patches_json(&patches),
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

pub async fn snapshot_field(
    State(state): State<AppState>,
    caller: Caller,
    Path((id, index, field)): Path<(String, String, String)>,
    Query(q): Query<FieldQuery>,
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
    if q.field.is_some() {
        return Err(ApiError::BadRequest(
            "field: a snapshot's field is named in the path".into(),
        ));
    }
    let options = q.picture()?;
    let grid = q.grid()?;
    if !FIELD_NAMES.contains(&field.as_str()) || !state.db().snapshot_exists(row.seq, index).await?
    {
        return Err(missing());
    }
    let media = negotiate::choose_field(q.f.as_deref(), &headers)?;
    let name = format!("{}-snapshot{index}-{field}", row.id);
    let kind = BlobKind::Snapshot(index);
    let asked = (media, options, grid);
    deliver(&state, (row.seq, kind, &field), asked, &name).await
}

pub async fn deposit(
    state: State<AppState>,
    caller: Caller,
    id: Path<String>,
    Query(q): Query<FieldQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let names = (BlobKind::Deposit, "deposit", &FIELD_NAMES[..]);
    result_field(state, caller, id, names, q, headers).await
}

/// `GET /jobs/{jobId}/results/peak?field=h|speed|pressure|time_h|time_speed|time_pressure`.
pub async fn peak(
    state: State<AppState>,
    caller: Caller,
    id: Path<String>,
    Query(q): Query<FieldQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let names = (BlobKind::Peak, "peak", &PEAK_FIELD_NAMES[..]);
    result_field(state, caller, id, names, q, headers).await
}

/// One field of a successful job's stored `kind` (whose fields are `names`), as asked.
async fn result_field(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    (kind, label, names): (BlobKind, &str, &[&str]),
    q: FieldQuery,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let field = q.field.clone().unwrap_or_else(|| "h".into());
    if !names.contains(&field.as_str()) {
        return Err(ApiError::BadRequest(format!(
            "field must be one of {}",
            names.join(", ")
        )));
    }
    let options = q.picture()?;
    let grid = q.grid()?;
    require_successful(&row)?;
    let media = negotiate::choose_field(q.f.as_deref(), &headers)?;
    let name = format!("{}-{label}-{field}", row.id);
    deliver(
        &state,
        (row.seq, kind, &field),
        (media, options, grid),
        &name,
    )
    .await
}

/// What a download asks for: the media type, the picture options, and the patches its
/// grid composes (empty: the base grid, as stored).
struct Asked {
    media: &'static str,
    options: PictureOptions,
    layers: Vec<PatchGeometry>,
}

/// The download of a stored field: NPY, raw f32 and GeoTIFF streamed from storage as it
/// decodes them ([`streamed::download`]), ESRI ASCII streamed from the field decoded once
/// ([`streamed::ascii`]), PNG and `.npz` encoded whole (a picture's colour scale and the
/// zip's CRC need every value), each holding a permit of [`crate::api::fields::whole`] until
/// sent. A field composed on the finest grid is encoded whole in every format
/// ([`finest`]).
async fn deliver(
    state: &AppState,
    (seq, kind, field): (i64, BlobKind, &str),
    (media, options, grid): (&'static str, PictureOptions, GridChoice),
    name: &str,
) -> Result<Response, ApiError> {
    let layers = finest::layers(state, seq, grid).await?;
    let asked = Asked {
        media,
        options,
        layers,
    };
    if asked.layers.is_empty() {
        if media == NPY || media == RAW || media == TIFF {
            return streamed::download(state, seq, kind, field, media, name).await;
        }
        if media == ASC {
            return streamed::ascii(state, seq, kind, field, name).await;
        }
    }
    let encoded = encode_field_with(state, (seq, kind, field), asked).await?;
    encoded.into_response(name)
}

/// A stored field encoded in one media type, with the grid its headers describe and the
/// permit its memory holds ([`crate::api::fields::whole`]).
pub struct EncodedField {
    pub bytes: Bytes,
    pub media: &'static str,
    grid: Grid,
    permit: Option<OwnedSemaphorePermit>,
}

/// Encodes a stored field as `media` (a PNG as the default figure).
pub async fn encode_field(
    state: &AppState,
    seq: i64,
    kind: BlobKind,
    field: &str,
    media: &'static str,
) -> Result<EncodedField, ApiError> {
    let asked = Asked {
        media,
        options: PictureOptions::default(),
        layers: Vec::new(),
    };
    encode_field_with(state, (seq, kind, field), asked).await
}

/// Encodes a stored field as `asked.media` on the grid of `asked.layers`, a PNG drawn as
/// `asked.options` say, holding a permit of whole-field work (503 when none is free);
/// decoding, composing and encoding run off the runtime.
async fn encode_field_with(
    state: &AppState,
    (seq, kind, field): (i64, BlobKind, &str),
    asked: Asked,
) -> Result<EncodedField, ApiError> {
    let Asked {
        media,
        options,
        layers,
    } = asked;
    let gone = || ApiError::NotFound(format!("field {field} is no longer stored"));
    let scenario = stored::scenario(state, seq).await?;
    let d = &scenario.domain;
    if media == PNG {
        // Refused before a permit is taken (the fields are on the scenario's grid).
        let grid = finest::grid_of(d, (d.cells_y, d.cells_x), &layers);
        picture::check_size(&grid, &options)?;
    }
    let permit = state.whole_fields().permit()?;
    let blob = Layered::read(state, seq, (kind, field), &layers)
        .await?
        .ok_or_else(gone)?;
    let grid = finest::grid_of(d, blob.base_shape(), &layers);
    let field = field.to_string();
    let bytes = if media == PNG {
        picture::check_size(&grid, &options)?;
        let drawn = Drawn {
            grid,
            options,
            layers,
        };
        let parts = picture(state, (seq, kind), field, blob, &scenario, drawn).await?;
        tokio::task::spawn_blocking(move || parts.assemble()?.encode())
            .await
            .map_err(anyhow::Error::from)??
    } else {
        let info = streamed::field_info(&scenario, kind, &field);
        if media == ASC {
            streamed::ascii_layout(&scenario, &grid)?;
        }
        tokio::task::spawn_blocking(move || encode(blob, &field, &grid, media, &info))
            .await
            .map_err(anyhow::Error::from)??
    };
    Ok(EncodedField {
        bytes: Bytes::from(bytes),
        media,
        grid,
        permit: Some(permit),
    })
}

/// How a picture is drawn: on `grid` (that of `layers`), as `options` say.
struct Drawn {
    grid: Grid,
    options: PictureOptions,
    layers: Vec<PatchGeometry>,
}

/// What a picture needs, as stored: decoded off the runtime ([`PictureParts::assemble`]).
struct PictureParts {
    field: String,
    blob: Layered,
    grid: Grid,
    solid: Option<Layered>,
    /// The thickness of a figure of another field than `h`.
    thickness: Option<Layered>,
    grain_diameter_m: f64,
    when: String,
    options: PictureOptions,
    /// Every refinement patch of the job, outlined on either grid.
    outlines: Vec<[f64; 4]>,
}

impl PictureParts {
    fn assemble(self) -> Result<Picture, ApiError> {
        let solid = match self.solid {
            Some(b) => b.into_mask()?,
            None => Vec::new(),
        };
        let values = checked(self.blob.into_f32()?, &self.grid)?;
        let thickness = match (self.options.style, self.field.as_str(), self.thickness) {
            (Style::Bare, _, _) => None,
            (Style::Figure, "h", _) => Some(values.clone()),
            (Style::Figure, _, Some(h)) => Some(checked(h.into_f32()?, &self.grid)?),
            (Style::Figure, _, None) => None,
        };
        Ok(Picture {
            field: self.field,
            values,
            grid: self.grid,
            solid,
            thickness,
            grain_diameter_m: self.grain_diameter_m,
            when: self.when,
            options: self.options,
            patches: self.outlines,
        })
    }
}

/// What a picture of `blob` needs from storage: the obstacles, the thickness (for the
/// grain-free cells of a figure), both on the picture's grid, the time the field is of and
/// the refinement patches to outline.
async fn picture(
    state: &AppState,
    (seq, kind): (i64, BlobKind),
    field: String,
    blob: Layered,
    scenario: &Scenario,
    drawn: Drawn,
) -> Result<PictureParts, ApiError> {
    let db = state.db();
    let Drawn {
        grid,
        options,
        layers,
    } = drawn;
    let solid = Layered::read(state, seq, (BlobKind::Solid, "solid"), &layers).await?;
    let thickness = match (options.style, field.as_str()) {
        (Style::Figure, f) if f != "h" => Layered::read(state, seq, (kind, "h"), &layers).await?,
        _ => None,
    };
    let outlines = finest::outlines(&db.field_patches(seq).await?);
    let when = match kind {
        BlobKind::Snapshot(index) => {
            let time = db
                .list_snapshots(seq)
                .await?
                .into_iter()
                .find(|(i, _)| *i == index);
            let t = time.map_or(String::new(), |(_, t)| format!(", t = {t:.2} s"));
            format!("snapshot {index}{t}")
        }
        _ => {
            let result: Option<serde_json::Value> = db
                .job_result(seq)
                .await?
                .and_then(|r| serde_json::from_str(&r).ok());
            let drains = scenario.schedule.drain_start_s.is_some();
            crate::api::fields::picture::result_when(
                kind == BlobKind::Peak,
                drains,
                result.as_ref(),
            )
        }
    };
    Ok(PictureParts {
        field,
        blob,
        grid,
        solid,
        thickness,
        grain_diameter_m: scenario.material.material().grain_diameter_m,
        when,
        options,
        outlines,
    })
}

impl EncodedField {
    /// The field as a streamed download named `name` (plus the media type's extension); a
    /// picture is shown in place (`inline`), other formats saved.
    pub fn into_response(mut self, name: &str) -> Result<Response, ApiError> {
        let body = stream(self.bytes.clone(), self.permit.take());
        field_response(body, self.media, &self.grid, name)
    }
}

/// A field's values, checked against the grid.
fn checked(values: Vec<f32>, grid: &Grid) -> Result<Vec<f32>, ApiError> {
    if values.len() != grid.rows * grid.cols {
        return Err(ApiError::Internal(anyhow::anyhow!(
            "stored field has {} values, expected {} × {}",
            values.len(),
            grid.rows,
            grid.cols
        )));
    }
    Ok(values)
}

/// A field in a data format (every one but PNG).
fn encode(
    blob: Layered,
    field: &str,
    grid: &Grid,
    media: &str,
    info: &FieldInfo,
) -> Result<Vec<u8>, ApiError> {
    let values = checked(blob.into_f32()?, grid)?;
    let internal = |e: &dyn std::fmt::Display| ApiError::Internal(anyhow::anyhow!("{media}: {e}"));
    Ok(match media {
        NPY => encodings::encode_npy(&values, grid.rows, grid.cols),
        RAW => encodings::encode_raw_le(&values),
        ASC => encodings::esri_ascii::encode_esri_ascii(&values, grid, info.frame.as_ref())
            .map_err(|e| ApiError::NotAcceptable(e.to_string()))?,
        TIFF => encodings::geotiff_stream::encode_geotiff(&values, grid, info)
            .map_err(|e| internal(&e))?,
        NPZ => encodings::npz::encode_npz(field, &values, grid).map_err(|e| internal(&e))?,
        other => return Err(internal(&format!("no encoder for {other}"))),
    })
}
