//! `GET /studies/{studyId}/plots/{name}`: a study's figures as SVG or PNG (`Accept`, or
//! `?format=svg|png`), drawn from its results table, partial while it runs.

use axum::extract::{Path, State};
use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::extract::Query;
use crate::api::negotiate;
use crate::api::studies::{find, table};
use serde_json::Value;

use crate::encodings::plot::{Format, SmallMultiples};
use crate::scenario::Scenario;
use crate::storage::{BlobKind, JobStatus, StudyRow};
use crate::study::plots;

pub const SVG: &str = "image/svg+xml";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotQuery {
    format: Option<String>,
    metric: Option<String>,
    parameter: Option<String>,
}

pub async fn plot(
    State(state): State<AppState>,
    caller: Caller,
    Path((id, name)): Path<(String, String)>,
    Query(q): Query<PlotQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let format = match q.format.as_deref() {
        Some("svg") => Format::Svg,
        Some("png") => Format::Png,
        Some(other) => {
            return Err(ApiError::BadRequest(format!(
                "format must be svg or png, not {other:?}"
            )));
        }
        None if negotiate::choose(&headers, &[SVG, negotiate::PNG])? == SVG => Format::Svg,
        None => Format::Png,
    };
    let bytes = match name.as_str() {
        "deposits" => {
            let (figure, _) = deposits(&state, &row).await?;
            tokio::task::spawn_blocking(move || figure.render(format)).await
        }
        _ => {
            let t = table(&state, &row).await?;
            let chart = match name.as_str() {
                "dead-zone-collapse" => plots::dead_zone_collapse(&t),
                "vacuum" => plots::vacuum(&t),
                "vacuum-froude" => plots::vacuum_froude(&t),
                "metric-vs-parameter" => {
                    let (Some(metric), Some(parameter)) = (&q.metric, &q.parameter) else {
                        return Err(ApiError::BadRequest(
                            "metric-vs-parameter needs ?metric=…&parameter=…".into(),
                        ));
                    };
                    plots::metric_vs_parameter(&t, metric, parameter)
                }
                _ => {
                    return Err(ApiError::NotFound(format!(
                        "no plot {name:?}; the plots are {}",
                        plots::PLOTS.join(", ")
                    )));
                }
            }
            .map_err(ApiError::BadRequest)?;
            tokio::task::spawn_blocking(move || chart.render(format)).await
        }
    }
    .map_err(anyhow::Error::from)?
    .map_err(anyhow::Error::from)?;
    let media = if format == Format::Svg {
        SVG
    } else {
        negotiate::PNG
    };
    Ok((
        [
            (header::CONTENT_TYPE, media.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!(
                    "inline; filename=\"{name}.{}\"",
                    if format == Format::Svg { "svg" } else { "png" }
                ),
            ),
        ],
        bytes,
    )
        .into_response())
}

/// The first successful members' final thickness on one colour scale, and whether every
/// one drains (a deposit) or not (the final state).
pub(super) async fn deposits(
    state: &AppState,
    row: &StudyRow,
) -> Result<(SmallMultiples, bool), ApiError> {
    let members = state.db().study_members(&row.id, false).await?;
    let parameters = crate::api::studies::parameters(row);
    let mut panels = Vec::new();
    let mut grain = 0.0;
    let mut drained = true;
    let db = state.db();
    for m in members
        .iter()
        .filter(|m| m.job.status == JobStatus::Successful)
        .take(plots::MAX_DEPOSIT_PANELS)
    {
        let (Some(h), Some(solid), Some(scenario)) = (
            db.field_blob(m.job.seq, BlobKind::Deposit, "h").await?,
            db.field_blob(m.job.seq, BlobKind::Solid, "solid").await?,
            db.job_scenario(m.job.seq).await?,
        ) else {
            continue;
        };
        let scenario: Scenario = serde_json::from_str(&scenario).map_err(anyhow::Error::from)?;
        grain = scenario.material.material().grain_diameter_m;
        drained &= scenario.schedule.drain_start_s.is_some();
        let values: Value = m
            .values_json
            .as_deref()
            .and_then(|v| serde_json::from_str(v).ok())
            .unwrap_or_default();
        let index = m.job.study_index.unwrap_or(0) as usize;
        panels.push(plots::deposit_panel(
            plots::member_label(&row.name, index, &parameters, &values, &scenario.name),
            &scenario,
            h.into_f32()?,
            solid.into_mask()?,
        ));
    }
    Ok((plots::deposits(&row.name, panels, grain, drained), drained))
}
