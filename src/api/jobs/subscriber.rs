//! A job's subscriber (OGC `subscriber`): its callback URLs, and which URLs this server
//! calls at all (`CHUTEFLOW_CALLBACK_HOSTS`), checked when a job is created and again before
//! each callback is sent.

use reqwest::Url;
use serde::{Deserialize, Serialize};

use crate::storage::JobStatus;

/// Callback URLs, each for the statuses named.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Subscriber {
    pub success_uri: Option<String>,
    pub in_progress_uri: Option<String>,
    pub failed_uri: Option<String>,
}

impl Subscriber {
    pub(super) const MEMBERS: [&str; 3] = ["successUri", "inProgressUri", "failedUri"];

    /// The URL told of `status`: success, failure (a dismissal too: the job will not
    /// succeed) or progress (queued, running).
    pub fn uri_for(&self, status: JobStatus) -> Option<&str> {
        match status {
            JobStatus::Successful => self.success_uri.as_deref(),
            JobStatus::Failed | JobStatus::Dismissed => self.failed_uri.as_deref(),
            JobStatus::Accepted | JobStatus::Running => self.in_progress_uri.as_deref(),
        }
    }
}

/// Checks that `uri` is an `http://` or `https://` URL to a host on `allowed` (`host` or `host:port`
/// entries, case-insensitive).
pub fn check_uri(uri: &str, allowed: &[String]) -> Result<(), String> {
    let url = Url::parse(uri).map_err(|e| format!("not an absolute URL: {e}"))?;
    if !matches!(url.scheme(), "http" | "https") {
        return Err("only http:// and https:// callback URLs are supported".into());
    }
    let host = url.host_str().unwrap_or_default().to_ascii_lowercase();
    let port = url.port_or_known_default().unwrap_or(80);
    let listed = allowed
        .iter()
        .map(|a| a.trim().to_ascii_lowercase())
        .any(|a| a == host || a == format!("{host}:{port}"));
    match (listed, none_allowed(allowed)) {
        (true, _) => Ok(()),
        (false, true) => {
            Err("this server sends no callbacks (CHUTEFLOW_CALLBACK_HOSTS is empty)".into())
        }
        (false, false) => Err(format!(
            "host {host} is not on this server's callback allow-list (CHUTEFLOW_CALLBACK_HOSTS)"
        )),
    }
}

/// An empty allow-list (unset, or only blank entries).
pub(super) fn none_allowed(allowed: &[String]) -> bool {
    allowed.iter().all(|a| a.trim().is_empty())
}
