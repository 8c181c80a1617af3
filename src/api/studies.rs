//! Design studies: `POST /studies` (and the dry run `POST /studies/validate`), the study list,
//! a study's status, its dismissal, its results table (JSON or CSV) and its plots.

pub(super) mod plots;
pub(super) mod report;

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use serde_json::{Value, json};

use crate::api::auth::{Caller, Writer};
use crate::api::error::ApiError;
use crate::api::extract::{JsonBody, Query, paging};
use crate::api::negotiate::{self, CSV, JSON, XLSX};
use crate::api::{AppState, PROCESS_ID};
use crate::encodings::xlsx::table_xlsx;
use crate::scenario::warnings::{self, Warning};
use crate::storage::{MemberRow, NewStudy, StudyRow};
use crate::study::progress::{self, MemberProgress};
use crate::study::report::{Counts, MemberResult, results_table, table_json};
use crate::study::search::Search;
use crate::study::{Study, StudyLimits, expand};

/// This server's limits on studies.
fn limits(state: &AppState) -> StudyLimits {
    let c = state.config();
    StudyLimits {
        member: c.limits(),
        max_members: c.max_study_members,
        max_seconds: c.max_study_seconds,
        solver_threads: state.threads_per_job(),
    }
}

/// Expands and checks a study body off the async runtime (thousands of members validate
/// for a while).
async fn checked(state: &AppState, body: Value) -> Result<(Study, Value), ApiError> {
    let limits = limits(state);
    tokio::task::spawn_blocking(move || expand(&body, &limits).map(|s| (s, body)))
        .await
        .map_err(anyhow::Error::from)?
        .map_err(ApiError::InvalidStudy)
}

pub async fn create(
    State(state): State<AppState>,
    Writer(caller): Writer,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let (study, body) = checked(&state, body).await?;
    let id = uuid::Uuid::new_v4().to_string();
    let members = study
        .members
        .iter()
        .map(crate::jobs::new_member)
        .collect::<Result<Vec<_>, serde_json::Error>>()
        .map_err(anyhow::Error::from)?;
    let search_json = study.search.as_ref().map(|s| json!(s).to_string());
    let row = state
        .db()
        .insert_study(NewStudy {
            id: &id,
            name: &study.name,
            spec_json: &body.to_string(),
            parameters_json: &json!(study.parameters).to_string(),
            search_json: search_json.as_deref(),
            process_id: PROCESS_ID,
            members,
            owner: caller.owner(),
        })
        .await?;
    state.jobs().notify_queued();
    tracing::info!(study = %id, members = study.members.len(), "study queued");
    let info = study_info(&state, &row).await?;
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, format!("/studies/{id}"))],
        Json(info),
    )
        .into_response())
}

pub async fn validate(
    State(state): State<AppState>,
    JsonBody(body): JsonBody,
) -> Result<Json<Value>, ApiError> {
    let (study, _) = checked(&state, body).await?;
    let threads = state.threads_per_job();
    let warnings: Vec<Warning> = match (&study.search, study.members.first()) {
        (Some(s), Some(m)) => warnings::of_search(&m.scenario, &s.pointer, s.tolerance)
            .into_iter()
            .collect(),
        _ => Vec::new(),
    };
    Ok(Json(json!({
        "valid": true,
        "warnings": warnings,
        "name": study.name,
        "parameters": study.parameters,
        "members": study.members.len(),
        "values": study.members.iter().map(|m| m.values.iter().cloned().collect::<serde_json::Map<_, _>>()).collect::<Vec<_>>(),
        "cost": { "estimated_seconds": study.estimated_seconds(threads), "solver_threads": threads },
    })))
}

/// A study by its path id for `caller` (404 when unknown, or another client's).
pub(super) async fn find(
    state: &AppState,
    caller: &Caller,
    raw: &str,
) -> Result<StudyRow, ApiError> {
    let id = uuid::Uuid::parse_str(raw)
        .map(|u| u.to_string())
        .map_err(|_| ApiError::NoSuchStudy(raw.to_string()))?;
    match state.db().study(&id).await? {
        Some(row) if caller.sees(row.owner.as_deref()) => Ok(row),
        _ => Err(ApiError::NoSuchStudy(id)),
    }
}

