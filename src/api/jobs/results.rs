//! `GET /jobs/{jobId}/results`, presented as the execute request asked (OGC 1.0, table 11):
//! a results document (`response: document`) mapping each requested output to a qualified
//! value or a link; or raw: one output by value as itself, every output by reference as
//! `204` with `Link` headers, several as `multipart/related`. Also the `result` output on its
//! own and `GET /jobs/{jobId}/timeseries` (JSON, or CSV with `Accept: text/csv`).

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use base64::Engine;
use serde_json::{Map, Value, json};

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::fields::downloads::{EncodedField, encode_field, snapshot_list};
use crate::api::jobs::request::{Execution, Requested, ResponseMode, Transmission};
use crate::api::jobs::status::{find, find_live, require_successful};
use crate::api::negotiate::{self, CSV, JSON};
use crate::api::ogc::outputs::Output;
use crate::run::{PEAK_FIELD_NAMES, Sample, series_table};
use crate::storage::{BlobKind, FIELD_NAMES, JobRow};

pub async fn results(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    require_successful(&row)?;
    let execution: Execution = match state.db().execution(row.seq).await? {
        Some(stored) => serde_json::from_str(&stored).map_err(anyhow::Error::from)?,
        None => Execution::default(),
    };
    let requested = &execution.outputs;
    if execution.response == ResponseMode::Document {
        let mut document = Map::new();
        for r in requested {
            let entry = match r.transmission {
                Transmission::Reference => r.output.link(&row.id, &r.media),
                Transmission::Value => content(&state, &row, r).await?.qualified(),
            };
            document.insert(r.output.id().to_string(), entry);
        }
        return Ok(Json(Value::Object(document)).into_response());
    }
    let by_value: Vec<&Requested> = requested
        .iter()
        .filter(|r| r.transmission == Transmission::Value)
        .collect();
    match by_value.as_slice() {
        [] => Ok(links_only(&row, requested)?),
        [one] if requested.len() == 1 => content(&state, &row, one).await?.into_response(&row),
        _ => multipart(&state, &row, requested).await,
    }
}

/// The `result` output: the result groups with links to every download.
pub async fn result(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find(&state, &caller, &id).await?;
    require_successful(&row)?;
    Ok(Json(result_value(&state, &row).await?))
}

/// One output's content.
enum Content {
    Json(Value),
    Field(EncodedField),
}

async fn content(state: &AppState, row: &JobRow, r: &Requested) -> Result<Content, ApiError> {
    Ok(match r.output {
        Output::Result => Content::Json(result_value(state, row).await?),
        Output::Snapshots => Content::Json(snapshot_list(state, row).await?),
        Output::Deposit => {
            let media = r.output.media(&r.media);
            Content::Field(encode_field(state, row.seq, BlobKind::Deposit, "h", media).await?)
        }
    })
}

impl Content {
    /// The content as an OGC qualified value (binary content base64-encoded).
    fn qualified(self) -> Value {
        match self {
            Content::Json(value) => json!({ "mediaType": JSON, "value": value }),
            Content::Field(f) => json!({
                "mediaType": f.media,
                "encoding": "base64",
                "value": base64::engine::general_purpose::STANDARD.encode(&f.bytes),
            }),
        }
    }

    fn media(&self) -> &'static str {
        match self {
            Content::Json(_) => JSON,
            Content::Field(f) => f.media,
        }
    }

    fn into_bytes(self) -> Vec<u8> {
        match self {
            Content::Json(value) => value.to_string().into_bytes(),
            Content::Field(f) => f.bytes.to_vec(),
        }
    }

    fn into_response(self, row: &JobRow) -> Result<Response, ApiError> {
        match self {
            Content::Json(value) => Ok(Json(value).into_response()),
            Content::Field(f) => f.into_response(&format!("{}-deposit-h", row.id)),
        }
    }
}

/// `204 No Content` with a `Link` header per output.
fn links_only(row: &JobRow, requested: &[Requested]) -> Result<Response, ApiError> {
    let mut response = StatusCode::NO_CONTENT.into_response();
    for r in requested {
        let link = format!(
            "<{}>; rel=\"item\"; type=\"{}\"; title=\"{}\"",
            r.output.href(&row.id, &r.media),
            r.media,
            r.output.id()
        );
        let value = HeaderValue::from_str(&link).map_err(anyhow::Error::from)?;
        response.headers_mut().append(header::LINK, value);
    }
    Ok(response)
}

