//! The HTTP API (OGC API – Processes 1.0 conventions, JSON, RFC 9457 problem+json errors),
//! grouped by what a path serves:
//!
//! | module | serves |
//! |---|---|
//! | [`routes`] | the one route table, which routes are open and which negotiate |
//! | `ogc/` | the landing page, conformance, the process and its outputs, `openapi.*`, `/health` |
//! | `jobs/` | execution and the dry run, job status, the job list, results, callbacks |
//! | `fields/` | snapshots, deposits and peak fields in every download format and as pictures |
//! | `studies/` | design studies: create, status, tables, plots, the report |
//! | `fleet/` | `GET /workers`, `GET /metrics`, the health write probe |
//! | `dashboard` | the browser app's assets and settings |
//! | `auth/` | tokens and roles |
//!
//! Shared by all: [`AppState`] (`state.rs`), one error type (`error.rs`), extractors whose
//! rejections are problem+json (`extract.rs`) and content negotiation (`negotiate.rs`).

mod auth;
mod dashboard;
mod error;
mod extract;
mod fields;
mod fleet;
mod jobs;
mod negotiate;
mod ogc;
mod routes;
mod state;
mod studies;

pub use auth::{Access, AccessError};
pub use error::{PROBLEM_JSON, problem};
pub(crate) use jobs::callbacks::start as start_callbacks;
pub use ogc::openapi::OPENAPI_YAML;
pub use routes::route_table;
pub(crate) use routes::{metrics_router, router};
pub(crate) use state::AppState;

/// The process this service offers.
pub use crate::scenario::PROCESS_ID;
