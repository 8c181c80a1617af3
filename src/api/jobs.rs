//! Jobs: execution and the dry run, a job's status and dismissal, the job list, the results
//! as the execute request asked for them, and callbacks to a job's subscriber.

pub(super) mod callbacks;
pub(super) mod execute;
pub(super) mod list;
pub(super) mod request;
pub(super) mod results;
pub(super) mod status;
pub(super) mod subscriber;
