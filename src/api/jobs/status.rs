//! Job status (`statusInfo`) and dismissal.

use axum::Json;
use axum::extract::{Path, State};
use serde_json::{Value, json};

use crate::api::AppState;
use crate::api::auth::{Caller, Writer};
use crate::api::error::ApiError;
use crate::api::extract::job_id;
use crate::scenario::Scenario;
use crate::scenario::warnings::{self, Warning};
use crate::storage::{JobRow, JobStatus};
use crate::theory;

/// OGC `statusInfo` of a job, plus the solver's progress figures and, for a study member, its
/// study, index and label (the member's name after the study and its values: every member
/// has the base scenario's name). The OGC members without a value yet (`message`, `started`,
/// `finished`) are left out: their schema has no null.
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
    let mut info = json!({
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
        "owner": row.owner,
        "worker": row.worker,
        "attempts": row.attempt_workers.as_deref().map_or_else(Vec::new, |w| w.split(", ").collect()),
        "study": row.study_id.as_ref().map(|s| json!({ "studyID": s, "index": row.study_index, "label": row.study_label })),
        "links": links,
    });
    if let Some(members) = info.as_object_mut() {
        members.retain(|k, v| {
            !(v.is_null() && ["message", "started", "finished"].contains(&k.as_str()))
        });
    }
    info
}

/// statusInfo with the job's `warnings` ([`crate::scenario::warnings`]).
pub fn with_warnings(mut info: Value, warnings: &[Warning]) -> Value {
    info["warnings"] = json!(warnings);
    info
}

/// The warnings of a valid scenario ([`warnings::of_scenario`]).
pub fn scenario_warnings(scenario: &Scenario) -> Vec<Warning> {
    warnings::of_scenario(scenario, &theory::predict(&scenario.theory_input()))
}

/// A job's warnings: its result's once it has one, else its scenario's.
pub async fn job_warnings(state: &AppState, row: &JobRow) -> Result<Vec<Warning>, ApiError> {
    if row.status() == JobStatus::Successful
        && let Some(result) = state.db().job_result(row.seq).await?
    {
        let result: Value = serde_json::from_str(&result).map_err(anyhow::Error::from)?;
        return Ok(serde_json::from_value(result["warnings"].clone()).unwrap_or_default());
    }
    let Some(scenario) = state.db().job_scenario(row.seq).await? else {
        return Ok(Vec::new());
    };
    let scenario: Scenario = serde_json::from_str(&scenario).map_err(anyhow::Error::from)?;
    Ok(scenario_warnings(&scenario))
}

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

/// Looks a job up by its path id for `caller` (404 no-such-job when unknown, or another
/// client's).
pub async fn find(state: &AppState, caller: &Caller, raw_id: &str) -> Result<JobRow, ApiError> {
    let id = job_id(raw_id)?;
    match state.db().job(&id).await? {
        Some(row) if caller.sees(row.owner.as_deref()) => Ok(row),
        _ => Err(ApiError::NoSuchJob(id)),
    }
}

/// Looks up a job whose outputs may be read: dismissed jobs have none (404 no-such-job).
pub async fn find_live(
    state: &AppState,
    caller: &Caller,
    raw_id: &str,
) -> Result<JobRow, ApiError> {
    let row = find(state, caller, raw_id).await?;
    if row.status() == JobStatus::Dismissed {
        return Err(ApiError::Dismissed { id: row.id });
    }
    Ok(row)
}

pub async fn status(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let warnings = job_warnings(&state, &row).await?;
    Ok(Json(with_warnings(status_info(&row), &warnings)))
}

/// Dismisses a job the caller sees (an admin any; a submitter its own).
pub async fn dismiss(
    State(state): State<AppState>,
    Writer(caller): Writer,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let id = find(&state, &caller, &id).await?.id;
    let row = state
        .db()
        .dismiss_job(&id)
        .await?
        .ok_or_else(|| ApiError::NoSuchJob(id.clone()))?;
    state.jobs().cancel(&id);
    tracing::info!(job = %id, "job dismissed");
    Ok(Json(status_info(&row)))
}
