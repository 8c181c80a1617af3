//! The job row as read: the status columns every listing and status read selects.

use super::JobStatus;

/// The status columns of a job (everything but the scenario and the result).
macro_rules! status_columns {
    () => {
        "seq, id, process_id, status, message, created, started, finished, updated, progress, \
         simulated_time_s, end_time_s, step, eta_s, cell_steps_per_s, resumed_from_s, study_id, \
         study_index, study_label, owner, attempts, worker, attempt_workers"
    };
}
pub(super) use status_columns;

/// A job's status row.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow)]
pub struct JobRow {
    pub seq: i64,
    pub id: String,
    pub process_id: String,
    pub status: JobStatus,
    pub message: Option<String>,
    pub created: String,
    pub started: Option<String>,
    pub finished: Option<String>,
    pub updated: String,
    pub progress: f64,
    pub simulated_time_s: f64,
    pub end_time_s: f64,
    pub step: i64,
    pub eta_s: Option<f64>,
    pub cell_steps_per_s: Option<f64>,
    pub resumed_from_s: Option<f64>,
    /// The study this job is a member of, and its index there.
    pub study_id: Option<String>,
    pub study_index: Option<i64>,
    /// The member's name after the study and its values (`width_slope #4: slope 35°, width
    /// 0.08 m`, [`crate::study::names`]); `None` outside studies and for members stored
    /// before labels were (sqlite 0011, postgres 0003).
    pub study_label: Option<String>,
    /// The client that submitted the job (a name of the tokens file), if a named one did.
    pub owner: Option<String>,
    /// Claims of the job by a worker so far, the worker of the latest (`host/pid`) and of
    /// every claim in order (comma-separated).
    pub attempts: i64,
    pub worker: Option<String>,
    pub attempt_workers: Option<String>,
}

impl JobRow {
    pub fn status(&self) -> JobStatus {
        self.status
    }
}
