//! `GET /studies/{studyId}/report`: the study's self-contained, print-ready HTML report
//! ([`crate::study::report_html`]), partial while it runs.

use axum::extract::{Path, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde_json::Value;

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::studies::plots::deposits;
use crate::api::studies::{find, parameters, table};
use crate::study::plots;
use crate::study::report_html::{GIT_REVISION, Provenance, ReportInput, ReportMember, render};
use crate::study::search::Search;

pub async fn report(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let t = table(&state, &row).await?;
    let db = state.db();
    let mut members = Vec::new();
    for m in db.study_members(&row.id, true).await? {
        let parse = |s: &Option<String>| s.as_deref().and_then(|s| serde_json::from_str(s).ok());
        members.push(ReportMember {
            index: m.job.study_index.unwrap_or(0) as usize,
            job_id: m.job.id.clone(),
            status: m.job.status.as_str().to_string(),
            values: parse(&m.values_json).unwrap_or(Value::Null),
            result: parse(&m.result_json),
            scenario_json: db.job_scenario(m.job.seq).await?,
        });
    }
    let (deposits, drained) = deposits(&state, &row).await?;
    let search: Option<Search> = row
        .search
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok());
    let config = state.config();
    let input = ReportInput {
        name: row.name.clone(),
        spec: serde_json::from_str(&row.spec).unwrap_or(Value::Null),
        parameters: parameters(&row),
        search,
        members,
        plots: Vec::new(),
        downloads: ["csv", "xlsx"]
            .map(|f| {
                (
                    f.to_uppercase(),
                    format!("/studies/{}/results?f={f}", row.id),
                )
            })
            .to_vec(),
        provenance: Provenance {
            version: env!("CARGO_PKG_VERSION").into(),
            git_revision: GIT_REVISION.into(),
            cpu_level: state.cpu_level().name().into(),
            settings: vec![
                (
                    "solver threads per job".into(),
                    state.threads_per_job().to_string(),
                ),
                ("workers".into(), config.workers.to_string()),
                ("study".into(), row.id.clone()),
                ("study created".into(), row.created.clone()),
            ],
            generated: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
        },
        table: t,
    };
    let html = tokio::task::spawn_blocking(move || {
        let mut input = input;
        input.plots = plots::report_figures(&input.table, &deposits, drained);
        render(&input)
    })
    .await
    .map_err(anyhow::Error::from)?;
    Ok(([(header::CONTENT_TYPE, "text/html; charset=utf-8")], html).into_response())
}
