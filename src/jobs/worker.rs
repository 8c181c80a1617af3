//! The solver side of a job: runs on its own OS thread (the solver team's helpers make up the
//! job's threads), drives [`Run::advance`], and hands everything to store to the async
//! writer through a bounded channel. A panic anywhere in the solver is caught and becomes
//! a failed job.

use std::ops::ControlFlow;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use tokio::sync::mpsc;
use tokio_util::sync::CancellationToken;

use super::writer::WriterMsg;
use crate::run::{
    Advance, FieldPatch, LevelError, PeakReport, Progress, Run, RunResult, Sample,
    attach_convergence, overall_progress,
};
use crate::scenario::Scenario;
use crate::scenario::plan::CostEstimate;
use crate::solver::{CpuLevel, Fields};

/// Progress is written at most this often.
pub const PROGRESS_INTERVAL: Duration = Duration::from_secs(1);

/// Everything the solver thread needs.
pub struct JobRun {
    pub scenario: Scenario,
    pub threads: usize,
    pub cpu_level: CpuLevel,
    /// Decompressed checkpoint bytes to resume from, with the simulated time they hold.
    pub checkpoint: Option<(f64, Vec<u8>)>,
    pub cancel: Arc<AtomicBool>,
    pub shutdown: CancellationToken,
    pub tx: mpsc::Sender<WriterMsg>,
    pub checkpoint_interval: Duration,
}

/// A completed run.
pub struct Finished {
    pub result: RunResult,
    pub deposit: Fields,
    /// The deposit on each refinement patch's fine cells (empty on a uniform grid).
    pub deposit_patches: Vec<FieldPatch>,
    pub peaks: PeakReport,
    pub series: Vec<Sample>,
    pub progress: Progress,
    /// Wall time the solver thread spent handing snapshots and checkpoints over (s).
    pub handover_s: f64,
    /// Wall time of this attempt on the solver thread (s).
    pub wall_s: f64,
}

/// How the solver thread ended.
pub enum Outcome {
    Finished(Box<Finished>),
    /// The cancel flag was raised (the job was dismissed).
    Cancelled,
    /// The server is shutting down; a checkpoint was handed to the writer.
    Interrupted {
        time_s: f64,
    },
    /// The solver failed or panicked, or the writer stopped.
    Failed(String),
}

/// Runs a job to its end; never panics.
pub fn run(job: JobRun) -> Outcome {
    match catch_unwind(AssertUnwindSafe(|| run_inner(job))) {
        Ok(outcome) => outcome,
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Outcome::Failed(format!("the solver panicked: {what}"))
        }
    }
}

const WRITER_GONE: &str = "storing the job's outputs failed (see the server log)";

fn run_inner(job: JobRun) -> Outcome {
    let started = Instant::now();
    // The set-up (rasterising the obstacles) does not look at the flags; see them first.
    if job.cancel.load(Ordering::SeqCst) {
        return Outcome::Cancelled;
    }
    if job.shutdown.is_cancelled() {
        let time_s = job.checkpoint.as_ref().map_or(0.0, |c| c.0);
        return Outcome::Interrupted { time_s };
    }
    // Each grid's share of the job, for progress (one grid: the run's own progress).
    let shares = CostEstimate::of(&job.scenario, job.threads).level_shares();
    let (mut run, resumed_from_s) = match start(&job) {
        Ok(r) => r,
        Err(e) => return Outcome::Failed(e),
    };
    if job
        .tx
        .blocking_send(WriterMsg::Started {
            resumed_from_s,
            progress: overall_progress(&shares, 0, run.progress()),
        })
        .is_err()
    {
        return Outcome::Failed(WRITER_GONE.into());
    }
    let mut samples_sent = run.series().len();
    let mut handover = Duration::ZERO;
    let mut last_progress = Instant::now();
    let mut last_checkpoint = Instant::now();
    loop {
        if job.cancel.load(Ordering::SeqCst) {
            return Outcome::Cancelled;
        }
        if job.shutdown.is_cancelled() {
            return interrupt(&job, &run);
        }
        match run.advance() {
            Err(e) => return Outcome::Failed(e.to_string()),
            Ok(Advance::Finished) => break,
            Ok(Advance::Running) => {}
            Ok(Advance::Snapshot(snapshot)) => {
                let t = Instant::now();
                let samples = run.series()[samples_sent..].to_vec();
                let msg = WriterMsg::Snapshot {
                    snapshot,
                    samples_start: samples_sent,
                    samples,
                };
                samples_sent = run.series().len();
                if job.tx.blocking_send(msg).is_err() {
                    return Outcome::Failed(WRITER_GONE.into());
                }
                handover += t.elapsed();
            }
        }
        if last_progress.elapsed() >= PROGRESS_INTERVAL {
            last_progress = Instant::now();
            // Progress is best-effort: skip it if the writer is busy.
            let progress = overall_progress(&shares, 0, run.progress());
            let _ = job.tx.try_send(WriterMsg::Progress(progress));
        }
        if last_checkpoint.elapsed() >= job.checkpoint_interval {
            let t = Instant::now();
            let msg = WriterMsg::Checkpoint {
                time_s: run.progress().time_s,
                bytes: run.checkpoint(),
            };
            if job.tx.blocking_send(msg).is_err() {
                return Outcome::Failed(WRITER_GONE.into());
            }
            handover += t.elapsed();
            last_checkpoint = Instant::now();
        }
    }
    let mut result = run.finish();
    match coarse_levels(&job, &run, &mut result, &shares) {
        Ok(()) => {}
        Err(LevelError::Stopped) if job.cancel.load(Ordering::SeqCst) => return Outcome::Cancelled,
        Err(LevelError::Stopped) => return interrupt(&job, &run),
        Err(e) => return Outcome::Failed(e.to_string()),
    }
    Outcome::Finished(Box::new(Finished {
        result,
        deposit: run.fields(),
        deposit_patches: run.field_patches(),
        peaks: run.peaks(),
        series: run.series().to_vec(),
        progress: run.progress(),
        handover_s: handover.as_secs_f64(),
        wall_s: started.elapsed().as_secs_f64(),
    }))
}

