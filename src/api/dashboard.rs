//! The web dashboard (issue 11), served by the service itself: plain HTML, CSS and ES2020
//! modules embedded in the binary (`src/dashboard/`), no build step and nothing fetched from
//! elsewhere. Two small JSON helpers feed it what the OGC API does not say: the server's
//! capabilities and example scenarios (`/dashboard/api/config`) and the stored scenarios of
//! listed jobs (`/dashboard/api/scenarios?ids=…`, for names, grids and obstacle outlines).
//!
//! `GET /` with a browser's `Accept` (text/html preferred over JSON) is redirected here.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use axum::Json;
use axum::extract::{Path, Request, State};
use axum::handler::Handler;
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::middleware::{Next, from_fn};
use axum::response::{IntoResponse, Redirect, Response};
use serde::Deserialize;
use serde_json::{Value, json};

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::extract::Query;
use crate::api::negotiate::{self, JSON};

/// Where the dashboard lives.
pub const DASHBOARD_PATH: &str = "/dashboard";
const HTML: &str = "text/html";

const HTML_UTF8: &str = "text/html; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";
const JS: &str = "text/javascript; charset=utf-8";
const SVG: &str = "image/svg+xml";

/// `(name, media type)` → `(name, media type, the file src/dashboard/name)`.
macro_rules! asset {
    ($name:literal, $media:expr) => {
        ($name, $media, include_str!(concat!("../dashboard/", $name)))
    };
}

/// `(file name, media type, content)` of every asset; `index.html` is also `/dashboard`.
const ASSETS: &[(&str, &str, &str)] = &[
    asset!("index.html", HTML_UTF8),
    asset!("style.css", CSS),
    asset!("favicon.svg", SVG),
    asset!("app.js", JS),
    asset!("api.js", JS),
    asset!("util.js", JS),
    asset!("colormap.js", JS),
    asset!("field_viewer.js", JS),
    asset!("field_controls.js", JS),
    asset!("plots.js", JS),
    asset!("jobs_page.js", JS),
    asset!("job_page.js", JS),
    asset!("job_results.js", JS),
    asset!("scenario_view.js", JS),
    asset!("studies_page.js", JS),
    asset!("study_page.js", JS),
    asset!("compare.js", JS),
    asset!("forms.js", JS),
    asset!("study_search_form.js", JS),
    asset!("scenario_form.js", JS),
];

/// Example scenarios offered by the submission forms: `(id, title, JSON)`.
const EXAMPLES: &[(&str, &str, &str)] = &[
    (
        "tiny",
        "tiny: 48 × 16 cells, 0.5 s (under a second)",
        include_str!("../dashboard/tiny.json"),
    ),
    (
        "small",
        "small: 240 × 80 cells, the flow arrives, 5 s with drainage from 3.5 s (about 10–20 s)",
        include_str!("../dashboard/small.json"),
    ),
    (
        "quick",
        "quick: 360 × 120 cells, the flow arrives, stops when static (about a minute)",
        include_str!("../../examples/quick.json"),
    ),
    (
        "supercritical",
        "the paper's supercritical case (1200 × 360, 60 s: about 30 min)",
        include_str!("../../examples/supercritical.json"),
    ),
    (
        "subcritical",
        "the paper's subcritical case (1200 × 360, 60 s: about 30 min)",
        include_str!("../../examples/subcritical.json"),
    ),
];

/// Most job ids one `/dashboard/api/scenarios` request may ask for.
const MAX_IDS: usize = 100;

/// Content-Security-Policy of the dashboard: everything from this origin, nothing inline.
const CSP: &str = "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; \
                   connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'";

fn asset_response(headers: &HeaderMap, media: &'static str, body: &'static str) -> Response {
    let etag = etag(body);
    let fresh = headers
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.split(',').any(|t| t.trim() == etag));
    let mut response = if fresh {
        StatusCode::NOT_MODIFIED.into_response()
    } else {
        body.into_response()
    };
    let h = response.headers_mut();
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(media));
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    if let Ok(v) = HeaderValue::from_str(&etag) {
        h.insert(header::ETAG, v);
    }
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("same-origin"),
    );
    response
}

