//! The HTTP API (OGC API – Processes 1.0 conventions, JSON, RFC 9457 problem+json errors).
//!
//! [`ROUTES`](routes) is the one table the router is built from; a test checks it against
//! the paths and methods of `openapi.yaml`.

pub mod auth;
pub mod downloads;
pub mod error;
pub mod execute;
pub mod extract;
pub mod jobs;
pub mod meta;
pub mod negotiate;
pub mod results;

use std::net::SocketAddr;
use std::sync::Arc;

use anyhow::Context;
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderName, HeaderValue, Method, header};
use axum::routing::{MethodFilter, MethodRouter, on};
use tokio::net::TcpListener;
use tokio::task::JoinHandle;
use tokio_util::sync::CancellationToken;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::trace::TraceLayer;

use crate::config::ServeArgs;
use crate::jobs::{JobHandle, JobSystem, WorkerSettings};
use crate::storage::{self, Db};

/// The process this service offers.
pub const PROCESS_ID: &str = "obstacle-flow";

/// State shared by the handlers.
#[derive(Clone)]
pub struct AppState(Arc<Inner>);

struct Inner {
    db: Db,
    jobs: JobHandle,
    config: ServeArgs,
    threads_per_job: usize,
    process_description: serde_json::Value,
}

impl AppState {
    pub fn db(&self) -> &Db {
        &self.0.db
    }
    pub fn jobs(&self) -> &JobHandle {
        &self.0.jobs
    }
    pub fn config(&self) -> &ServeArgs {
        &self.0.config
    }
    pub fn threads_per_job(&self) -> usize {
        self.0.threads_per_job
    }
    pub fn token(&self) -> Option<&str> {
        self.0.config.token.as_deref().filter(|t| !t.is_empty())
    }
    pub fn process_description(&self) -> &serde_json::Value {
        &self.0.process_description
    }
}

/// `(METHOD, path, handler)`: `route!(GET "/jobs" => jobs::list)`.
macro_rules! route {
    ($method:ident $path:literal => $handler:expr) => {
        (Method::$method, $path, on(MethodFilter::$method, $handler))
    };
}

/// Every route of the API. The router is built from this table.
pub fn routes() -> Vec<(Method, &'static str, MethodRouter<AppState>)> {
    vec![
        route!(GET "/" => meta::landing),
        route!(GET "/conformance" => meta::conformance),
        route!(GET "/openapi.yaml" => meta::openapi),
        route!(GET "/health" => meta::health),
        route!(GET "/processes" => meta::processes),
        route!(GET "/processes/obstacle-flow" => meta::process),
        route!(POST "/processes/obstacle-flow/execution" => execute::execute),
        route!(POST "/scenarios/validate" => execute::validate),
        route!(GET "/jobs" => jobs::list),
        route!(GET "/jobs/{jobId}" => jobs::status),
        route!(DELETE "/jobs/{jobId}" => jobs::dismiss),
        route!(GET "/jobs/{jobId}/results" => results::results),
        route!(GET "/jobs/{jobId}/results/deposit" => downloads::deposit),
        route!(GET "/jobs/{jobId}/timeseries" => results::timeseries),
        route!(GET "/jobs/{jobId}/snapshots" => downloads::snapshots),
        route!(GET "/jobs/{jobId}/snapshots/{index}/{field}" => downloads::snapshot_field),
    ]
}

/// `(METHOD, path)` of every route, for checking against the OpenAPI document.
pub fn route_table() -> Vec<(String, &'static str)> {
    routes()
        .into_iter()
        .map(|(m, p, _)| (m.to_string(), p))
        .collect()
}

/// The application's router.
pub fn router(state: AppState) -> Router {
    let mut router = Router::new();
    for (_, path, handler) in routes() {
        router = router.route(path, handler);
    }
    let cors = cors_layer(&state.config().cors_origins);
    let body_limit = state.config().max_body_bytes;
    let router = router
        .fallback(meta::not_found)
        .layer(axum::middleware::map_response(error::problemize))
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(TraceLayer::new_for_http())
        .with_state(state);
    match cors {
        Some(cors) => router.layer(cors),
        None => router,
    }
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
            .allow_headers([header::CONTENT_TYPE, header::AUTHORIZATION, header::ACCEPT])
            .expose_headers(exposed.map(HeaderName::from_static)),
    )
}

/// The running service: HTTP server and worker pool on one database.
pub struct Application {
    address: SocketAddr,
    db: Db,
    jobs: JobSystem,
    stop: CancellationToken,
    server: JoinHandle<std::io::Result<()>>,
}

impl Application {
    /// Opens and migrates the database, requeues jobs a previous process left running,
    /// starts the workers and binds the listener (port 0 picks a free port).
    pub async fn build(config: ServeArgs) -> anyhow::Result<Application> {
        let db = Db::open(&config.database, config.db_connections)
            .await
            .with_context(|| format!("opening the database {}", config.database.display()))?;
        let requeued =
            storage::jobs::requeue_running(db.pool(), "requeued after a server restart").await?;
        if requeued > 0 {
            tracing::info!(
                requeued,
                "jobs left running by a previous process were requeued"
            );
        }
        let threads_per_job = config.threads_per_job();
        let workers = config.workers;
        let jobs = JobSystem::start(
            db.clone(),
            WorkerSettings {
                workers: workers as usize,
                threads_per_job,
                checkpoint_interval: config.checkpoint_interval(),
                max_snapshots: config.max_snapshots,
            },
        );
        let listener = TcpListener::bind(&config.bind)
            .await
            .with_context(|| format!("binding {}", config.bind))?;
        let address = listener.local_addr()?;
        let state = AppState(Arc::new(Inner {
            db: db.clone(),
            jobs: jobs.handle(),
            threads_per_job,
            process_description: meta::process_description()?,
            config,
        }));
        let stop = CancellationToken::new();
        let server = tokio::spawn(
            axum::serve(listener, router(state))
                .with_graceful_shutdown(stop.clone().cancelled_owned())
                .into_future(),
        );
        tracing::info!(workers, threads_per_job, "listening on http://{address}");
        Ok(Application {
            address,
            db,
            jobs,
            stop,
            server,
        })
    }

    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// A token that stops the application gracefully when cancelled.
    pub fn stop_token(&self) -> CancellationToken {
        self.stop.clone()
    }

    /// Serves until SIGINT/SIGTERM (or the stop token), then shuts down gracefully.
    pub async fn run_until_stopped(self) -> anyhow::Result<()> {
        tokio::select! {
            _ = shutdown_signal() => tracing::info!("shutdown signal received"),
            _ = self.stop.cancelled() => {}
        }
        self.shutdown().await
    }

    /// Stops taking requests and work, checkpoints running jobs and requeues them.
    pub async fn shutdown(self) -> anyhow::Result<()> {
        self.stop.cancel();
        self.jobs.shutdown().await;
        let served = self.server.await;
        self.db.close().await;
        tracing::info!("stopped");
        served??;
        Ok(())
    }
}

async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
}

/// Builds a tokio runtime and serves until SIGINT/SIGTERM.
pub fn serve_blocking(args: ServeArgs) -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .init();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let app = Application::build(args).await?;
        app.run_until_stopped().await
    })
}
