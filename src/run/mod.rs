//! Runs of a scenario, for the offline commands and the service's workers alike.
//!
//! Pure: the caller does all I/O. It calls [`Run::advance`] repeatedly; each call runs a
//! bounded number of steps, so the caller can report progress and cancel between calls.
//! [`stepper`] holds the state machine, [`report`] what a run reports (results, the time
//! series, progress), [`checkpoint`] the byte format that lets a run resume.

pub mod checkpoint;
pub mod report;
pub mod stepper;

pub use report::{
    InflowResult, LoadResult, MassBalance, PEAK_FIELD_NAMES, PeakReport, Progress, RunResult,
    RunStats, Sample, Snapshot, series_table,
};
pub use stepper::{Advance, Run, RunOf};