/// A strong validator: FNV-1a of the content (the assets change only with the binary).
fn etag(body: &str) -> String {
    let hash = body.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("\"{hash:016x}\"")
}

fn find_asset(name: &str) -> Option<(&'static str, &'static str)> {
    ASSETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, media, body)| (*media, *body))
}

/// `GET /dashboard`: the single page.
pub async fn index(headers: HeaderMap) -> Response {
    let (media, body) = find_asset("index.html").expect("index.html is embedded");
    asset_response(&headers, media, body)
}

/// `GET /dashboard/`: a permanent redirect to `/dashboard` (its scripts are relative to it).
pub async fn to_index() -> Redirect {
    Redirect::permanent(DASHBOARD_PATH)
}

/// `GET /dashboard/{asset}`: a script, the style sheet or the icon.
pub async fn asset(Path(name): Path<String>, headers: HeaderMap) -> Result<Response, ApiError> {
    let (media, body) = find_asset(&name)
        .ok_or_else(|| ApiError::NotFound(format!("the dashboard has no file {name:?}")))?;
    Ok(asset_response(&headers, media, body))
}

/// Whether the router serves the studies API (another part of the service; the dashboard
/// degrades to "studies unavailable" without it).
fn studies_routed() -> bool {
    static ROUTED: OnceLock<bool> = OnceLock::new();
    *ROUTED.get_or_init(|| {
        crate::api::route_table()
            .iter()
            .any(|(_, path)| *path == "/studies" || path.starts_with("/studies/"))
    })
}

fn examples() -> Vec<Value> {
    EXAMPLES
        .iter()
        .filter_map(|(id, title, text)| {
            let scenario: Value = serde_json::from_str(text).ok()?;
            Some(json!({ "id": id, "title": title, "scenario": scenario }))
        })
        .collect()
}

