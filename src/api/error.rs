//! The API's one error type and its mapping to RFC 9457 problem+json responses.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

use crate::scenario::FieldError;
use crate::storage::StorageError;

/// OGC API – Processes exception types.
pub const NO_SUCH_JOB: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-job";
pub const RESULT_NOT_READY: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/result-not-ready";
pub const NO_SUCH_PROCESS: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-process";
/// This service's own problem types.
pub const INVALID_SCENARIO: &str = "urn:chuteflow:problem:invalid-scenario";
pub const INVALID_STUDY: &str = "urn:chuteflow:problem:invalid-study";
pub const INVALID_REQUEST: &str = "urn:chuteflow:problem:invalid-request";
pub const JOB_FAILED: &str = "urn:chuteflow:problem:job-failed";
pub const QUEUE_FULL: &str = "urn:chuteflow:problem:queue-full";
pub const BUSY: &str = "urn:chuteflow:problem:busy";
/// `?strict=` refused a valid scenario for its warnings.
pub const STRICT_WARNINGS: &str = "urn:chuteflow:problem:strict-warnings";

/// Seconds a client is asked to wait when the queue is full.
pub const RETRY_AFTER_S: u32 = 30;
/// Seconds a client is asked to wait when the whole-field encodings are all taken.
pub const BUSY_RETRY_AFTER_S: u32 = 2;

pub const PROBLEM_JSON: &str = "application/problem+json";

