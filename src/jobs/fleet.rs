//! This process as one of the fleet of workers: its identity (`host/pid`, written into the
//! jobs it claims) and its heartbeat in the store (`GET /workers`), beaten every lease
//! renewal period and removed when it stops.

use std::sync::Arc;
use std::time::Duration;

use tokio_util::sync::CancellationToken;

use super::Shared;
use crate::solver::CpuLevel;
use crate::storage::{Db, WorkerInfo};

/// The machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `unknown`).
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// Who this process is: `role` is `serve` or `worker`, `slots` the jobs it solves at once.
pub fn identity(role: &str, slots: u32, cpu_level: CpuLevel) -> WorkerInfo {
    let host = host_name();
    let pid = std::process::id();
    let nonce = uuid::Uuid::new_v4().simple().to_string();
    WorkerInfo {
        id: format!("{host}/{pid}/{}", &nonce[..8]),
        host,
        pid,
        version: env!("CARGO_PKG_VERSION").to_string(),
        cpu_level: cpu_level.name().to_string(),
        role: role.to_string(),
        slots,
    }
}

/// Beats `me`'s heartbeat every `period` until `shutdown`, then removes it.
pub(super) async fn beat(
    db: Db,
    me: WorkerInfo,
    period: Duration,
    shared: Arc<Shared>,
    shutdown: CancellationToken,
) {
    let mut tick = tokio::time::interval(period);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        tokio::select! {
            _ = shutdown.cancelled() => break,
            _ = tick.tick() => {}
        }
        if let Err(e) = db.worker_heartbeat(&me, shared.running()).await {
            tracing::warn!(error = %e, "the worker heartbeat was not recorded");
        }
    }
    if let Err(e) = db.worker_gone(&me.id).await {
        tracing::warn!(error = %e, "the worker's row was not removed (it ages out)");
    }
}
