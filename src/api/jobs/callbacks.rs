//! Job callbacks (OGC `subscriber`): each status change of a job with a subscriber is POSTed
//! as its statusInfo to the URL for it (`inProgressUri` while queued or running, `successUri`,
//! `failedUri` after a failure or a dismissal).
//!
//! Callbacks only go to hosts on `CHUTEFLOW_CALLBACK_HOSTS` (empty by default), over HTTP or
//! HTTPS (rustls with the public web roots and `CHUTEFLOW_CALLBACK_CA_FILE`'s, the TLS stack
//! of the PostgreSQL connection), without following redirects or proxies: a request cannot make the server call into
//! its own network. A poll loop ([`start`]) reads the status changes from the database, so
//! the workers know nothing of callbacks and a change made while the server was down is
//! still told after the next start. Each callback runs in its own task with timeouts and a
//! few attempts; a subscriber that is down changes nothing for the job.

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use rustls::pki_types::CertificateDer;
use rustls::pki_types::pem::PemObject;

use tokio_util::sync::{CancellationToken, DropGuard};

use crate::api::jobs::request::Execution;
use crate::api::jobs::status::status_info;
use crate::api::jobs::subscriber::{check_uri, none_allowed};
use crate::config::ServeArgs;
use crate::storage::{Db, JobRow, JobStatus, PendingNotification, StorageError};

/// How often the database is read for status changes to tell.
const POLL_INTERVAL: Duration = Duration::from_millis(250);
/// Attempts per callback, and the wait after each failed one.
const ATTEMPTS: u32 = 3;
const RETRY_AFTER: Duration = Duration::from_secs(2);
const CONNECT_TIMEOUT: Duration = Duration::from_secs(5);
const REQUEST_TIMEOUT: Duration = Duration::from_secs(10);

/// Starts the notifier; it stops when the guard is dropped. Without allowed hosts nothing
/// could be called back, and nothing runs.
pub fn start(db: Db, config: &ServeArgs) -> anyhow::Result<DropGuard> {
    let stop = CancellationToken::new();
    let allowed = config.callback_hosts.clone();
    if none_allowed(&allowed) {
        return Ok(stop.drop_guard());
    }
    let tls = tls_config(config.callback_ca_file.as_deref())?;
    let client = reqwest::Client::builder()
        .tls_backend_preconfigured(tls)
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

/// TLS for `https://` callbacks: rustls on ring, trusting the public web roots and the
/// authorities of `ca_file` (PEM).
fn tls_config(ca_file: Option<&Path>) -> anyhow::Result<rustls::ClientConfig> {
    let mut roots = rustls::RootCertStore::empty();
    roots.extend(webpki_roots::TLS_SERVER_ROOTS.iter().cloned());
    if let Some(path) = ca_file {
        let shown = path.display();
        let certs = CertificateDer::pem_file_iter(path)
            .with_context(|| format!("reading CHUTEFLOW_CALLBACK_CA_FILE {shown}"))?;
        let mut added = 0;
        for cert in certs {
            let cert = cert.with_context(|| format!("a certificate in {shown}"))?;
            roots
                .add(cert)
                .with_context(|| format!("a certificate in {shown}"))?;
            added += 1;
        }
        anyhow::ensure!(
            added > 0,
            "CHUTEFLOW_CALLBACK_CA_FILE {shown} holds no certificate"
        );
    }
    // ring, as sqlx's PostgreSQL connection uses (rustls deprecates it for having no
    // post-quantum key exchange; one crypto library in the binary matters more here).
    #[allow(deprecated)]
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    Ok(rustls::ClientConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()?
        .with_root_certificates(roots)
        .with_no_client_auth())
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
