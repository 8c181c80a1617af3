//! Job callbacks (OGC `subscriber`): each status change of a job with a subscriber is POSTed
//! as its statusInfo to the URL for it (`inProgressUri` while queued or running, `successUri`,
//! `failedUri` after a failure or a dismissal).
//!
//! Callbacks only go to hosts on `CHUTEFLOW_CALLBACK_HOSTS` (empty by default), over plain
//! HTTP, without following redirects or proxies: a request cannot make the server call into
//! its own network. A poll loop ([`start`]) reads the status changes from the database, so
//! the workers know nothing of callbacks and a change made while the server was down is
//! still told after the next start. Each callback runs in its own task with timeouts and a
//! few attempts; a subscriber that is down changes nothing for the job.

use std::time::Duration;

use reqwest::Url;
use tokio_util::sync::{CancellationToken, DropGuard};

use super::jobs::status_info;
use super::request::Execution;
use crate::storage::{Db, JobRow, JobStatus, PendingNotification, StorageError};

/// How often the database is read for status changes to tell.
const POLL_INTERVAL: Duration = Duration::from_millis(250);
/// Attempts per callback, and the wait after each failed one.
const ATTEMPTS: u32 = 3;
const RETRY_AFTER: Duration = Duration::from_secs(2);
const CONNECT_TIMEOUT: Duration = Duration::from_secs(5);
const REQUEST_TIMEOUT: Duration = Duration::from_secs(10);

/// Checks that `uri` is an `http://` URL to a host on `allowed` (`host` or `host:port`
/// entries, case-insensitive).
pub fn check_uri(uri: &str, allowed: &[String]) -> Result<(), String> {
    let url = Url::parse(uri).map_err(|e| format!("not an absolute URL: {e}"))?;
    if url.scheme() != "http" {
        return Err("only http:// callback URLs are supported".into());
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
fn none_allowed(allowed: &[String]) -> bool {
    allowed.iter().all(|a| a.trim().is_empty())
}

/// Starts the notifier; it stops when the guard is dropped. Without allowed hosts nothing
/// could be called back, and nothing runs.
pub fn start(db: Db, allowed: Vec<String>) -> anyhow::Result<DropGuard> {
    let stop = CancellationToken::new();
    if none_allowed(&allowed) {
        return Ok(stop.drop_guard());
    }
    let client = reqwest::Client::builder()
        .connect_timeout(CONNECT_TIMEOUT)
        .timeout(REQUEST_TIMEOUT)
        .redirect(reqwest::redirect::Policy::none())
        .no_proxy()
        .user_agent(concat!("chuteflow/", env!("CARGO_PKG_VERSION")))
        .build()?;
    let notifier = Notifier {
        db,
        client,
        allowed,
    };
    tokio::spawn(notifier.run(stop.clone()));
    Ok(stop.drop_guard())
}

struct Notifier {
    db: Db,
    client: reqwest::Client,
    allowed: Vec<String>,
}

impl Notifier {
    async fn run(self, stop: CancellationToken) {
        loop {
            tokio::select! {
                _ = stop.cancelled() => return,
                _ = tokio::time::sleep(POLL_INTERVAL) => {}
            }
            if let Err(e) = self.tell_pending().await {
                tracing::warn!(error = %e, "reading the job status changes to call back failed");
            }
        }
    }

    async fn tell_pending(&self) -> Result<(), StorageError> {
        for pending in self.db.pending_notifications().await? {
            let (seq, status) = (pending.row.seq, pending.row.status.as_str());
            if self
                .db
                .claim_notification(seq, &pending.notified, status)
                .await?
            {
                self.tell(pending);
            }
        }
        Ok(())
    }

    /// Sends the callback for one status change in its own task. A job that finished
    /// between two polls, never told `running`, has its `inProgressUri` told that it ran
    /// first (issue 31.6): every job that starts is told `running` once, however short.
    fn tell(&self, pending: PendingNotification) {
        let row = pending.row;
        let execution: Execution = match serde_json::from_str(&pending.request) {
            Ok(e) => e,
            Err(e) => {
                tracing::error!(job = %row.id, error = %e, "the stored execute request is unreadable");
                return;
            }
        };
        let subscriber = execution.subscriber.unwrap_or_default();
        let mut calls: Vec<(String, serde_json::Value, JobStatus)> = Vec::new();
        let finished = matches!(
            row.status(),
            JobStatus::Successful | JobStatus::Failed | JobStatus::Dismissed
        );
        if finished
            && row.started.is_some()
            && pending.notified != "running"
            && let Some(uri) = subscriber.uri_for(JobStatus::Running)
        {
            calls.push((uri.to_string(), ran(&row), JobStatus::Running));
        }
        if let Some(uri) = subscriber.uri_for(row.status()) {
            calls.push((uri.to_string(), status_info(&row), row.status()));
        }
        // The allow-list may have shrunk since the job was created.
        calls.retain(|(uri, _, _)| match check_uri(uri, &self.allowed) {
            Ok(()) => true,
            Err(reason) => {
                tracing::warn!(job = %row.id, uri, reason, "callback not sent");
                false
            }
        });
        let client = self.client.clone();
        let job = row.id;
        tokio::spawn(async move {
            for (uri, info, status) in calls {
                send(&client, &job, &uri, &info, status).await;
            }
        });
    }
}

/// The statusInfo a job had while running, from its row once finished.
fn ran(row: &JobRow) -> serde_json::Value {
    let mut info = status_info(row);
    info["status"] = serde_json::json!(JobStatus::Running);
    if let Some(members) = info.as_object_mut() {
        members.remove("finished");
        members.remove("message");
    }
    if let Some(links) = info["links"].as_array_mut() {
        links.retain(|l| l["rel"] == "self" || l["rel"] == "related");
    }
    info
}

/// POSTs one callback, with a few attempts.
async fn send(
    client: &reqwest::Client,
    job: &str,
    uri: &str,
    info: &serde_json::Value,
    status: JobStatus,
) {
    for attempt in 1..=ATTEMPTS {
        match client
            .post(uri)
            .json(info)
            .send()
            .await
            .and_then(|r| r.error_for_status())
        {
            Ok(_) => {
                tracing::debug!(%job, %uri, status = status.as_str(), "callback sent");
                return;
            }
            Err(e) if attempt == ATTEMPTS => {
                tracing::warn!(%job, %uri, status = status.as_str(), error = %e, "callback failed; giving up");
            }
            Err(_) => tokio::time::sleep(RETRY_AFTER * attempt).await,
        }
    }
}
