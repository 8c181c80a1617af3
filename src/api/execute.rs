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
use crate::runner::theory_input;
use crate::scenario::{FieldError, Scenario, parse_scenario};
use crate::solver::config::viscous_step_limit_s;
use crate::solver::material::GRAVITY;
use crate::storage::jobs;
use crate::theory;

/// Solver throughput assumed by cost estimates, per solver thread (cell-steps/s): the
/// benchmark's 1.2e8 cell-steps/s on 2 threads of this machine (its medians are 1.28–1.41e8,
/// docs/performance.md), shared evenly.
pub const THROUGHPUT_PER_THREAD: f64 = 6.0e7;
/// Most time steps a job may need (the paper's case needs 6e5).
pub const MAX_STEPS: f64 = 1e9;
/// Wave speeds near the obstacle exceed the inflow's (the flow thickens there).
pub const WAVE_SPEED_SAFETY: f64 = 1.5;
/// Thickness near the obstacle relative to the inflow's, for the viscous time-step limit
/// (the paper's cases reach 3–4 h0 against the block).
pub const THICKENING: f64 = 4.0;

/// Time steps a scenario needs (s): the CFL limit of the inflow wave speed with a safety
/// factor, the explicit viscous limit min(dx, dy)²/(4 ν √h) of the solver at a thickened
/// inflow, and the cap.
struct TimeSteps {
    cfl_s: f64,
    viscous_s: f64,
    /// The smallest of the three: what the solver will take.
    dt_s: f64,
}

fn time_steps(s: &Scenario) -> TimeSteps {
    let (h0, u0, _) = s.inflow_state();
    let wave_speed = WAVE_SPEED_SAFETY * (u0.abs() + (GRAVITY * h0 * s.zeta().cos()).sqrt());
    let dx = s.domain.length_m / s.domain.cells_x as f64;
    let dy = s.domain.width_m / s.domain.cells_y as f64;
    let cfl_s = s.numerics.cfl * dx.min(dy) / wave_speed;
    let nu = s.material.material().nu(s.zeta());
    let viscous_s = viscous_step_limit_s(dx.min(dy), nu, THICKENING * h0);
    let limit = cfl_s.min(viscous_s);
    let dt_s = s
        .numerics
        .max_time_step_s
        .map_or(limit, |cap| cap.min(limit));
    TimeSteps {
        cfl_s,
        viscous_s,
        dt_s,
    }
}

pub async fn execute(
    State(state): State<AppState>,
    _auth: Authorized,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let scenario = checked_scenario(state.config(), &body)?;
    let id = uuid::Uuid::new_v4().to_string();
    let stored = serde_json::to_string(&scenario).map_err(anyhow::Error::from)?;
    let max_queued = state.config().max_queued;
    let row = jobs::insert(
        state.db().pool(),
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
    let scenario = checked_scenario(state.config(), &body)?;
    let (h0, u0, froude) = scenario.inflow_state();
    let predictions = theory::predict(&theory_input(&scenario));
    Ok(Json(json!({
        "valid": true,
        "scenario": scenario,
        "inflow": { "thickness_m": h0, "velocity_m_s": u0, "froude": froude },
        "theory": predictions,
        "cost": estimate(&scenario, state.threads_per_job()),
    })))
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
            pointer: format!("/{}", escape_pointer(k)),
            reason: "unknown member".into(),
        })
        .collect();
    if !unknown.is_empty() {
        return Err(ApiError::InvalidScenario(unknown));
    }
    let inputs = object
        .get("inputs")
        .ok_or_else(|| invalid("/inputs", "required: the scenario"))?;
    let scenario = parse_scenario(inputs).map_err(|errors| {
        ApiError::InvalidScenario(
            errors
                .0
                .into_iter()
                .map(|e| FieldError {
                    pointer: format!("/inputs{}", e.pointer),
                    reason: e.reason,
                })
                .collect(),
        )
    })?;
    let problems = limit_problems(config, &scenario);
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(ApiError::InvalidScenario(problems))
    }
}