/// Everything a request can fail with.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("no job with id {0:?}")]
    NoSuchJob(String),
    #[error("no process with id {0:?}; this service offers {process}", process = crate::api::PROCESS_ID)]
    NoSuchProcess(String),
    #[error("job {id} was dismissed; it has no results")]
    Dismissed { id: String },
    #[error("job {id} is {status}; its results are not ready yet")]
    ResultNotReady { id: String, status: &'static str },
    #[error("job {id} failed: {message}")]
    JobFailed { id: String, message: String },
    #[error("no study with id {0:?}")]
    NoSuchStudy(String),
    #[error("{0}")]
    NotFound(String),
    #[error("the scenario is invalid: {} problem(s)", .0.len())]
    InvalidScenario(Vec<FieldError>),
    /// `?strict=`: the scenario is valid but has the warnings asked to be refused.
    #[error("the scenario has {} warning(s) that ?strict= refuses", .0.len())]
    StrictWarnings(Vec<FieldError>),
    #[error("the study is invalid: {} problem(s)", .0.len())]
    InvalidStudy(Vec<FieldError>),
    /// Problems with the execute request outside its inputs (outputs, response, subscriber).
    #[error("the execute request is invalid: {} problem(s)", .0.len())]
    InvalidRequest(Vec<FieldError>),
    #[error("{0}")]
    BadRequest(String),
    #[error("{0}")]
    PayloadTooLarge(String),
    #[error("{0}")]
    UnsupportedMediaType(String),
    #[error("{0}")]
    NotAcceptable(String),
    #[error("the job queue is full ({0} jobs waiting); retry later")]
    QueueFull(usize),
    /// Every permit of whole-field work (`CHUTEFLOW_MAX_ENCODINGS`) is taken.
    #[error(
        "{0} whole-field downloads (PNG, npz, ESRI ASCII) are being encoded or sent \
         (CHUTEFLOW_MAX_ENCODINGS); retry later, or download NPY, raw f32 or GeoTIFF, which stream"
    )]
    Busy(usize),
    #[error("a valid bearer token is required (Authorization: Bearer <token>)")]
    Unauthorized,
    /// A known client whose role does not allow the request.
    #[error("{0}")]
    Forbidden(String),
    #[error("the database is unavailable: {0}")]
    Storage(#[from] StorageError),
    #[error("internal error: {0:#}")]
    Internal(#[from] anyhow::Error),
}

impl ApiError {
    fn status(&self) -> StatusCode {
        match self {
            ApiError::NoSuchJob(_)
            | ApiError::Dismissed { .. }
            | ApiError::ResultNotReady { .. } => StatusCode::NOT_FOUND,
            ApiError::NotFound(_) | ApiError::NoSuchStudy(_) | ApiError::NoSuchProcess(_) => {
                StatusCode::NOT_FOUND
            }
            ApiError::JobFailed { .. } => StatusCode::CONFLICT,
            ApiError::InvalidScenario(_)
            | ApiError::InvalidStudy(_)
            | ApiError::InvalidRequest(_)
            | ApiError::StrictWarnings(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::BadRequest(_) => StatusCode::BAD_REQUEST,
            ApiError::PayloadTooLarge(_) => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::UnsupportedMediaType(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ApiError::NotAcceptable(_) => StatusCode::NOT_ACCEPTABLE,
            ApiError::Storage(StorageError::Corrupt(_)) => StatusCode::INTERNAL_SERVER_ERROR,
            ApiError::QueueFull(_) | ApiError::Busy(_) | ApiError::Storage(_) => {
                StatusCode::SERVICE_UNAVAILABLE
            }
            ApiError::Unauthorized => StatusCode::UNAUTHORIZED,
            ApiError::Forbidden(_) => StatusCode::FORBIDDEN,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn type_uri(&self) -> &'static str {
        match self {
            ApiError::NoSuchJob(_) | ApiError::Dismissed { .. } => NO_SUCH_JOB,
            ApiError::ResultNotReady { .. } => RESULT_NOT_READY,
            ApiError::NoSuchProcess(_) => NO_SUCH_PROCESS,
            ApiError::JobFailed { .. } => JOB_FAILED,
            ApiError::InvalidScenario(_) => INVALID_SCENARIO,
            ApiError::InvalidStudy(_) => INVALID_STUDY,
            ApiError::InvalidRequest(_) => INVALID_REQUEST,
            ApiError::StrictWarnings(_) => STRICT_WARNINGS,
            ApiError::QueueFull(_) => QUEUE_FULL,
            ApiError::Busy(_) => BUSY,
            _ => "about:blank",
        }
    }
}

/// A problem+json response.
pub fn problem(
    status: StatusCode,
    type_uri: &str,
    detail: &str,
    extra: Option<(&str, Value)>,
) -> Response {
    let mut body = json!({
        "type": type_uri,
        "title": status.canonical_reason().unwrap_or("Error"),
        "status": status.as_u16(),
        "detail": detail,
    });
    if let Some((key, value)) = extra {
        body[key] = value;
    }
    let mut response = (status, body.to_string()).into_response();
    response
        .headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
    response
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        // Logged once, here (the trace layer logs failures at debug only). A full queue or
        // a client's mistake is not a server error; storage trouble is a warning, with its
        // own log lines from the storage side.
        match &self {
            ApiError::Internal(_) | ApiError::Storage(StorageError::Corrupt(_)) => {
                tracing::error!(error = %self, "request failed")
            }
            ApiError::Storage(_) => {
                tracing::warn!(error = %self, "request refused: storage unavailable")
            }
            ApiError::QueueFull(_) | ApiError::Busy(_) => {
                tracing::info!(error = %self, "request refused")
            }
            _ => tracing::debug!(error = %self, status = status.as_u16(), "request refused"),
        }
        let extra = match &self {
            ApiError::InvalidScenario(errors)
            | ApiError::InvalidStudy(errors)
            | ApiError::InvalidRequest(errors)
            | ApiError::StrictWarnings(errors) => Some(("errors", json!(errors))),
            _ => None,
        };
        let mut response = problem(status, self.type_uri(), &self.to_string(), extra);
        let headers = response.headers_mut();
        match self {
            ApiError::QueueFull(_) => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_S));
            }
            ApiError::Busy(_) => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(BUSY_RETRY_AFTER_S));
            }
            ApiError::Storage(_) if status == StatusCode::SERVICE_UNAVAILABLE => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(5));
            }
            ApiError::Unauthorized => {
                headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
            }
            _ => {}
        }
        response
    }
}

/// Middleware: error responses produced outside the handlers (405 from the router, axum's
/// plain-text rejections such as a path segment that is not UTF-8, ...) get a problem+json
/// body; a plain-text body becomes the `detail`, and their headers (e.g. `Allow`) are kept.
pub async fn problemize(response: Response) -> Response {
    let status = response.status();
    let plain = response
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("text/plain"));
    if !(status.is_client_error() || status.is_server_error())
        || (response.headers().contains_key(header::CONTENT_TYPE) && !plain)
    {
        return response;
    }
    let (mut parts, body) = response.into_parts();
    let text = axum::body::to_bytes(body, 16 * 1024)
        .await
        .unwrap_or_default();
    let text = String::from_utf8_lossy(&text);
    let detail = match status {
        _ if !text.trim().is_empty() => text.trim(),
        StatusCode::METHOD_NOT_ALLOWED => "this method is not allowed on this resource",
        StatusCode::NOT_FOUND => "no such resource",
        _ => status.canonical_reason().unwrap_or("error"),
    };
    let fresh = problem(status, "about:blank", detail, None);
    let (fresh_parts, body) = fresh.into_parts();
    parts.headers.insert(
        header::CONTENT_TYPE,
        fresh_parts.headers[header::CONTENT_TYPE].clone(),
    );
    parts.headers.remove(header::CONTENT_LENGTH);
    Response::from_parts(parts, body)
}
