//! Retrying storage operations that fail for a passing reason (a busy or locked database, a
//! full disk): with exponential backoff, within a time budget. During a shutdown a retry
//! gives up after [`SHUTDOWN_GRACE`], so that the process still exits in time (a job left
//! `running` is requeued by the next start).

use std::future::Future;
use std::time::{Duration, Instant};

use tokio_util::sync::CancellationToken;

use crate::storage::StorageError;

/// First wait between attempts; doubles up to [`MAX_DELAY`].
const FIRST_DELAY: Duration = Duration::from_millis(50);
const MAX_DELAY: Duration = Duration::from_secs(2);
/// How long retries go on once the server is shutting down.
pub const SHUTDOWN_GRACE: Duration = Duration::from_secs(3);

/// How long an operation is retried.
#[derive(Debug, Clone, Copy)]
pub enum Budget {
    /// Transient errors only, for at most this long: a running job's writes.
    Transient(Duration),
    /// Any error but a lost job, until the server stops: a job's final state change,
    /// which must land or the row would say `running` for a job nobody runs.
    UntilStopped,
}

/// Runs `op` until it succeeds or `budget` gives up; returns its last error then.
pub async fn retry<T, F, Fut>(
    what: &str,
    budget: Budget,
    shutdown: &CancellationToken,
    mut op: F,
) -> Result<T, StorageError>
where
    F: FnMut() -> Fut,
    Fut: Future<Output = Result<T, StorageError>>,
{
    let start = Instant::now();
    let mut stopping_since: Option<Instant> = None;
    let mut delay = FIRST_DELAY;
    loop {
        let e = match op().await {
            Ok(v) => return Ok(v),
            Err(e) => e,
        };
        let worth = match budget {
            Budget::Transient(limit) => e.is_transient() && start.elapsed() < limit,
            Budget::UntilStopped => e.is_retryable(),
        };
        if shutdown.is_cancelled() {
            stopping_since.get_or_insert_with(Instant::now);
        }
        if !worth || stopping_since.is_some_and(|t| t.elapsed() >= SHUTDOWN_GRACE) {
            return Err(e);
        }
        tracing::warn!(error = %e, what, retry_in_ms = delay.as_millis() as u64, "storage operation failed; retrying");
        tokio::select! {
            _ = tokio::time::sleep(delay) => {}
            _ = shutdown.cancelled(), if stopping_since.is_none() => {}
        }
        delay = (delay * 2).min(MAX_DELAY);
    }
}
