//! `chuteflow worker`: solver workers without the HTTP server, on a store that API
//! processes share. Runs until SIGINT/SIGTERM (running jobs are checkpointed and handed back
//! to the queue at once), or until it was idle for `--exit-when-idle` seconds, or until its
//! `--max-jobs` jobs have ended.

use std::time::{Duration, Instant};

use tokio_util::sync::CancellationToken;

use super::{DB_GRACE, JOBS_GRACE, shutdown_signal};
use crate::config::WorkerArgs;
use crate::jobs::{JobSystem, identity};

/// How often the idle and job budgets are looked at.
const LOOK: Duration = Duration::from_millis(250);

/// Why a worker process stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Exit {
    Signal,
    Idle,
    Budget,
}

/// Builds a tokio runtime and works until a signal or a budget ends it.
pub fn work_blocking(args: WorkerArgs) -> anyhow::Result<()> {
    args.validate()?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    let result = runtime.block_on(work(args));
    runtime.shutdown_timeout(Duration::from_millis(500));
    result
}

async fn work(args: WorkerArgs) -> anyhow::Result<()> {
    let stop = CancellationToken::new();
    let waiting = {
        let stop = stop.clone();
        tokio::spawn(async move {
            shutdown_signal().await;
            stop.cancel();
        })
    };
    let db = super::store::open(&args.store, &stop).await?;
    let settings = args.work.worker_settings(args.jobs)?;
    let me = identity("worker", args.jobs, settings.cpu_level);
    tracing::info!(worker = %me.id, jobs = args.jobs, threads_per_job = settings.threads_per_job,
        cpu_level = %settings.cpu_level, "worker started");
    let jobs = JobSystem::start(db.clone(), settings, me, args.max_jobs);
    let idle_limit = args.exit_when_idle_s.map(Duration::from_secs_f64);
    let mut idle_since: Option<Instant> = None;
    let exit = loop {
        tokio::select! {
            _ = stop.cancelled() => break Exit::Signal,
            _ = tokio::time::sleep(LOOK) => {}
        }
        if jobs.budget_spent() {
            break Exit::Budget;
        }
        let (running, _) = jobs.activity();
        idle_since = match running {
            0 => Some(idle_since.unwrap_or_else(Instant::now)),
            _ => None,
        };
        if let (Some(limit), Some(since)) = (idle_limit, idle_since)
            && since.elapsed() >= limit
        {
            break Exit::Idle;
        }
    };
    waiting.abort();
    tracing::info!(reason = ?exit, "worker stopping");
    if tokio::time::timeout(JOBS_GRACE, jobs.shutdown())
        .await
        .is_err()
    {
        tracing::warn!(
            "a solver did not stop within {JOBS_GRACE:?}; its lease expires and another worker resumes it"
        );
    }
    if tokio::time::timeout(DB_GRACE, db.close()).await.is_err() {
        tracing::warn!("database connections still busy at exit");
    }
    tracing::info!("worker stopped");
    Ok(())
}