/// RFC 2387 `multipart/related`: one part per output, `Content-ID` its id; an output by
/// reference is an empty part with `Content-Location`.
async fn multipart(
    state: &AppState,
    row: &JobRow,
    requested: &[Requested],
) -> Result<Response, ApiError> {
    let boundary = format!("chuteflow-{}", uuid::Uuid::new_v4().simple());
    let mut body = Vec::new();
    let mut root_type = None;
    for r in requested {
        let id = r.output.id();
        let (media, location, bytes) = match r.transmission {
            Transmission::Reference => {
                let href = r.output.href(&row.id, &r.media);
                (r.output.media(&r.media), Some(href), Vec::new())
            }
            Transmission::Value => {
                let content = content(state, row, r).await?;
                (content.media(), None, content.into_bytes())
            }
        };
        root_type.get_or_insert(media);
        body.extend(
            format!("--{boundary}\r\nContent-ID: <{id}>\r\nContent-Type: {media}\r\n").bytes(),
        );
        if let Some(location) = location {
            body.extend(format!("Content-Location: {location}\r\n").bytes());
        }
        body.extend(b"\r\n");
        body.extend(bytes);
        body.extend(b"\r\n");
    }
    body.extend(format!("--{boundary}--\r\n").bytes());
    let content_type = format!(
        "multipart/related; boundary=\"{boundary}\"; type=\"{}\"",
        root_type.unwrap_or(JSON)
    );
    Ok(([(header::CONTENT_TYPE, content_type)], body).into_response())
}

/// The stored result groups with links to the time series, the snapshots and every field
/// of the deposit and every peak field in every media type.
async fn result_value(state: &AppState, row: &JobRow) -> Result<Value, ApiError> {
    let stored = state
        .db()
        .job_result(row.seq)
        .await?
        .ok_or_else(|| ApiError::Dismissed { id: row.id.clone() })?;
    let mut result: Value = serde_json::from_str(&stored).map_err(anyhow::Error::from)?;
    let id = &row.id;
    let mut links = vec![
        json!({ "href": format!("/jobs/{id}/results/result"), "rel": "self", "type": JSON, "title": "result" }),
        json!({ "href": format!("/jobs/{id}"), "rel": "up", "type": JSON, "title": "job status" }),
        json!({ "href": format!("/jobs/{id}/timeseries"), "rel": "related", "type": CSV, "title": "diagnostics time series (CSV)" }),
        json!({ "href": format!("/jobs/{id}/snapshots"), "rel": "related", "type": JSON, "title": "stored snapshots" }),
    ];
    let deposit = FIELD_NAMES.map(|f| ("deposit", "final deposit", f));
    let peak = PEAK_FIELD_NAMES.map(|f| ("peak", "peak", f));
    for (route, what, field) in deposit.into_iter().chain(peak) {
        for media in negotiate::FIELD_TYPES {
            let f = negotiate::field_format(media).unwrap_or_default();
            links.push(json!({
                "href": format!("/jobs/{id}/results/{route}?field={field}&f={f}"),
                "rel": "enclosure",
                "type": media,
                "title": format!("{what} field {field}"),
            }));
        }
    }
    result["links"] = Value::Array(links);
    let patches = state.db().field_patches(row.seq).await?;
    result["patches"] = crate::api::fields::finest::patches_json(&patches);
    Ok(result)
}

pub async fn timeseries(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find_live(&state, &caller, &id).await?;
    let format = negotiate::choose(&headers, &[JSON, CSV])?;
    let samples: Vec<Value> = state
        .db()
        .samples(row.seq)
        .await?
        .iter()
        .map(|s| serde_json::from_str(s))
        .collect::<Result<_, _>>()
        .map_err(anyhow::Error::from)?;
    if format == CSV {
        let series: Vec<Sample> = samples
            .iter()
            .map(|s| serde_json::from_value(s.clone()))
            .collect::<Result<_, _>>()
            .map_err(anyhow::Error::from)?;
        return Ok((
            [(header::CONTENT_TYPE, "text/csv; charset=utf-8")],
            series_table(&series).to_csv(),
        )
            .into_response());
    }
    Ok(Json(json!({
        "jobID": row.id,
        "status": row.status(),
        "samples": samples,
        "links": [
            { "href": format!("/jobs/{}/timeseries", row.id), "rel": "alternate", "type": CSV, "title": "as CSV" },
        ],
    }))
    .into_response())
}
