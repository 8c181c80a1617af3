//! The state every handler shares: the store, the worker pool's handle, the settings, who may
//! do what, and the documents and counters built once at start-up.

use std::sync::Arc;

use crate::api::auth::Access;
use crate::api::fields::whole::WholeFields;
use crate::api::fleet::metrics::Metrics;
use crate::api::ogc::{meta, openapi};
use crate::config::ServeArgs;
use crate::jobs::JobHandle;
use crate::solver::CpuLevel;
use crate::storage::Db;

/// State shared by the handlers.
#[derive(Clone)]
pub(crate) struct AppState(Arc<Inner>);

struct Inner {
    db: Db,
    jobs: JobHandle,
    config: ServeArgs,
    access: Access,
    threads_per_job: usize,
    /// The solvers' CPU level (`/health`).
    cpu_level: CpuLevel,
    openapi: openapi::Documents,
    process_description: serde_json::Value,
    metrics: Metrics,
    /// Permits of whole-field downloads (`CHUTEFLOW_MAX_ENCODINGS`).
    whole_fields: WholeFields,
}

impl AppState {
    /// The handlers' state over a database, a worker pool and the access settings (read
    /// before the database is opened, [`Access::from_config`]).
    pub(crate) fn new(
        db: Db,
        jobs: JobHandle,
        config: ServeArgs,
        access: Access,
        (threads_per_job, cpu_level): (usize, CpuLevel),
    ) -> anyhow::Result<AppState> {
        let openapi = openapi::Documents::new()?;
        let process_description = meta::process_description(&openapi.doc)?;
        Ok(AppState(Arc::new(Inner {
            access,
            db,
            jobs,
            threads_per_job,
            cpu_level,
            openapi,
            process_description,
            metrics: Metrics::new()?,
            whole_fields: WholeFields::new(config.max_encodings),
            config,
        })))
    }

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
    pub fn cpu_level(&self) -> CpuLevel {
        self.0.cpu_level
    }
    pub fn access(&self) -> &Access {
        &self.0.access
    }
    pub fn process_description(&self) -> &serde_json::Value {
        &self.0.process_description
    }
    pub(super) fn metrics(&self) -> &Metrics {
        &self.0.metrics
    }
    pub(super) fn whole_fields(&self) -> &WholeFields {
        &self.0.whole_fields
    }
    pub(super) fn openapi(&self) -> &openapi::Documents {
        &self.0.openapi
    }
}
