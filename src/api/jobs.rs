//! Job status (`statusInfo`), the job list with cursor paging, and dismissal.

use axum::Json;
use axum::extract::{Path, State};
use serde::Deserialize;
use serde_json::{Value, json};

use super::AppState;
use super::auth::Authorized;
use super::error::ApiError;
use super::extract::{Query, job_id};
use crate::storage::{JobRow, JobStatus};

/// OGC `statusInfo` of a job, plus the solver's progress figures.
pub fn status_info(row: &JobRow) -> Value {
    let id = &row.id;
    let status = row.status();
    let mut links = vec![
        json!({ "href": format!("/jobs/{id}"), "rel": "self", "type": "application/json", "title": "job status" }),
        json!({ "href": format!("/jobs/{id}/timeseries"), "rel": "related", "type": "application/json", "title": "diagnostics time series" }),
        json!({ "href": format!("/jobs/{id}/snapshots"), "rel": "related", "type": "application/json", "title": "stored snapshots" }),
    ];
    if status == JobStatus::Successful {
        links.push(json!({
            "href": format!("/jobs/{id}/results"),
            "rel": "http://www.opengis.net/def/rel/ogc/1.0/results",
            "type": "application/json",
            "title": "results",
        }));
    }
    json!({
        "jobID": id,
        "processID": row.process_id,
        "type": "process",
        "status": status,
        "message": row.message,
        "created": row.created,
        "started": row.started,
        "finished": row.finished,
        "updated": row.updated,
        "progress": row.progress.clamp(0.0, 100.0).floor() as i64,
        "simulated_time_s": row.simulated_time_s,
        "end_time_s": row.end_time_s,
        "step": row.step,
        "eta_s": row.eta_s,
        "cell_steps_per_s": row.cell_steps_per_s,
        "resumed_from_s": row.resumed_from_s,
        "study": row.study_id.as_ref().map(|s| json!({ "studyID": s, "index": row.study_index })),
        "links": links,
    })
}

/// Looks a job up by its path id (404 no-such-job when unknown).
pub async fn find(state: &AppState, raw_id: &str) -> Result<JobRow, ApiError> {
    let id = job_id(raw_id)?;
    state.db().job(&id).await?.ok_or(ApiError::NoSuchJob(id))
}

/// Looks up a job whose outputs may be read: dismissed jobs have none (404 no-such-job).
pub async fn find_live(state: &AppState, raw_id: &str) -> Result<JobRow, ApiError> {
    let row = find(state, raw_id).await?;
    if row.status() == JobStatus::Dismissed {
        return Err(ApiError::Dismissed { id: row.id });
    }
    Ok(row)
}

pub async fn status(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    Ok(Json(status_info(&find(&state, &id).await?)))
}

pub async fn dismiss(
    State(state): State<AppState>,
    _auth: Authorized,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let id = job_id(&id)?;
    let row = state
        .db()
        .dismiss_job(&id)
        .await?
        .ok_or_else(|| ApiError::NoSuchJob(id.clone()))?;
    state.jobs().cancel(&id);
    tracing::info!(job = %id, "job dismissed");
    Ok(Json(status_info(&row)))
}

pub const DEFAULT_LIMIT: u32 = 100;
pub const MAX_LIMIT: u32 = 1000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    /// Comma-separated statuses.
    status: Option<String>,
    limit: Option<u32>,
    cursor: Option<String>,
}

pub async fn list(
    State(state): State<AppState>,
    Query(q): Query<ListQuery>,
) -> Result<Json<Value>, ApiError> {
    let statuses = match q.status.as_deref() {
        None => Vec::new(),
        Some(list) => list
            .split(',')
            .map(|s| {
                JobStatus::parse(s.trim())
                    .ok_or_else(|| ApiError::BadRequest(format!("unknown status {s:?}")))
            })
            .collect::<Result<Vec<_>, _>>()?,
    };
    let limit = q.limit.unwrap_or(DEFAULT_LIMIT);
    if !(1..=MAX_LIMIT).contains(&limit) {
        return Err(ApiError::BadRequest(format!(
            "limit must be between 1 and {MAX_LIMIT}"
        )));
    }
    let cursor = match q.cursor.as_deref() {
        None => None,
        Some(c) => Some(
            c.parse::<i64>()
                .ok()
                .filter(|c| *c > 0)
                .ok_or_else(|| ApiError::BadRequest("invalid cursor".into()))?,
        ),
    };
    // One more than asked tells whether a next page exists.
    let mut rows = state.db().list_jobs(&statuses, cursor, limit + 1).await?;
    let more = rows.len() > limit as usize;
    rows.truncate(limit as usize);
    let status_param = if statuses.is_empty() {
        String::new()
    } else {
        format!(
            "&status={}",
            statuses
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(",")
        )
    };
    let mut self_href = format!("/jobs?limit={limit}{status_param}");
    if let Some(c) = cursor {
        self_href.push_str(&format!("&cursor={c}"));
    }
    let mut links = vec![
        json!({ "href": self_href, "rel": "self", "type": "application/json", "title": "this page" }),
    ];
    if let (true, Some(last)) = (more, rows.last()) {
        links.push(json!({
            "href": format!("/jobs?limit={limit}{status_param}&cursor={}", last.seq),
            "rel": "next",
            "type": "application/json",
            "title": "next page",
        }));
    }
    Ok(Json(
        json!({ "jobs": rows.iter().map(status_info).collect::<Vec<_>>(), "links": links }),
    ))
}