/// `GET /dashboard/api/config`: what the dashboard needs to know about this server.
pub async fn config(State(state): State<AppState>) -> Json<Value> {
    let c = state.config();
    Json(json!({
        "version": env!("CARGO_PKG_VERSION"),
        "studies": studies_routed(),
        "token_required": state.access().token_required(),
        "reads_need_token": state.access().reads_need_token(),
        "limits": {
            "max_cells": c.max_cells,
            "max_snapshots": c.work.max_snapshots,
            "max_body_bytes": c.max_body_bytes,
            "max_queued": c.max_queued,
        },
        "workers": c.workers,
        "solver_threads_per_job": state.threads_per_job(),
        "examples": examples(),
    }))
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenariosQuery {
    ids: String,
}

/// `GET /dashboard/api/scenarios?ids=a,b,…`: the stored (normalised) scenario of each known
/// job; unknown ids are left out.
pub async fn scenarios(
    State(state): State<AppState>,
    caller: Caller,
    Query(q): Query<ScenariosQuery>,
) -> Result<Json<Value>, ApiError> {
    let ids: Vec<&str> = q
        .ids
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if ids.is_empty() || ids.len() > MAX_IDS {
        return Err(ApiError::BadRequest(format!(
            "ids must list 1 to {MAX_IDS} job ids, comma-separated"
        )));
    }
    let mut found = BTreeMap::new();
    let mut grain_free = BTreeMap::new();
    for raw in ids {
        let id = uuid::Uuid::parse_str(raw)
            .map_err(|_| ApiError::BadRequest(format!("{raw:?} is not a job id")))?
            .to_string();
        let Some(row) = state.db().job(&id).await? else {
            continue;
        };
        if !caller.sees(row.owner.as_deref()) {
            continue;
        }
        let scenario = state
            .db()
            .job_scenario(row.seq)
            .await?
            .and_then(|s| serde_json::from_str::<Value>(&s).ok());
        if let Some(s) = scenario {
            // The threshold the server's pictures draw grain-free cells below: one grain.
            if let Ok(parsed) = serde_json::from_value::<crate::scenario::Scenario>(s.clone()) {
                grain_free.insert(id.clone(), parsed.material.material().grain_diameter_m);
            }
            found.insert(id, s);
        }
    }
    Ok(Json(
        json!({ "scenarios": found, "grain_free_below_m": grain_free }),
    ))
}

/// Wraps the landing page's handler: a client that prefers HTML to JSON (a browser) is sent
/// to the dashboard (303); every other client gets the handler's answer.
pub fn browsers_to_dashboard<H, T>(handler: H) -> impl Handler<T, AppState>
where
    H: Handler<T, AppState>,
    T: 'static,
{
    handler.layer(from_fn(redirect_browsers))
}

async fn redirect_browsers(request: Request, next: Next) -> Response {
    let accept = request
        .headers()
        .get_all(header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .collect::<Vec<_>>()
        .join(",");
    if !accept.trim().is_empty() && negotiate::preferred(&accept, &[JSON, HTML]) == Some(HTML) {
        return Redirect::to(DASHBOARD_PATH).into_response();
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_module_imported_is_served() {
        for (name, _, body) in ASSETS {
            for line in body.lines() {
                let line = line.trim();
                let Some(rest) = line.split("from './").nth(1) else {
                    continue;
                };
                let module = rest.split('\'').next().unwrap();
                assert!(
                    find_asset(module).is_some(),
                    "{name} imports {module}, which is not in ASSETS"
                );
            }
        }
        let index = find_asset("index.html").unwrap().1;
        for (name, _, _) in ASSETS.iter().filter(|(n, _, _)| *n != "index.html") {
            let referenced = index.contains(&format!("/dashboard/{name}"))
                || ASSETS
                    .iter()
                    .any(|(_, _, b)| b.contains(&format!("'./{name}'")));
            assert!(referenced, "{name} is served but nothing loads it");
        }
    }

    #[test]
    fn openapi_lists_every_asset() {
        let doc: Value = serde_yaml_ng::from_str(crate::api::OPENAPI_YAML).unwrap();
        let listed: Vec<&str> =
            doc["paths"]["/dashboard/{asset}"]["parameters"][0]["schema"]["enum"]
                .as_array()
                .expect("an enum of the assets")
                .iter()
                .map(|v| v.as_str().unwrap())
                .collect();
        let served: Vec<&str> = ASSETS.iter().map(|(n, _, _)| *n).collect();
        assert_eq!(
            listed, served,
            "openapi.yaml's /dashboard/{{asset}} enum vs. ASSETS"
        );
    }

    #[test]
    fn files_stay_readable() {
        for (name, _, body) in ASSETS {
            let lines = body.lines().count();
            assert!(lines <= 460, "{name} has {lines} lines; split it");
        }
    }

    #[test]
    fn examples_parse_as_scenarios() {
        assert_eq!(examples().len(), EXAMPLES.len());
        for (id, _, text) in EXAMPLES {
            let v: Value = serde_json::from_str(text).unwrap();
            serde_json::from_value::<crate::scenario::Scenario>(v)
                .unwrap_or_else(|e| panic!("example {id}: {e}"));
        }
    }

    #[test]
    fn browsers_prefer_html() {
        let chrome =
            "text/html,application/xhtml+xml,application/xml;q=0.9,image/avif,image/webp,*/*;q=0.8";
        assert_eq!(negotiate::preferred(chrome, &[JSON, HTML]), Some(HTML));
        assert_eq!(negotiate::preferred("*/*", &[JSON, HTML]), Some(JSON));
        assert_eq!(
            negotiate::preferred("application/json", &[JSON, HTML]),
            Some(JSON)
        );
    }
}