pub(super) fn parameters(row: &StudyRow) -> Vec<String> {
    serde_json::from_str(&row.parameters).unwrap_or_default()
}

fn values(m: &MemberRow) -> Value {
    m.values_json
        .as_deref()
        .and_then(|v| serde_json::from_str(v).ok())
        .unwrap_or_else(|| json!({}))
}

/// A study's status document: status and counts from its members, progress, ETA, members.
async fn study_info(state: &AppState, row: &StudyRow) -> Result<Value, ApiError> {
    let members = state.db().study_members(&row.id, false).await?;
    let counts = Counts::of(members.iter().map(|m| m.job.status.as_str()));
    let progress: Vec<MemberProgress> = members
        .iter()
        .map(|m| MemberProgress {
            status: m.job.status.as_str(),
            percent: m.job.progress,
            started: m.job.started.as_deref(),
            finished: m.job.finished.as_deref(),
            reused: m.reused_from.is_some(),
        })
        .collect();
    let id = &row.id;
    let search: Option<Search> = row
        .search
        .as_deref()
        .and_then(|s| serde_json::from_str(s).ok());
    let status = match &search {
        Some(s) => counts.search_status(row.dismissed, s.done),
        None => counts.status(row.dismissed),
    };
    let mut info = json!({
        "studyID": id,
        "name": row.name,
        "status": status,
        "created": row.created,
        "owner": row.owner,
        "progress": progress::percent(&progress).floor() as i64,
        "eta_s": progress::eta_s(&progress),
        "counts": counts,
        "parameters": parameters(row),
        "members": members.iter().map(|m| json!({
            "index": m.job.study_index,
            "jobID": m.job.id,
            "status": m.job.status,
            "progress": m.job.progress.clamp(0.0, 100.0).floor() as i64,
            "values": values(m),
            "reused": m.reused_from.is_some(),
        })).collect::<Vec<_>>(),
        "links": [
            { "href": format!("/studies/{id}"), "rel": "self", "type": JSON, "title": "study status" },
            { "href": format!("/studies/{id}/results"), "rel": "related", "type": JSON, "title": "results table" },
            { "href": format!("/studies/{id}/results?f=csv"), "rel": "alternate", "type": CSV, "title": "results table (CSV)" },
            { "href": format!("/studies/{id}/results?f=xlsx"), "rel": "alternate", "type": XLSX, "title": "results table (XLSX)" },
            { "href": format!("/studies/{id}/report"), "rel": "alternate", "type": "text/html", "title": "study report" },
        ],
    });
    if let Some(s) = search {
        info["warnings"] = json!(search_warnings(row, &s));
        info["search"] = json!(s);
    }
    Ok(info)
}

/// The warnings of a search study's question (`search_tolerance_finer_than_cell`).
fn search_warnings(row: &StudyRow, search: &Search) -> Vec<Warning> {
    let spec: Value = serde_json::from_str(&row.spec).unwrap_or_default();
    let Ok(base) = crate::scenario::parse_scenario(&spec["base"]) else {
        return Vec::new();
    };
    warnings::of_search(&base, &search.pointer, search.tolerance)
        .into_iter()
        .collect()
}

pub async fn status(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find(&state, &caller, &id).await?;
    Ok(Json(study_info(&state, &row).await?))
}