/// Hands the writer a checkpoint of `run` for a shutdown and ends the attempt.
fn interrupt(job: &JobRun, run: &Run) -> Outcome {
    let time_s = run.progress().time_s;
    let msg = WriterMsg::Checkpoint {
        time_s,
        bytes: run.checkpoint(),
    };
    if job.tx.blocking_send(msg).is_err() {
        return Outcome::Failed(WRITER_GONE.into());
    }
    Outcome::Interrupted { time_s }
}

/// Runs the coarse grids of `numerics.convergence_levels` after the finished fine `run` and
/// attaches the `convergence` group to its `result`; stops on cancellation or shutdown (a
/// shutdown checkpoints the finished fine run, so the next attempt runs only these again).
/// Progress keeps the fine run's time and step and names the grid in its message.
fn coarse_levels(
    job: &JobRun,
    run: &Run,
    result: &mut RunResult,
    shares: &[f64],
) -> Result<(), LevelError> {
    let fine = run.progress();
    let levels = job.scenario.numerics.convergence_levels;
    let mut last_progress: Option<Instant> = None;
    attach_convergence(
        &job.scenario,
        result,
        job.threads,
        job.cpu_level,
        |level, p| {
            if job.cancel.load(Ordering::SeqCst) || job.shutdown.is_cancelled() {
                return ControlFlow::Break(());
            }
            if last_progress.is_none_or(|t| t.elapsed() >= PROGRESS_INTERVAL) {
                last_progress = Some(Instant::now());
                let grid = job.scenario.coarsened(level as u32).domain;
                let progress = Progress {
                    time_s: fine.time_s,
                    end_time_s: fine.end_time_s,
                    step: fine.step,
                    ..overall_progress(shares, level, *p)
                };
                let message = format!(
                    "running: convergence grid {} of {levels} ({} × {} cells), t = {:.3} s of {:.3} s",
                    level + 1,
                    grid.cells_x,
                    grid.cells_y,
                    p.time_s,
                    p.end_time_s
                );
                // Best-effort, like every progress report.
                let _ = job.tx.try_send(WriterMsg::Noted { progress, message });
            }
            ControlFlow::Continue(())
        },
    )
}

/// Sets the run up at the job's CPU level: resumes from the checkpoint when there is a
/// usable one.
fn start(job: &JobRun) -> Result<(Run, Option<f64>), String> {
    let (mut run, resumed) = resume_or_new(job)?;
    run.set_cpu_level(job.cpu_level)
        .map_err(|e| e.to_string())?;
    Ok((run, resumed))
}

fn resume_or_new(job: &JobRun) -> Result<(Run, Option<f64>), String> {
    if let Some((time_s, bytes)) = &job.checkpoint {
        match Run::resume(&job.scenario, job.threads, bytes) {
            Ok(run) => return Ok((run, Some(*time_s))),
            Err(e) => {
                tracing::warn!(error = %e, "checkpoint unusable; restarting the job from t = 0")
            }
        }
    }
    Run::new(&job.scenario, job.threads)
        .map(|run| (run, None))
        .map_err(|e| e.to_string())
}
