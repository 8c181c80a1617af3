//! Job creation (`POST /processes/obstacle-flow/execution`) and the dry run
//! (`POST /scenarios/validate`). Both check a `{"inputs": <scenario>}` body the same way.

use axum::Json;
use axum::extract::State;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

use super::auth::Authorized;
use super::error::ApiError;
use super::extract::JsonBody;
use super::jobs::status_info;
use super::{AppState, PROCESS_ID};
use crate::config::ServeArgs;
use crate::scenario::plan::{self, CostEstimate};
use crate::scenario::{FieldError, Scenario, escape_token};
use crate::theory;

pub async fn execute(
    State(state): State<AppState>,
    _auth: Authorized,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let scenario = checked_off_runtime(&state, body).await?;
    let id = uuid::Uuid::new_v4().to_string();
    let stored = serde_json::to_string(&scenario).map_err(anyhow::Error::from)?;
    let max_queued = state.config().max_queued;
    let row = state
        .db()
        .insert_job(
            &id,
            PROCESS_ID,
            &stored,
            scenario.schedule.end_time_s,
            max_queued,
        )
        .await?
        .ok_or(ApiError::QueueFull(max_queued))?;
    state.jobs().notify_queued();
    tracing::info!(job = %id, cells = scenario.cells(), "job queued");
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, format!("/jobs/{id}"))],
        Json(status_info(&row)),
    )
        .into_response())
}

pub async fn validate(
    State(state): State<AppState>,
    JsonBody(body): JsonBody,
) -> Result<Json<Value>, ApiError> {
    let scenario = checked_off_runtime(&state, body).await?;
    let (h0, u0, froude) = scenario.inflow_state();
    let predictions = theory::predict(&scenario.theory_input());
    Ok(Json(json!({
        "valid": true,
        "scenario": scenario,
        "inflow": { "thickness_m": h0, "velocity_m_s": u0, "froude": froude },
        "theory": predictions,
        "cost": CostEstimate::of(&scenario, state.threads_per_job()),
    })))
}

/// [`checked_scenario`] on the blocking pool: validating and rasterising large polygons is
/// CPU work that must not stall the async runtime.
async fn checked_off_runtime(state: &AppState, body: Value) -> Result<Scenario, ApiError> {
    let config = state.config().clone();
    tokio::task::spawn_blocking(move || checked_scenario(&config, &body))
        .await
        .map_err(anyhow::Error::from)?
}

/// Parses and validates `{"inputs": <scenario>}` and applies this server's limits; every
/// problem is reported with its JSON pointer in the request body.
pub fn checked_scenario(config: &ServeArgs, body: &Value) -> Result<Scenario, ApiError> {
    let invalid = |pointer: &str, reason: &str| {
        ApiError::InvalidScenario(vec![FieldError {
            pointer: pointer.into(),
            reason: reason.into(),
        }])
    };
    let object = body
        .as_object()
        .ok_or_else(|| invalid("", "the body must be an object {\"inputs\": <scenario>}"))?;
    let unknown: Vec<FieldError> = object
        .keys()
        .filter(|k| k.as_str() != "inputs")
        .map(|k| FieldError {
            pointer: format!("/{}", escape_token(k)),
            reason: "unknown member".into(),
        })
        .collect();
    if !unknown.is_empty() {
        return Err(ApiError::InvalidScenario(unknown));
    }
    let inputs = object
        .get("inputs")
        .ok_or_else(|| invalid("/inputs", "required: the scenario"))?;
    plan::accept(inputs, &config.limits()).map_err(|errors| {
        ApiError::InvalidScenario(errors.into_iter().map(|e| e.under("/inputs")).collect())
    })
}
