//! `GET /workers`: the processes that solve jobs on this store, from their heartbeats.
//! Also the Prometheus metrics ([`metrics`]) and the health check's write probe.

pub(super) mod health_probe;
pub(super) mod metrics;

use axum::Json;
use axum::extract::State;
use serde_json::{Value, json};

use crate::api::AppState;
use crate::api::error::ApiError;

/// Heartbeats within this many renewal periods count as live.
const LIVE_PERIODS: f64 = 3.0;

/// Seconds within which a worker's last heartbeat makes it live.
pub(super) fn fresh_s(state: &AppState) -> f64 {
    LIVE_PERIODS * state.config().work.lease_renew_s
}

pub async fn list(State(state): State<AppState>) -> Result<Json<Value>, ApiError> {
    let workers = state.db().live_workers(fresh_s(&state)).await?;
    Ok(Json(json!({
        "workers": workers,
        "links": [{ "href": "/workers", "rel": "self", "type": "application/json", "title": "live workers" }],
    })))
}
