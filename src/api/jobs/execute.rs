//! Job creation (`POST /processes/{processId}/execution`) and the dry run
//! (`POST /scenarios/validate`). Both check the execute request the same way
//! ([`request::parse`]).
//!
//! The process executes asynchronously only, so every execution answers `201` with the
//! job's statusInfo, whatever `Prefer` says (OGC 1.0 /req/core/process-execute-default-
//! execution-mode and -auto-execution-mode); a `respond-async` preference is acknowledged
//! with `Preference-Applied`.

use axum::Json;
use axum::extract::State;
use axum::http::{HeaderMap, HeaderName, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use serde_json::{Value, json};

use crate::api::auth::Writer;
use crate::api::error::ApiError;
use crate::api::extract::{JsonBody, KnownProcess, Query};
use crate::api::jobs::request;
use crate::api::jobs::status::{scenario_warnings, status_info, with_warnings};
use crate::api::{AppState, PROCESS_ID};
use crate::scenario::plan::{CostEstimate, Resolution};
use crate::scenario::warnings::{self, Code, Warning, strict_problems};
use crate::storage::NewJob;
use crate::theory;

const PREFER: HeaderName = HeaderName::from_static("prefer");
const PREFERENCE_APPLIED: HeaderName = HeaderName::from_static("preference-applied");
const RESPOND_ASYNC: &str = "respond-async";

/// `?strict=`: `true` refuses a scenario with any warning (422), a comma-separated list of
/// codes only those; `false` or absent none.
#[derive(Debug, Default, Deserialize)]
pub struct StrictQuery {
    strict: Option<String>,
}

impl StrictQuery {
    /// The codes refused (`Some(None)`: all of them), or `None`.
    fn codes(&self) -> Result<Option<Option<Vec<Code>>>, ApiError> {
        match self.strict.as_deref().map(str::trim) {
            None | Some("false") => Ok(None),
            Some("true") => Ok(Some(None)),
            Some(list) => list
                .split(',')
                .map(|c| {
                    Code::parse(c.trim()).ok_or_else(|| {
                        let known: Vec<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
                        ApiError::BadRequest(format!(
                            "strict: {c:?} is not a warning code; give true, false or a comma-separated list of {}",
                            known.join(", ")
                        ))
                    })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|codes| Some(Some(codes))),
        }
    }

    /// 422 when the scenario's `warnings` include refused ones.
    fn check(&self, warnings: &[Warning]) -> Result<(), ApiError> {
        let Some(codes) = self.codes()? else {
            return Ok(());
        };
        let problems: Vec<_> = strict_problems(warnings, codes.as_deref())
            .into_iter()
            .map(|p| p.under("/inputs"))
            .collect();
        if problems.is_empty() {
            Ok(())
        } else {
            Err(ApiError::StrictWarnings(problems))
        }
    }
}

pub async fn execute(
    State(state): State<AppState>,
    Writer(caller): Writer,
    _process: KnownProcess,
    Query(strict): Query<StrictQuery>,
    headers: HeaderMap,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    strict.codes()?;
    let request = parsed_off_runtime(&state, body).await?;
    let (scenario, execution) = (request.scenario, request.execution);
    let warnings = scenario_warnings(&scenario);
    strict.check(&warnings)?;
    let id = uuid::Uuid::new_v4().to_string();
    let stored = serde_json::to_string(&scenario).map_err(anyhow::Error::from)?;
    let execution_json = serde_json::to_string(&execution).map_err(anyhow::Error::from)?;
    let job = NewJob {
        id: &id,
        process_id: PROCESS_ID,
        scenario_json: &stored,
        end_time_s: scenario.schedule.end_time_s,
        execution_json: &execution_json,
        subscribed: execution.subscriber.is_some(),
        owner: caller.owner(),
    };
    let max_queued = state.config().max_queued;
    let row = state
        .db()
        .insert_job(&job, max_queued)
        .await?
        .ok_or(ApiError::QueueFull(max_queued))?;
    state.jobs().notify_queued();
    tracing::info!(job = %id, cells = scenario.cells(), "job queued");
    let mut response = (
        StatusCode::CREATED,
        [(header::LOCATION, format!("/jobs/{id}"))],
        Json(with_warnings(status_info(&row), &warnings)),
    )
        .into_response();
    if prefers(&headers, RESPOND_ASYNC) {
        let applied = HeaderValue::from_static(RESPOND_ASYNC);
        response.headers_mut().insert(PREFERENCE_APPLIED, applied);
    }
    Ok(response)
}

/// Whether a `Prefer` header (RFC 7240) asks for `preference`.
fn prefers(headers: &HeaderMap, preference: &str) -> bool {
    headers
        .get_all(PREFER)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .filter_map(|p| p.split([';', '=']).next())
        .any(|token| token.trim().eq_ignore_ascii_case(preference))
}

pub async fn validate(
    State(state): State<AppState>,
    Query(strict): Query<StrictQuery>,
    JsonBody(body): JsonBody,
) -> Result<Json<Value>, ApiError> {
    strict.codes()?;
    let scenario = parsed_off_runtime(&state, body).await?.scenario;
    let (h0, u0, froude) = scenario.inflow_state();
    let predictions = theory::predict(&scenario.theory_input());
    let warnings = warnings::of_scenario(&scenario, &predictions);
    strict.check(&warnings)?;
    Ok(Json(json!({
        "valid": true,
        "warnings": warnings,
        "peaks": scenario.peaks_window(),
        "scenario": scenario,
        "inflow": { "thickness_m": h0, "velocity_m_s": u0, "froude": froude },
        "theory": predictions,
        "resolution": Resolution::of(&scenario, &predictions),
        "cost": CostEstimate::of(&scenario, state.threads_per_job()),
    })))
}

/// [`request::parse`] on the blocking pool: validating and rasterising large polygons is
/// CPU work that must not stall the async runtime.
async fn parsed_off_runtime(
    state: &AppState,
    body: Value,
) -> Result<request::ExecuteRequest, ApiError> {
    let config = state.config().clone();
    tokio::task::spawn_blocking(move || request::parse(&config, &body))
        .await
        .map_err(anyhow::Error::from)?
}

#[cfg(test)]
mod tests {
    use axum::http::{HeaderMap, HeaderValue};

    #[test]
    fn reads_prefer_tokens() {
        let mut headers = HeaderMap::new();
        assert!(!super::prefers(&headers, "respond-async"));
        headers.append(
            "prefer",
            HeaderValue::from_static("wait=10, Respond-Async "),
        );
        assert!(super::prefers(&headers, "respond-async"));
        let mut headers = HeaderMap::new();
        headers.append("prefer", HeaderValue::from_static("respond-sync"));
        assert!(!super::prefers(&headers, "respond-async"));
    }
}
