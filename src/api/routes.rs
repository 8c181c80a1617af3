//! [`routes`] is the one table the router is built from; a test checks it against the paths
//! and methods of `openapi.yaml`. Which routes are open, which negotiate their media type, and
//! the layers around every handler.

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderName, HeaderValue, Method, header};
use axum::routing::{MethodFilter, MethodRouter, on};
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::trace::TraceLayer;

use crate::api::fields::downloads;
use crate::api::fleet::{self, metrics};
use crate::api::jobs::{execute, list as job_list, results, status as jobs};
use crate::api::ogc::{meta, openapi};
use crate::api::studies::{self, plots, report as study_report};
use crate::api::{AppState, auth, dashboard, error, extract};

/// `(METHOD, path, handler)`: `route!(GET "/jobs" => job_list::list)`.
macro_rules! route {
    ($method:ident $path:literal => $handler:expr) => {
        (Method::$method, $path, on(MethodFilter::$method, $handler))
    };
}

/// Every route of the API. The router is built from this table.
pub(crate) fn routes() -> Vec<(Method, &'static str, MethodRouter<AppState>)> {
    vec![
        route!(GET "/" => dashboard::browsers_to_dashboard(meta::landing)),
        route!(GET "/conformance" => meta::conformance),
        route!(GET "/openapi.yaml" => openapi::yaml),
        route!(GET "/openapi.json" => openapi::json),
        route!(GET "/openapi.html" => openapi::html),
        route!(GET "/health" => meta::health),
        route!(GET "/workers" => fleet::list),
        route!(GET "/metrics" => metrics::metrics),
        route!(GET "/processes" => meta::processes),
        route!(GET "/processes/{processId}" => meta::process),
        route!(POST "/processes/{processId}/execution" => execute::execute),
        route!(POST "/scenarios/validate" => execute::validate),
        route!(GET "/jobs" => job_list::list),
        route!(GET "/jobs/{jobId}" => jobs::status),
        route!(DELETE "/jobs/{jobId}" => jobs::dismiss),
        route!(GET "/jobs/{jobId}/results" => results::results),
        route!(GET "/jobs/{jobId}/results/result" => results::result),
        route!(GET "/jobs/{jobId}/results/deposit" => downloads::deposit),
        route!(GET "/jobs/{jobId}/results/peak" => downloads::peak),
        route!(GET "/jobs/{jobId}/timeseries" => results::timeseries),
        route!(GET "/jobs/{jobId}/snapshots" => downloads::snapshots),
        route!(GET "/jobs/{jobId}/snapshots/{index}/{field}" => downloads::snapshot_field),
        route!(POST "/studies" => studies::create),
        route!(GET "/studies" => studies::list),
        route!(POST "/studies/validate" => studies::validate),
        route!(GET "/studies/{studyId}" => studies::status),
        route!(DELETE "/studies/{studyId}" => studies::dismiss),
        route!(GET "/studies/{studyId}/results" => studies::results),
        route!(GET "/studies/{studyId}/plots/{name}" => plots::plot),
        route!(GET "/studies/{studyId}/report" => study_report::report),
        route!(GET "/dashboard" => dashboard::index),
        route!(GET "/dashboard/" => dashboard::to_index),
        route!(GET "/dashboard/{asset}" => dashboard::asset),
        route!(GET "/dashboard/api/config" => dashboard::config),
        route!(GET "/dashboard/api/scenarios" => dashboard::scenarios),
    ]
}

/// Routes open to anyone even with named clients (`CHUTEFLOW_TOKENS_FILE`): they show no
/// client's data. Every other route needs a client's token then ([`auth::gate`]). Besides
/// the landing page, conformance, health and the process description: the API definition
/// in its other forms, the process list and the dashboard's static files and settings
/// (which it needs to ask for a token at all).
const OPEN_ROUTES: [&str; 12] = [
    "/",
    "/conformance",
    "/openapi.yaml",
    "/openapi.json",
    "/openapi.html",
    "/health",
    "/processes",
    "/processes/{processId}",
    "/dashboard",
    "/dashboard/",
    "/dashboard/{asset}",
    "/dashboard/api/config",
];

