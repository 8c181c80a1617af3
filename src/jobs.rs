//! Job queue and solver workers.
//!
//! Worker loops ([`queue`]) claim jobs from the store (fair between groups, atomically, under
//! a lease: `storage::leases`) and run each on a dedicated OS thread ([`worker`]), never on
//! the async runtime. The solver thread hands progress, snapshots and checkpoints to an async
//! writer task ([`writer`]) through a bounded channel, so storing barely stalls the solver.
//! The same loops run inside `chuteflow serve` and in `chuteflow worker` processes on other
//! machines; [`fleet`] names this process and beats its heartbeat.
//!
//! Cancellation: `DELETE /jobs/{id}` marks the row dismissed and raises the job's cancel
//! flag in this process; a worker in another process learns it at its next progress write or
//! lease renewal (each ≤ 1 s apart while solving), which fail once the job is no longer held.
//! The solver thread checks the flag between `Run::advance` calls (each ≤ 250 ms).
//! Shutdown: the [`JobSystem`]'s token stops the claim loops; running jobs checkpoint and
//! go back to the queue at once, to be resumed by any worker.

mod fleet;
mod queue;
mod retry;
mod search;
mod worker;
mod writer;

pub use fleet::identity;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use tokio::sync::Notify;
use tokio::task::JoinHandle;
use tokio_util::sync::CancellationToken;

use crate::solver::CpuLevel;
use crate::storage::{Db, LeaseSettings, NewMember, WorkerInfo};
use crate::study::Member;

/// A study member as queued: a new job id, its canonical scenario, its values and what it is
/// called beside its study (its values in words, or a listed member's own name). The one
/// translation of a [`Member`], for a study's creation and a search's later members alike.
pub(crate) fn new_member(m: &Member) -> Result<NewMember, serde_json::Error> {
    let values: serde_json::Map<String, serde_json::Value> = m.values.iter().cloned().collect();
    let parameters: Vec<String> = m.values.iter().map(|(p, _)| p.clone()).collect();
    let values = serde_json::Value::Object(values);
    Ok(NewMember {
        job_id: uuid::Uuid::new_v4().to_string(),
        scenario_json: serde_json::to_string(&m.scenario)?,
        end_time_s: m.scenario.schedule.end_time_s,
        what: crate::study::names::member_what(&parameters, &values, &m.scenario.name),
        values_json: values.to_string(),
    })
}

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
    pub leases: LeaseSettings,
}

/// Shared state of the worker pool. A poisoned lock is recovered, as in the solver: the map
/// is consistent after every insert or remove, so a panic elsewhere cannot leave it torn.
#[derive(Debug, Default)]
pub(crate) struct Shared {
    /// Wakes an idle worker when a job is queued.
    wake: Notify,
    /// Cancel flags of running jobs, by job id.
    cancels: Mutex<HashMap<String, Arc<AtomicBool>>>,
    /// Jobs claimed by this process, and jobs ended here (solved, failed or handed back).
    claimed: AtomicU64,
    ended: AtomicU64,
    /// Most claims this process makes (`chuteflow worker --max-jobs`).
    max_claims: Option<u64>,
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
        self.ended.fetch_add(1, Ordering::SeqCst);
    }

    /// Jobs running in this process now.
    fn running(&self) -> usize {
        self.cancels
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .len()
    }

    /// Reserves one claim of the `--max-jobs` budget; `false` once it is spent.
    fn reserve_claim(&self) -> bool {
        let n = self.claimed.fetch_add(1, Ordering::SeqCst);
        if self.max_claims.is_some_and(|max| n >= max) {
            self.claimed.fetch_sub(1, Ordering::SeqCst);
            return false;
        }
        true
    }

    /// Gives back a reserved claim that found no job.
    fn unreserve_claim(&self) {
        self.claimed.fetch_sub(1, Ordering::SeqCst);
    }
}

/// The worker pool.
pub struct JobSystem {
    shared: Arc<Shared>,
    shutdown: CancellationToken,
    handles: Vec<JoinHandle<()>>,
}

impl JobSystem {
    /// Starts `settings.workers` worker loops (none: an API-only process) as `me`, its
    /// heartbeat, and the search driver; at most `max_claims` jobs are claimed.
    pub fn start(
        db: Db,
        settings: WorkerSettings,
        me: WorkerInfo,
        max_claims: Option<u64>,
    ) -> JobSystem {
        let shared = Arc::new(Shared {
            max_claims,
            ..Shared::default()
        });
        let shutdown = CancellationToken::new();
        let mut handles: Vec<_> = (0..settings.workers)
            .map(|n| {
                let w = queue::WorkerLoop {
                    number: n,
                    name: format!("{}/{}", me.host, me.pid),
                    db: db.clone(),
                    settings: settings.clone(),
                    shared: shared.clone(),
                    shutdown: shutdown.clone(),
                };
                tokio::spawn(w.run())
            })
            .collect();
        if settings.workers > 0 {
            handles.push(tokio::spawn(fleet::beat(
                db.clone(),
                me,
                settings.leases.renew,
                shared.clone(),
                shutdown.clone(),
            )));
        }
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

    /// Jobs running in this process now, and jobs ended here so far.
    pub fn activity(&self) -> (usize, u64) {
        (
            self.shared.running(),
            self.shared.ended.load(Ordering::SeqCst),
        )
    }

    /// Whether every claim `--max-jobs` allows was made and those jobs have ended.
    pub fn budget_spent(&self) -> bool {
        self.shared
            .max_claims
            .is_some_and(|max| self.shared.ended.load(Ordering::SeqCst) >= max)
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
