//! Start-up and shut-down of the service: the database, the worker pool and the HTTP server
//! on one configuration ([`Application`]), serving until a signal ([`serve_blocking`]); and
//! of a worker process without the HTTP server ([`worker::work_blocking`]).

pub mod copy_store;
mod early_errors;
mod http;
mod idle;
mod store;
pub mod worker;

use std::net::SocketAddr;
use std::time::Duration;

use anyhow::Context;
use tokio::net::TcpListener;
use tokio::task::JoinHandle;
use tokio_util::sync::{CancellationToken, DropGuard};

use crate::api::{AppState, metrics_router, router, start_callbacks};
use crate::config::ServeArgs;
use crate::jobs::JobSystem;
use crate::storage::Db;

/// How long a shutdown waits for the workers to checkpoint and requeue their jobs.
pub const JOBS_GRACE: Duration = Duration::from_secs(7);
/// How long it then waits for open HTTP connections to finish.
pub const HTTP_GRACE: Duration = Duration::from_secs(1);
/// How long it waits for the database connections to close.
pub const DB_GRACE: Duration = Duration::from_secs(1);

/// The running service: HTTP server and worker pool on one database.
pub struct Application {
    address: SocketAddr,
    db: Db,
    jobs: JobSystem,
    stop: CancellationToken,
    server: JoinHandle<std::io::Result<()>>,
    /// Where `CHUTEFLOW_METRICS_BIND` serves `/metrics`, if set.
    metrics_address: Option<SocketAddr>,
    /// Stops the callback notifier when the application is dropped.
    _callbacks: DropGuard,
}

impl Application {
    /// Opens and migrates the database, requeues jobs a previous process left running,
    /// starts the workers and binds the listener (port 0 picks a free port).
    pub async fn build(config: ServeArgs) -> anyhow::Result<Application> {
        config.validate()?;
        // The tokens file is read (and refused, naming the line) before anything starts.
        let access = crate::api::Access::from_config(&config)?;
        let db = store::open(&config.store, &CancellationToken::new()).await?;
        let workers = config.workers;
        let settings = config.work.worker_settings(workers)?;
        let (threads_per_job, cpu_level) = (settings.threads_per_job, settings.cpu_level);
        let me = crate::jobs::identity("serve", workers, cpu_level);
        let jobs = JobSystem::start(db.clone(), settings, me, None);
        let listener = TcpListener::bind(&config.bind)
            .await
            .with_context(|| format!("listening on {} (CHUTEFLOW_BIND, --bind)", config.bind))?;
        let address = listener.local_addr()?;
        let idle_timeout = config.idle_timeout();
        let http_settings = http::Settings {
            header_read_timeout: config.header_read_timeout(),
            max_connections: config.max_connections,
        };
        let state = AppState::new(
            db.clone(),
            jobs.handle(),
            config,
            access,
            (threads_per_job, cpu_level),
        )?;
        // The notifier polls the store for status changes to call back; it stops with the
        // application (the guard is dropped with it).
        let callbacks = start_callbacks(db.clone(), state.config())?;
        let stop = CancellationToken::new();
        let listener = idle::IdleListener::new(listener, idle_timeout);
        let metrics_address = match state.config().metrics_bind.clone() {
            Some(bind) => Some(serve_metrics(&bind, state.clone(), stop.clone()).await?),
            None => None,
        };
        let server = tokio::spawn(http::serve(
            listener,
            router(state),
            http_settings,
            stop.clone(),
        ));
        tracing::info!(
            workers,
            threads_per_job,
            cpu_level = %cpu_level,
            "listening on http://{address}"
        );
        Ok(Application {
            address,
            db,
            jobs,
            stop,
            server,
            metrics_address,
            _callbacks: callbacks,
        })
    }

    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// The address of the metrics-only listener (`CHUTEFLOW_METRICS_BIND`), if any.
    pub fn metrics_address(&self) -> Option<SocketAddr> {
        self.metrics_address
    }

    /// Serves until SIGINT/SIGTERM (or the stop token), then shuts down gracefully.
    pub async fn run_until_stopped(self) -> anyhow::Result<()> {
        tokio::select! {
            _ = shutdown_signal() => tracing::info!("shutdown signal received"),
            _ = self.stop.cancelled() => {}
        }
        self.shutdown().await
    }

    /// Stops taking requests and work, checkpoints running jobs and requeues them; within
    /// [`JOBS_GRACE`] + [`HTTP_GRACE`] + [`DB_GRACE`] (under a container's default 10 s):
    /// a solver still busy then (e.g. in its set-up) is left, and its job, still `running`,
    /// is requeued by the next start; connections still open are dropped.
    pub async fn shutdown(self) -> anyhow::Result<()> {
        self.stop.cancel();
        if tokio::time::timeout(JOBS_GRACE, self.jobs.shutdown())
            .await
            .is_err()
        {
            tracing::warn!(
                "a solver did not stop within {JOBS_GRACE:?}; its job is requeued at the next start"
            );
        }
        let served = tokio::time::timeout(HTTP_GRACE, self.server).await;
        if tokio::time::timeout(DB_GRACE, self.db.close())
            .await
            .is_err()
        {
            tracing::warn!("database connections still busy at exit");
        }
        tracing::info!("stopped");
        if let Ok(served) = served {
            served??;
        }
        Ok(())
    }
}

/// Serves `GET /metrics` alone on `bind` until `stop`; its address.
async fn serve_metrics(
    bind: &str,
    state: AppState,
    stop: CancellationToken,
) -> anyhow::Result<SocketAddr> {
    let listener = TcpListener::bind(bind)
        .await
        .with_context(|| format!("listening on {bind} (CHUTEFLOW_METRICS_BIND, --metrics-bind)"))?;
    let address = listener.local_addr()?;
    tracing::info!("metrics on http://{address}/metrics");
    tokio::spawn(async move {
        let served = axum::serve(listener, metrics_router(state))
            .with_graceful_shutdown(stop.cancelled_owned())
            .await;
        if let Err(e) = served {
            tracing::warn!(error = %e, "the metrics listener stopped");
        }
    });
    Ok(address)
}

pub(crate) async fn shutdown_signal() {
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
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    let result = runtime.block_on(async {
        let app = Application::build(args).await?;
        app.run_until_stopped().await
    });
    // Blocking-pool work still running (a compression, a stuck write) must not delay the exit.
    runtime.shutdown_timeout(Duration::from_millis(500));
    result
}
