//! `GET /metrics`: the fleet in the Prometheus text format (the `prometheus` crate's
//! registry and encoder). The queue and the workers are read from the shared store at each
//! scrape, so any API process answers for the whole fleet; request latency is this
//! process's own. `chuteflow_queue_depth` (queued jobs per group) is what an autoscaler
//! scales the workers on (deploy/kubernetes/keda.yaml reads the same count from PostgreSQL).

use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::http::{HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use prometheus::{
    Encoder, GaugeVec, HistogramOpts, HistogramVec, IntCounter, IntGauge, IntGaugeVec, Opts,
    Registry,
};

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::storage::JobStatus;

/// This process's metrics.
pub struct Metrics {
    registry: Registry,
    requests: HistogramVec,
    jobs: IntGaugeVec,
    queue_depth: IntGaugeVec,
    running: IntGauge,
    live_workers: IntGauge,
    heartbeat_age: GaugeVec,
    cell_steps: IntCounter,
    /// One scrape at a time: each sets the store's figures afresh before encoding them.
    scrape: tokio::sync::Mutex<()>,
}

impl Metrics {
    pub fn new() -> Result<Metrics, prometheus::Error> {
        let registry = Registry::new_custom(Some("chuteflow".into()), None)?;
        let requests = HistogramVec::new(
            HistogramOpts::new(
                "http_request_duration_seconds",
                "HTTP request latency (s) by route and status",
            )
            .buckets(vec![
                0.001, 0.005, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 10.0,
            ]),
            &["method", "route", "status"],
        )?;
        let jobs = IntGaugeVec::new(
            Opts::new("jobs", "Jobs in the store by status"),
            &["status"],
        )?;
        let queue_depth = IntGaugeVec::new(
            Opts::new(
                "queue_depth",
                "Queued jobs per group (single jobs, or a study's id)",
            ),
            &["group"],
        )?;
        let running = IntGauge::new("running_jobs", "Jobs being solved now, on any worker")?;
        let live_workers =
            IntGauge::new("live_workers", "Worker processes with a fresh heartbeat")?;
        let heartbeat_age = GaugeVec::new(
            Opts::new(
                "worker_heartbeat_age_seconds",
                "Seconds since each live worker's last heartbeat",
            ),
            &["worker"],
        )?;
        let cell_steps = IntCounter::new(
            "cell_steps_total",
            "Cell updates solved for every job of the store (all workers, redone work included)",
        )?;
        registry.register(Box::new(cell_steps.clone()))?;
        registry.register(Box::new(requests.clone()))?;
        registry.register(Box::new(jobs.clone()))?;
        registry.register(Box::new(queue_depth.clone()))?;
        registry.register(Box::new(running.clone()))?;
        registry.register(Box::new(live_workers.clone()))?;
        registry.register(Box::new(heartbeat_age.clone()))?;
        Ok(Metrics {
            registry,
            requests,
            jobs,
            queue_depth,
            running,
            live_workers,
            heartbeat_age,
            cell_steps,
            scrape: tokio::sync::Mutex::new(()),
        })
    }
}

/// Records every request's latency under its route template (not its concrete path, so the
/// label set stays bounded).
pub async fn observe(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_string(), |p| p.as_str().to_string());
    let method = request.method().to_string();
    let t = Instant::now();
    let response = next.run(request).await;
    state
        .metrics()
        .requests
        .with_label_values(&[method.as_str(), route.as_str(), response.status().as_str()])
        .observe(t.elapsed().as_secs_f64());
    response
}

pub async fn metrics(State(state): State<AppState>) -> Result<Response, ApiError> {
    let db = state.db();
    let m = state.metrics();
    let _one_scrape = m.scrape.lock().await;
    let counts = db.status_counts().await?;
    for status in JobStatus::ALL {
        let n = counts
            .iter()
            .find(|(s, _)| *s == status)
            .map_or(0, |(_, n)| *n);
        m.jobs.with_label_values(&[status.as_str()]).set(n);
    }
    m.running.set(
        counts
            .iter()
            .find(|(s, _)| *s == JobStatus::Running)
            .map_or(0, |(_, n)| *n),
    );
    m.queue_depth.reset();
    for (group, n) in db.queue_depths().await? {
        m.queue_depth.with_label_values(&[group.as_str()]).set(n);
    }
    m.cell_steps.reset();
    m.cell_steps.inc_by(db.cell_steps_total().await?);
    let workers = db.live_workers(crate::api::fleet::fresh_s(&state)).await?;
    m.live_workers.set(workers.len() as i64);
    m.heartbeat_age.reset();
    for w in &workers {
        m.heartbeat_age
            .with_label_values(&[w.id.as_str()])
            .set(w.heartbeat_age_s);
    }
    let mut text = Vec::new();
    prometheus::TextEncoder::new()
        .encode(&m.registry.gather(), &mut text)
        .map_err(|e| ApiError::Internal(anyhow::anyhow!("encoding the metrics: {e}")))?;
    let mut response = text.into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("text/plain; version=0.0.4; charset=utf-8"),
    );
    Ok(response)
}
