//! Runs of a scenario, for the offline commands and the service's workers alike.
//!
//! Pure: the caller does all I/O. It calls [`Run::advance`] repeatedly; each call runs a
//! bounded number of steps, so the caller can report progress and cancel between calls.
//! [`stepper`] holds the state machine, [`report`] what a run reports (results, the time
//! series, progress), [`checkpoint`] the byte format that lets a run resume. [`levels`]
//! runs the coarse grids of `numerics.convergence_levels` and [`convergence`] turns every
//! grid's values into an observed order, an extrapolated value and a GCI.

pub mod checkpoint;
pub mod convergence;
pub mod levels;
pub mod patches;
pub mod report;
pub mod stepper;

pub use convergence::Convergence;
pub use levels::{LevelError, attach_convergence, overall_progress};
pub use patches::PatchGeometry;
pub use report::{
    FieldPatch, InflowResult, LoadResult, MassBalance, PEAK_FIELD_NAMES, PeakPatch, PeakReport,
    Progress, RunResult, RunStats, Sample, Snapshot, series_table,
};
pub use stepper::{Advance, Run, RunOf};
