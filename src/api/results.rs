//! `GET /jobs/{jobId}/results` (the result groups with links to the field outputs) and
//! `GET /jobs/{jobId}/timeseries` (JSON, or CSV with `Accept: text/csv`).

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

use super::AppState;
use super::error::ApiError;
use super::jobs::{find, find_live};
use super::negotiate::{self, CSV, JSON};
use crate::run::{Sample, series_table};
use crate::storage::{FIELD_NAMES, JobRow, JobStatus};

/// Results exist only for successful jobs: 404 result-not-ready while queued or running,
/// 409 with the reason for a failed job, 404 no-such-job once dismissed.
pub fn require_successful(row: &JobRow) -> Result<(), ApiError> {
    let id = row.id.clone();
    match row.status() {
        JobStatus::Successful => Ok(()),
        JobStatus::Accepted => Err(ApiError::ResultNotReady {
            id,
            status: "queued",
        }),
        JobStatus::Running => Err(ApiError::ResultNotReady {
            id,
            status: "running",
        }),
        JobStatus::Dismissed => Err(ApiError::Dismissed { id }),
        JobStatus::Failed => {
            let message = row
                .message
                .clone()
                .unwrap_or_else(|| "unknown reason".into());
            Err(ApiError::JobFailed { id, message })
        }
    }
}

pub async fn results(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find(&state, &id).await?;
    require_successful(&row)?;
    let stored = state
        .db()
        .job_result(row.seq)
        .await?
        .ok_or_else(|| ApiError::Dismissed { id: row.id.clone() })?;
    let mut result: Value = serde_json::from_str(&stored).map_err(anyhow::Error::from)?;
    let id = &row.id;
    let mut links = vec![
        json!({ "href": format!("/jobs/{id}/results"), "rel": "self", "type": "application/json", "title": "results" }),
        json!({ "href": format!("/jobs/{id}"), "rel": "up", "type": "application/json", "title": "job status" }),
        json!({ "href": format!("/jobs/{id}/timeseries"), "rel": "related", "type": "text/csv", "title": "diagnostics time series (CSV)" }),
        json!({ "href": format!("/jobs/{id}/snapshots"), "rel": "related", "type": "application/json", "title": "stored snapshots" }),
    ];
    for field in FIELD_NAMES {
        for media in negotiate::FIELD_TYPES {
            links.push(json!({
                "href": format!("/jobs/{id}/results/deposit?field={field}"),
                "rel": "enclosure",
                "type": media,
                "title": format!("final deposit field {field}"),
            }));
        }
    }
    result["links"] = Value::Array(links);
    Ok(Json(result))
}

pub async fn timeseries(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find_live(&state, &id).await?;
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