/// Routes that choose among several media types themselves, or answer HTML, scripts and
/// styles (the dashboard, the study report); every other one answers only JSON (406 to an
/// `Accept` without it).
const NEGOTIATED: [&str; 12] = [
    "/openapi.yaml",
    "/metrics",
    "/jobs/{jobId}/timeseries",
    "/jobs/{jobId}/results/deposit",
    "/jobs/{jobId}/results/peak",
    "/jobs/{jobId}/snapshots/{index}/{field}",
    "/studies/{studyId}/results",
    "/studies/{studyId}/plots/{name}",
    "/studies/{studyId}/report",
    "/dashboard",
    "/dashboard/",
    "/dashboard/{asset}",
];

/// `(METHOD, path)` of every route, for checking against the OpenAPI document.
pub fn route_table() -> Vec<(String, &'static str)> {
    routes()
        .into_iter()
        .map(|(m, p, _)| (m.to_string(), p))
        .collect()
}

/// The application's router.
pub(crate) fn router(state: AppState) -> Router {
    let mut router = Router::new();
    for (_, path, handler) in routes() {
        let handler = if NEGOTIATED.contains(&path) {
            handler
        } else {
            handler.route_layer(axum::middleware::from_fn(extract::json_only))
        };
        let handler = if OPEN_ROUTES.contains(&path) {
            handler
        } else {
            handler.route_layer(axum::middleware::from_fn_with_state(
                state.clone(),
                auth::gate,
            ))
        };
        router = router.route(path, handler);
    }
    let cors = cors_layer(&state.config().cors_origins);
    let body_limit = state.config().max_body_bytes;
    let router = router
        .fallback(meta::not_found)
        .route_layer(axum::middleware::from_fn_with_state(
            state.clone(),
            metrics::observe,
        ))
        .layer(axum::middleware::map_response(error::problemize))
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(TraceLayer::new_for_http().on_failure(
            // ApiError logs each failure once, at a level fitting its cause.
            tower_http::trace::DefaultOnFailure::new().level(tracing::Level::DEBUG),
        ))
        .with_state(state);
    match cors {
        Some(cors) => router.layer(cors),
        None => router,
    }
}

/// The router of `CHUTEFLOW_METRICS_BIND`: `GET /metrics` alone, without tokens.
pub(crate) fn metrics_router(state: AppState) -> Router {
    Router::new()
        .route("/metrics", axum::routing::get(metrics::metrics))
        .fallback(meta::not_found)
        .layer(axum::middleware::map_response(error::problemize))
        .with_state(state)
}

/// CORS for dashboards: `*` allows any origin; an empty list sends no CORS headers.
fn cors_layer(origins: &[String]) -> Option<CorsLayer> {
    let origins: Vec<&str> = origins
        .iter()
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .collect();
    if origins.is_empty() {
        return None;
    }
    let allow = if origins.contains(&"*") {
        AllowOrigin::any()
    } else {
        AllowOrigin::list(origins.iter().filter_map(|o| HeaderValue::from_str(o).ok()))
    };
    let exposed = [
        "location",
        "link",
        "preference-applied",
        "retry-after",
        "x-array-shape",
        "x-array-dtype",
        "x-grid-spacing",
        "x-grid-origin",
    ];
    Some(
        CorsLayer::new()
            .allow_origin(allow)
            .allow_methods([Method::GET, Method::POST, Method::DELETE])
            .allow_headers([
                header::CONTENT_TYPE,
                header::AUTHORIZATION,
                header::ACCEPT,
                HeaderName::from_static("prefer"),
            ])
            .expose_headers(exposed.map(HeaderName::from_static)),
    )
}