/// Dismisses a study the caller sees (an admin any; a submitter its own) and its members.
pub async fn dismiss(
    State(state): State<AppState>,
    Writer(caller): Writer,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let running = state
        .db()
        .dismiss_study(&row.id)
        .await?
        .ok_or_else(|| ApiError::NoSuchStudy(row.id.clone()))?;
    for job in &running {
        state.jobs().cancel(job);
    }
    tracing::info!(study = %row.id, "study dismissed");
    let row = find(&state, &caller, &row.id).await?;
    Ok(Json(study_info(&state, &row).await?))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListQuery {
    limit: Option<u32>,
    cursor: Option<String>,
}

/// The study list; a non-admin client's shows only its own studies.
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
    Query(q): Query<ListQuery>,
) -> Result<Json<Value>, ApiError> {
    let (limit, cursor) = paging(q.limit, q.cursor.as_deref())?;
    let scope = caller.scope();
    let mut rows = state.db().list_studies(scope, cursor, limit + 1).await?;
    let more = rows.len() > limit as usize;
    rows.truncate(limit as usize);
    let mut studies = Vec::with_capacity(rows.len());
    for row in &rows {
        studies.push(study_info(&state, row).await?);
    }
    let mut links =
        vec![json!({ "href": format!("/studies?limit={limit}"), "rel": "self", "type": JSON })];
    if let (true, Some(last)) = (more, rows.last()) {
        links.push(json!({
            "href": format!("/studies?limit={limit}&cursor={}", last.seq),
            "rel": "next", "type": JSON, "title": "next page",
        }));
    }
    Ok(Json(json!({ "studies": studies, "links": links })))
}

/// The results table of a study (partial while it runs).
pub(super) async fn table(
    state: &AppState,
    row: &StudyRow,
) -> Result<crate::encodings::csv::Table, ApiError> {
    let members = state.db().study_members(&row.id, true).await?;
    let values: Vec<Value> = members.iter().map(values).collect();
    let results: Vec<Option<Value>> = members
        .iter()
        .map(|m| {
            m.result_json
                .as_deref()
                .and_then(|r| serde_json::from_str(r).ok())
        })
        .collect();
    let rows: Vec<MemberResult> = members
        .iter()
        .zip(&values)
        .zip(&results)
        .map(|((m, v), r)| MemberResult {
            index: m.job.study_index.unwrap_or(0) as usize,
            job_id: &m.job.id,
            status: m.job.status.as_str(),
            values: v,
            result: r.as_ref(),
            reused: m.reused_from.is_some(),
        })
        .collect();
    Ok(results_table(&parameters(row), &rows))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultsQuery {
    /// `json`, `csv` or `xlsx`, overriding `Accept` (a link in a page cannot set it).
    f: Option<String>,
}

/// The results table's formats: (`f`, media type).
const TABLE_FORMATS: [(&str, &str); 3] = [("json", JSON), ("csv", CSV), ("xlsx", XLSX)];

pub async fn results(
    State(state): State<AppState>,
    caller: Caller,
    Path(id): Path<String>,
    Query(q): Query<ResultsQuery>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let row = find(&state, &caller, &id).await?;
    let format = match q.f.as_deref() {
        None => negotiate::choose(&headers, &TABLE_FORMATS.map(|(_, m)| m))?,
        Some(f) => TABLE_FORMATS
            .iter()
            .find(|(name, _)| *name == f)
            .map(|(_, m)| *m)
            .ok_or_else(|| ApiError::BadRequest("f must be one of json, csv, xlsx".into()))?,
    };
    let table = table(&state, &row).await?;
    if format == CSV {
        return Ok((
            [(header::CONTENT_TYPE, "text/csv; charset=utf-8")],
            table.to_csv(),
        )
            .into_response());
    }
    if format == XLSX {
        let about = vec![
            ("study".to_string(), row.name.clone()),
            ("studyID".into(), row.id.clone()),
            ("study created".into(), row.created.clone()),
            ("chuteflow version".into(), env!("CARGO_PKG_VERSION").into()),
            (
                "git revision".into(),
                crate::study::report_html::GIT_REVISION.into(),
            ),
            (
                "solver threads per job".into(),
                state.threads_per_job().to_string(),
            ),
            (
                "generated".into(),
                chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            ),
        ];
        let bytes = tokio::task::spawn_blocking(move || table_xlsx(&table, &about))
            .await
            .map_err(anyhow::Error::from)?
            .map_err(anyhow::Error::from)?;
        return Ok((
            [
                (header::CONTENT_TYPE, XLSX.to_string()),
                (
                    header::CONTENT_DISPOSITION,
                    "attachment; filename=\"results.xlsx\"".to_string(),
                ),
            ],
            bytes,
        )
            .into_response());
    }
    let mut doc = table_json(&table);
    doc["studyID"] = json!(row.id);
    doc["status"] = study_info(&state, &row).await?["status"].clone();
    Ok(Json(doc).into_response())
}