/// This server's limits on a valid scenario.
fn limit_problems(config: &ServeArgs, s: &Scenario) -> Vec<FieldError> {
    let mut problems = Vec::new();
    let cells = s.domain.cells_x.saturating_mul(s.domain.cells_y);
    if cells > config.max_cells {
        problems.push(FieldError {
            pointer: "/inputs/domain".into(),
            reason: format!(
                "cells_x × cells_y = {cells} exceeds this server's limit of {} cells",
                config.max_cells
            ),
        });
    }
    let (end, interval) = (s.schedule.end_time_s, s.schedule.snapshot_interval_s);
    if interval > 0.0 && end.is_finite() {
        let snapshots = (end / interval).floor() + 1.0;
        if snapshots > config.max_snapshots as f64 {
            problems.push(FieldError {
                pointer: "/inputs/schedule/snapshot_interval_s".into(),
                reason: format!(
                    "end_time_s / snapshot_interval_s + 1 = {snapshots} snapshots exceeds this server's limit of {}",
                    config.max_snapshots
                ),
            });
        }
    }
    let deposit_phase_s = s
        .schedule
        .drain_start_s
        .map_or(0.0, |start| (end - start).max(0.0));
    for (field, cap, span, span_name) in [
        (
            "max_time_step_s",
            s.numerics.max_time_step_s,
            end,
            "end_time_s",
        ),
        (
            "deposit_max_time_step_s",
            s.numerics.deposit_max_time_step_s,
            deposit_phase_s,
            "(end_time_s - drain_start_s)",
        ),
    ] {
        let steps = cap.map_or(0.0, |cap| span / cap);
        if steps > MAX_STEPS {
            problems.push(FieldError {
                pointer: format!("/inputs/numerics/{field}"),
                reason: format!(
                    "{span_name} / {field} = {steps:.3e} steps exceeds {MAX_STEPS:e}; use a larger cap or null"
                ),
            });
            return problems;
        }
    }
    // Near ζ1, ν (2.11) grows without bound and the explicit viscous limit shrinks the step:
    // a job that would need more than MAX_STEPS steps is refused rather than left running.
    let dt = time_steps(s);
    let deposit_dt_s = s
        .numerics
        .deposit_max_time_step_s
        .map_or(dt.dt_s, |cap| cap.min(dt.dt_s));
    let steps = (end - deposit_phase_s) / dt.dt_s + deposit_phase_s / deposit_dt_s;
    if steps.is_nan() || steps > MAX_STEPS {
        let (pointer, cause) = if dt.viscous_s <= dt.cfl_s {
            (
                "/inputs/slope_deg",
                format!(
                    "the viscous time-step limit is {:.3e} s at this slope (ν of (2.11) grows without bound towards zeta1); choose a slope further from zeta1 or coarser cells",
                    dt.viscous_s
                ),
            )
        } else {
            (
                "/inputs/domain",
                format!(
                    "the CFL time step is {:.3e} s; use coarser cells or a shorter end_time_s",
                    dt.cfl_s
                ),
            )
        };
        problems.push(FieldError {
            pointer: pointer.into(),
            reason: format!(
                "the run would need about {steps:.3e} time steps to end_time_s, more than {MAX_STEPS:e}: {cause}"
            ),
        });
    }
    problems
}

fn escape_pointer(key: &str) -> String {
    key.replace('~', "~0").replace('/', "~1")
}

/// Cost estimate of a scenario: steps from the smallest of the CFL limit of the inflow wave
/// speed (with a safety factor for thickening at the obstacle), the viscous limit and the
/// time-step cap; seconds from the benchmark throughput.
pub fn estimate(s: &Scenario, threads: usize) -> Value {
    let dt = time_steps(s).dt_s;
    // Finite even for degenerate inputs (JSON has no infinity).
    let steps = (s.schedule.end_time_s / dt).ceil().min(f64::MAX);
    let throughput = THROUGHPUT_PER_THREAD * threads as f64;
    let cells = s.cells();
    json!({
        "cells": cells,
        "time_step_s": dt,
        "estimated_steps": steps,
        "solver_threads": threads,
        "throughput_cell_steps_per_s": throughput,
        "estimated_seconds": (cells as f64 * steps / throughput).min(f64::MAX),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_case_estimate() {
        let s = Scenario::default();
        let e = estimate(&s, 2);
        // The paper's cap of 1e-4 s binds at 1200 × 360: 6e5 steps of 432 000 cells.
        assert_eq!(e["estimated_steps"], json!(600_000.0));
        let secs = e["estimated_seconds"].as_f64().unwrap();
        assert!((secs - 432_000.0 * 6e5 / 1.2e8).abs() < 1e-6, "{secs}");
    }
}
