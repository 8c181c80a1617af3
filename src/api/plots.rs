//! `GET /studies/{studyId}/plots/{name}`: a study's figures as SVG or PNG (`Accept`, or
//! `?format=svg|png`), drawn from its results table, partial while it runs.

use axum::extract::{Path, State};
use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;

use super::AppState;
use super::error::ApiError;
use super::extract::Query;
use super::negotiate;
use super::studies::{find, table};
use crate::encodings::plot::{Format, Panel, SmallMultiples};
use crate::encodings::ColourScale;
use crate::scenario::Scenario;
use crate::storage::{BlobKind, StudyRow};
use crate::study::plots;

pub const SVG: &str = "image/svg+xml";

/// Most members shown side by side in `deposits`.
pub const MAX_DEPOSIT_PANELS: usize = 9;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotQuery {
    format: Option<String>,
    metric: Option<String>,
    parameter: Option<String>,
}

pub async fn plot(
    State(state): State<AppState>,
    Path((id, name)): Path<(String, String)>,
    Query(q): Query<PlotQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find(&state, &id).await?;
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
            let figure = deposits(&state, &row).await?;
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
    let media = if format == Format::Svg { SVG } else { negotiate::PNG };
    Ok((
        [
            (header::CONTENT_TYPE, media.to_string()),
            (header::CONTENT_DISPOSITION, format!("inline; filename=\"{name}.{}\"", if format == Format::Svg { "svg" } else { "png" })),
        ],
        bytes,
    )
        .into_response())
}

/// The first successful members' deposit thickness on one colour scale.
async fn deposits(state: &AppState, row: &StudyRow) -> Result<SmallMultiples, ApiError> {
    let members = state.db().study_members(&row.id, false).await?;
    let mut panels = Vec::new();
    let mut grain = 0.0;
    for m in members.iter().filter(|m| m.job.status == "successful").take(MAX_DEPOSIT_PANELS) {
        let db = state.db();
        let (Some(h), Some(solid), Some(scenario)) = (
            db.field_blob(m.job.seq, BlobKind::Deposit, "h").await?,
            db.field_blob(m.job.seq, BlobKind::Solid, "solid").await?,
            db.job_scenario(m.job.seq).await?,
        ) else {
            continue;
        };
        let scenario: Scenario = serde_json::from_str(&scenario).map_err(anyhow::Error::from)?;
        grain = scenario.material.material().grain_diameter_m;
        let (rows, cols) = (h.rows as usize, h.cols as usize);
        let values = m.values_json.clone().unwrap_or_default();
        panels.push(Panel {
            title: format!("#{} {}", m.job.study_index.unwrap_or(0), values.trim_matches(|c| c == '{' || c == '}')),
            values: h.into_f32()?,
            solid: solid.into_mask()?,
            rows,
            cols,
            length_m: scenario.domain.length_m,
            width_m: scenario.domain.width_m,
        });
    }
    let max = panels
        .iter()
        .flat_map(|p| p.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold(1e-6f32, f32::max);
    Ok(SmallMultiples {
        title: format!("{}: deposit thickness (first {} successful members)", row.name, panels.len()),
        panels,
        scale: ColourScale::Thickness {
            max_m: max,
            grain_free_below_m: grain as f32,
        },
        range: (0.0, max),
        bar_label: "deposit thickness h (m); grain-free purple, obstacle grey".into(),
    })
}
