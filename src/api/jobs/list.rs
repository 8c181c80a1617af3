//! `GET /jobs`: the OGC job list with its filters (`status`, `processID`, `type`, `datetime`,
//! `minDuration`, `maxDuration`, and this service's `owner`), `limit`, `f=json`, and cursor paging with `next` links
//! that keep the filters.
//!
//! List parameters may be repeated (`status=a&status=b`) or comma-separated (`status=a,b`).

use axum::Json;
use axum::extract::State;
use chrono::{DateTime, Utc};
use serde_json::{Value, json};

use crate::api::AppState;
use crate::api::auth::Caller;
use crate::api::error::ApiError;
use crate::api::extract::Query;
use crate::api::jobs::status::status_info;
use crate::api::negotiate;
use crate::storage::{JobFilter, JobStatus};

pub const DEFAULT_LIMIT: u32 = 100;
pub const MAX_LIMIT: u32 = 1000;

/// The parsed query of a listing.
#[derive(Debug, Default)]
struct ListQuery {
    filter: JobFilter,
    /// `type` asks for job types this service has (its jobs are all `process`).
    known_type: bool,
    limit: u32,
    cursor: Option<i64>,
    /// The filter parameters as given, for the paging links.
    echo: Vec<(String, String)>,
}

fn bad(message: impl Into<String>) -> ApiError {
    ApiError::BadRequest(message.into())
}

impl ListQuery {
    fn parse(pairs: Vec<(String, String)>) -> Result<ListQuery, ApiError> {
        let mut q = ListQuery {
            known_type: true,
            limit: DEFAULT_LIMIT,
            ..ListQuery::default()
        };
        let mut types: Vec<String> = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for (key, value) in pairs {
            let single = [
                "datetime",
                "minDuration",
                "maxDuration",
                "limit",
                "cursor",
                "f",
                "owner",
            ];
            if single.contains(&key.as_str()) && seen.contains(&key) {
                return Err(bad(format!("{key} may be given once")));
            }
            seen.push(key.clone());
            match key.as_str() {
                "status" => {
                    for s in items(&key, &value)? {
                        let status = JobStatus::parse(s.trim())
                            .ok_or_else(|| bad(format!("unknown status {s:?}")))?;
                        q.filter.statuses.push(status);
                    }
                }
                "processID" => q.filter.process_ids.extend(items(&key, &value)?),
                "owner" if value.is_empty() => {
                    return Err(bad("owner: a client's name, not empty"));
                }
                "owner" => q.filter.owner = Some(value.clone()),
                "type" => types.extend(items(&key, &value)?),
                "datetime" => (q.filter.created_from, q.filter.created_to) = interval(&value)?,
                "minDuration" => q.filter.min_duration_s = Some(seconds(&key, &value)?),
                "maxDuration" => q.filter.max_duration_s = Some(seconds(&key, &value)?),
                "limit" => q.limit = limit(&value)?,
                "cursor" => q.cursor = Some(cursor(&value)?),
                "f" => negotiate::json_only(Some(&value))?,
                _ => return Err(bad(format!("unknown query parameter {key:?}"))),
            }
            if !["limit", "cursor", "f"].contains(&key.as_str()) {
                q.echo.push((key, value));
            }
        }
        q.known_type = types.is_empty() || types.iter().any(|t| t == "process");
        Ok(q)
    }

    /// The link to this listing from `cursor` on.
    fn href(&self, cursor: Option<i64>) -> String {
        let mut href = format!("/jobs?limit={}", self.limit);
        for (key, value) in &self.echo {
            href.push_str(&format!("&{key}={}", encode(value)));
        }
        if let Some(c) = cursor {
            href.push_str(&format!("&cursor={c}"));
        }
        href
    }
}

/// The items of a list parameter; none may be empty.
fn items(key: &str, value: &str) -> Result<Vec<String>, ApiError> {
    let items: Vec<String> = value.split(',').map(String::from).collect();
    if items.iter().any(String::is_empty) {
        return Err(bad(format!("{key}: empty list item in {value:?}")));
    }
    Ok(items)
}

/// Inclusive bounds; `None` is open.
type Bounds = (Option<DateTime<Utc>>, Option<DateTime<Utc>>);

/// `datetime`: an RFC 3339 instant, or an interval `start/end` with `..` or nothing for an
/// open end.
fn interval(value: &str) -> Result<Bounds, ApiError> {
    // An offset's `+` sent unencoded arrives as a space.
    let instant = |s: &str| {
        DateTime::parse_from_rfc3339(s)
            .or_else(|e| DateTime::parse_from_rfc3339(&s.replace(' ', "+")).map_err(|_| e))
            .map(|t| t.with_timezone(&Utc))
            .map_err(|_| bad(format!("datetime: {s:?} is not an RFC 3339 date-time")))
    };
    let end = |s: &str| match s {
        "" | ".." => Ok(None),
        s => instant(s).map(Some),
    };
    let (from, to) = match value.split_once('/') {
        None => {
            let t = instant(value)?;
            (Some(t), Some(t))
        }
        Some((start, stop)) => (end(start)?, end(stop)?),
    };
    // An interval that ends before it starts selects nothing (as minDuration > maxDuration).
    match (from, to) {
        (None, None) => Err(bad("datetime: an interval needs at least one end")),
        bounds => Ok(bounds),
    }
}

