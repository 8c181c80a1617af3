//! Job queue and solver workers.
//!
//! `CHUTEFLOW_WORKERS` async worker loops ([`queue`]) claim queued jobs from SQLite (FIFO,
//! atomically) and run each on a dedicated OS thread ([`worker`]), never on the async
//! runtime. The solver thread hands progress, snapshots and checkpoints to an async writer
//! task ([`writer`]) through a bounded channel, so storing barely stalls the solver.
//!
//! Cancellation: `DELETE /jobs/{id}` marks the row dismissed and raises the job's cancel
//! flag; the solver thread checks it between `Run::advance` calls (each ≤ 250 ms).
//! Shutdown: the [`JobSystem`]'s token stops the claim loops; running jobs checkpoint and
//! go back to the queue, to be resumed by the next start.

mod queue;
mod retry;
mod search;
mod worker;
mod writer;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use tokio::sync::Notify;
use tokio::task::JoinHandle;
use tokio_util::sync::CancellationToken;

use crate::solver::CpuLevel;
use crate::storage::Db;

/// Settings of the workers.
#[derive(Debug, Clone)]
pub struct WorkerSettings {
    pub workers: usize,
    pub threads_per_job: usize,
    /// CPU level of the solvers' sweeps (validated at start-up: this CPU supports it).
    pub cpu_level: CpuLevel,
    pub checkpoint_interval: Duration,
    /// Most snapshots stored per job (later ones are dropped).
    pub max_snapshots: usize,
    /// How long a running job retries a storage write that fails for a passing reason
    /// (busy, locked, disk full) before it is paused and requeued.
    pub storage_retry: Duration,
}

/// Shared state of the worker pool. A poisoned lock is recovered, as in the solver: the map
/// is consistent after every insert or remove, so a panic elsewhere cannot leave it torn.
#[derive(Debug, Default)]
pub(crate) struct Shared {
    /// Wakes an idle worker when a job is queued.
    wake: Notify,
    /// Cancel flags of running jobs, by job id.
    cancels: Mutex<HashMap<String, Arc<AtomicBool>>>,
}

impl Shared {
    fn register(&self, id: &str) -> Arc<AtomicBool> {
        let flag = Arc::new(AtomicBool::new(false));
        self.cancels
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .insert(id.to_string(), flag.clone());
        flag
    }

    fn unregister(&self, id: &str) {
        self.cancels
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .remove(id);
    }
}

/// The worker pool.
pub struct JobSystem {
    shared: Arc<Shared>,
    shutdown: CancellationToken,
    handles: Vec<JoinHandle<()>>,
}

impl JobSystem {
    /// Starts the worker loops.
    pub fn start(db: Db, settings: WorkerSettings) -> JobSystem {
        let shared = Arc::new(Shared::default());
        let shutdown = CancellationToken::new();
        let mut handles: Vec<_> = (0..settings.workers.max(1))
            .map(|n| {
                let w = queue::WorkerLoop {
                    number: n,
                    db: db.clone(),
                    settings: settings.clone(),
                    shared: shared.clone(),
                    shutdown: shutdown.clone(),
                };
                tokio::spawn(w.run())
            })
            .collect();
        // The one-parameter searches of studies queue their next members.
        handles.push(tokio::spawn(search::drive(
            db,
            shared.clone(),
            shutdown.clone(),
        )));
        JobSystem {
            shared,
            shutdown,
            handles,
        }
    }

    /// A handle for the API: wakes workers and cancels jobs.
    pub fn handle(&self) -> JobHandle {
        JobHandle {
            shared: self.shared.clone(),
        }
    }

    /// Stops claiming work, checkpoints running jobs and requeues them; returns when every
    /// worker has stopped.
    pub async fn shutdown(self) {
        self.shutdown.cancel();
        for h in self.handles {
            if let Err(e) = h.await {
                tracing::error!(error = %e, "worker loop ended abnormally");
            }
        }
    }
}

/// What the API needs of the worker pool.
#[derive(Debug, Clone)]
pub struct JobHandle {
    shared: Arc<Shared>,
}

impl JobHandle {
    /// A job was queued.
    pub fn notify_queued(&self) {
        self.shared.wake.notify_one();
    }

    /// Asks the worker running job `id` (if any, in this process) to stop.
    pub fn cancel(&self, id: &str) {
        let cancels = self.shared.cancels.lock();
        if let Some(flag) = cancels.unwrap_or_else(PoisonError::into_inner).get(id) {
            flag.store(true, Ordering::SeqCst);
        }
    }
}
