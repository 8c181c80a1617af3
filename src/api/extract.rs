//! Request extractors whose rejections are problem+json [`ApiError`]s.

use std::collections::HashMap;

use axum::extract::rejection::{JsonRejection, QueryRejection};
use axum::extract::{FromRequest, FromRequestParts, Path, Request};
use axum::http::StatusCode;
use axum::http::request::Parts;
use serde::de::DeserializeOwned;

use crate::api::PROCESS_ID;
use crate::api::error::ApiError;

/// A JSON request body: 415 without a JSON content type, 413 over the body limit, 400 when
/// it is not JSON.
pub struct JsonBody(pub serde_json::Value);

impl<S: Send + Sync> FromRequest<S> for JsonBody {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, ApiError> {
        match axum::Json::<serde_json::Value>::from_request(req, state).await {
            Ok(axum::Json(v)) => Ok(JsonBody(v)),
            Err(JsonRejection::MissingJsonContentType(_)) => Err(ApiError::UnsupportedMediaType(
                "the request body must be JSON (Content-Type: application/json)".into(),
            )),
            Err(e) if e.status() == StatusCode::PAYLOAD_TOO_LARGE => {
                Err(ApiError::PayloadTooLarge(
                    "the request body is larger than this server accepts".into(),
                ))
            }
            Err(e) => Err(ApiError::BadRequest(format!(
                "the request body is not valid JSON: {}",
                e.body_text()
            ))),
        }
    }
}

/// Query parameters: 400 when they do not parse.
pub struct Query<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for Query<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, ApiError> {
        match axum::extract::Query::<T>::from_request_parts(parts, state).await {
            Ok(axum::extract::Query(v)) => Ok(Query(v)),
            Err(e @ QueryRejection::FailedToDeserializeQueryString(_)) => Err(
                ApiError::BadRequest(format!("invalid query parameters: {}", e.body_text())),
            ),
            Err(e) => Err(ApiError::BadRequest(e.body_text())),
        }
    }
}

/// A job id from the path, normalised; anything that is not a UUID is an unknown job.
pub fn job_id(raw: &str) -> Result<String, ApiError> {
    uuid::Uuid::parse_str(raw)
        .map(|u| u.to_string())
        .map_err(|_| ApiError::NoSuchJob(raw.to_string()))
}

/// Default and largest page sizes of the lists.
pub const DEFAULT_LIMIT: u32 = 100;
pub const MAX_LIMIT: u32 = 1000;

/// The `limit` and `cursor` of a paged list: 400 when out of range or malformed.
pub fn paging(limit: Option<u32>, cursor: Option<&str>) -> Result<(u32, Option<i64>), ApiError> {
    let limit = limit.unwrap_or(DEFAULT_LIMIT);
    if !(1..=MAX_LIMIT).contains(&limit) {
        return Err(ApiError::BadRequest(format!(
            "limit must be between 1 and {MAX_LIMIT}"
        )));
    }
    let cursor = match cursor {
        None => None,
        Some(c) => Some(
            c.parse::<i64>()
                .ok()
                .filter(|c| *c > 0)
                .ok_or_else(|| ApiError::BadRequest("invalid cursor".into()))?,
        ),
    };
    Ok((limit, cursor))
}

/// The `{processId}` of a process route: 404 no-such-process unless it is this service's
/// process (checked before the body is read).
pub struct KnownProcess;

impl<S: Send + Sync> FromRequestParts<S> for KnownProcess {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, ApiError> {
        let Path(params) = Path::<HashMap<String, String>>::from_request_parts(parts, state)
            .await
            .map_err(|e| ApiError::NoSuchProcess(e.body_text()))?;
        match params.get("processId") {
            Some(id) if id == PROCESS_ID => Ok(KnownProcess),
            other => Err(ApiError::NoSuchProcess(other.cloned().unwrap_or_default())),
        }
    }
}

/// Middleware of the routes that answer only JSON: 406 problem+json, before the handler
/// runs (nothing is created), when the `Accept` header excludes `application/json`.
pub async fn json_only(
    req: Request,
    next: axum::middleware::Next,
) -> Result<axum::response::Response, ApiError> {
    crate::api::negotiate::choose(req.headers(), &[crate::api::negotiate::JSON])?;
    Ok(next.run(req).await)
}