fn seconds(key: &str, value: &str) -> Result<f64, ApiError> {
    value
        .parse::<u32>()
        .map(f64::from)
        .map_err(|_| bad(format!("{key} must be a whole number of seconds")))
}

fn limit(value: &str) -> Result<u32, ApiError> {
    value
        .parse()
        .ok()
        .filter(|l| (1..=MAX_LIMIT).contains(l))
        .ok_or_else(|| bad(format!("limit must be between 1 and {MAX_LIMIT}")))
}

fn cursor(value: &str) -> Result<i64, ApiError> {
    value
        .parse()
        .ok()
        .filter(|c| *c > 0)
        .ok_or_else(|| bad("invalid cursor"))
}

/// Percent-encodes a query value (RFC 3986 unreserved characters and `,` stay).
fn encode(value: &str) -> String {
    value
        .bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b',' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect()
}

/// The job list; a non-admin client's shows only its own jobs (`owner=` another name gives
/// none).
pub async fn list(
    State(state): State<AppState>,
    caller: Caller,
    Query(pairs): Query<Vec<(String, String)>>,
) -> Result<Json<Value>, ApiError> {
    let mut q = ListQuery::parse(pairs)?;
    let foreign = match (caller.scope(), &q.filter.owner) {
        (Some(own), Some(asked)) => own != asked,
        _ => false,
    };
    if let Some(own) = caller.scope() {
        q.filter.owner = Some(own.to_string());
    }
    // One more than asked tells whether a next page exists.
    let mut rows = if q.known_type && !foreign {
        state
            .db()
            .list_jobs(&q.filter, q.cursor, q.limit + 1)
            .await?
    } else {
        Vec::new()
    };
    let more = rows.len() > q.limit as usize;
    rows.truncate(q.limit as usize);
    let mut links = vec![
        json!({ "href": q.href(q.cursor), "rel": "self", "type": "application/json", "title": "this page" }),
    ];
    if let (true, Some(last)) = (more, rows.last()) {
        links.push(json!({
            "href": q.href(Some(last.seq)),
            "rel": "next",
            "type": "application/json",
            "title": "next page",
        }));
    }
    Ok(Json(
        json!({ "jobs": rows.iter().map(status_info).collect::<Vec<_>>(), "links": links }),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(query: &str) -> Vec<(String, String)> {
        query
            .split('&')
            .filter_map(|p| p.split_once('='))
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn lists_repeat_or_use_commas() {
        let q = ListQuery::parse(pairs("status=running,accepted&status=failed")).unwrap();
        assert_eq!(q.filter.statuses.len(), 3);
        let q = ListQuery::parse(pairs("processID=obstacle-flow&processID=other")).unwrap();
        assert_eq!(q.filter.process_ids, ["obstacle-flow", "other"]);
        assert!(ListQuery::parse(pairs("status=accepted,")).is_err());
        assert!(!ListQuery::parse(pairs("type=wps")).unwrap().known_type);
        assert!(
            ListQuery::parse(pairs("type=process,wps"))
                .unwrap()
                .known_type
        );
    }

    #[test]
    fn datetime_instants_and_intervals() {
        let t = |s: &str| Some(DateTime::parse_from_rfc3339(s).unwrap().with_timezone(&Utc));
        let a = "2026-01-02T03:04:05Z";
        let b = "2026-01-03T00:00:00+01:00";
        assert_eq!(interval(a).unwrap(), (t(a), t(a)));
        assert_eq!(interval(&format!("{a}/{b}")).unwrap(), (t(a), t(b)));
        assert_eq!(interval(&format!("../{b}")).unwrap(), (None, t(b)));
        assert_eq!(interval(&format!("{a}/")).unwrap(), (t(a), None));
        assert_eq!(interval("2026-01-03T00:00:00 01:00").unwrap(), (t(b), t(b)));
        assert_eq!(interval(&format!("{b}/{a}")).unwrap(), (t(b), t(a)));
        for bad in ["../..", "/", "yesterday"] {
            assert!(interval(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn paging_links_keep_the_filters() {
        let q = ListQuery::parse(pairs(
            "datetime=2026-01-02T03:04:05+01:00/..&limit=5&f=json",
        ))
        .unwrap();
        assert_eq!(
            q.href(Some(7)),
            "/jobs?limit=5&datetime=2026-01-02T03%3A04%3A05%2B01%3A00%2F..&cursor=7"
        );
        assert!(ListQuery::parse(pairs("limit=5&limit=6")).is_err());
    }
}
