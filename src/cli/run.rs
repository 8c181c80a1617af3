//! `chuteflow run SCENARIO.json --out DIR`: one scenario to completion, with a progress line
//! on stderr, writing `result.json`, `timeseries.csv`, every snapshot field and the final
//! deposit as `.npy` (little-endian f32, C order, shape [cells_y, cells_x]) and PNG pictures
//! (a refined run's snapshots and deposit also on the uniform finest grid, `NNNN_finest_*`
//! and `deposit_finest_*`), and the peak
//! fields as `peak_*.npy`.

use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context as _;

use super::OfflineArgs;
use crate::encodings::{self, encode_npy};
use crate::run::{
    Advance, PeakReport, Progress, RunOf, RunResult, attach_convergence, series_table,
};
use crate::scenario::plan::CostEstimate;
use crate::scenario::{FieldError, Scenario, parse_scenario};
use crate::solver::config::SolverConfig;
use crate::solver::{CpuLevel, Fields, Real};

/// `chuteflow run SCENARIO.json --out DIR [--threads N] [--precision f32|f64]`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario JSON file.
    pub scenario: PathBuf,
    #[command(flatten)]
    pub output: OfflineArgs,
    /// Precision of the solver's fields: `f32` (the service's, default) or `f64`, the
    /// reference that f32 runs are checked against (docs/validation.md, "Robustness of the
    /// default"). `f64` runs one grid only (no `numerics.convergence_levels`).
    #[arg(long, value_enum, default_value_t = Precision::F32)]
    pub precision: Precision,
}

/// The fields' floating-point precision of an offline run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Precision {
    F32,
    F64,
}

pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let json = read_json(&args.scenario)?;
    let scenario = parse_scenario(&json).map_err(|e| invalid("scenario", &e.0))?;
    match args.precision {
        Precision::F32 => solve::<f32>(&args, &scenario),
        Precision::F64 if scenario.numerics.convergence_levels > 1 => Err(anyhow::anyhow!(
            "--precision f64 runs one grid: set numerics.convergence_levels to 1"
        )),
        Precision::F64 => solve::<f64>(&args, &scenario),
    }
}

/// The run of `run` with fields of precision `R`.
fn solve<R: Real>(args: &RunArgs, scenario: &Scenario) -> anyhow::Result<()> {
    let threads = threads_or_all(args.output.threads);
    let level = args.output.cpu.resolve()?;
    let snapshots = args.output.out.join("snapshots");
    std::fs::create_dir_all(&snapshots)
        .with_context(|| format!("cannot create {}", snapshots.display()))?;

    let estimate = CostEstimate::of(scenario, threads);
    eprintln!(
        "estimated {:.1} s on {threads} threads ({:.3e} cell updates; the dry run's cost \
         estimate)",
        estimate.estimated_seconds, estimate.cell_updates
    );
    let mut run = RunOf::<R>::new(scenario, threads)?;
    run.set_cpu_level(level)?;
    let grain = scenario.material.material().grain_diameter_m;
    let mut bar = ProgressLine::new();
    loop {
        match run.advance()? {
            Advance::Running => bar.show(&run.progress()),
            Advance::Snapshot(s) => {
                write_fields(&snapshots, &format!("{:04}_", s.index), &s.fields, grain)?;
                if let Some(finest) = run.solver().finest_fields() {
                    let prefix = format!("{:04}_finest_", s.index);
                    write_fields(&snapshots, &prefix, &finest, grain)?;
                }
                bar.show(&run.progress());
            }
            Advance::Finished => break,
        }
    }
    bar.finish(&run.progress());
    let result = result_with_convergence(&run, threads, level, &mut bar)?;
    write_fields(&args.output.out, "deposit_", &run.fields(), grain)?;
    // A refined run's deposit also on the uniform finest grid (the patches' fine cells, each
    // base cell elsewhere repeated), which its diagnostics read.
    if let Some(finest) = run.solver().finest_fields() {
        write_fields(&args.output.out, "deposit_finest_", &finest, grain)?;
    }
    write_peaks(&args.output.out, &run.peaks(), run.solver().config())?;
    std::fs::write(
        args.output.out.join("result.json"),
        serde_json::to_string_pretty(&result)?,
    )?;
    std::fs::write(
        args.output.out.join("timeseries.csv"),
        series_table(run.series()).to_csv(),
    )?;
    eprintln!(
        "done: {} steps in {:.1} s ({:.3e} cell-steps/s, {:.1} % skipped as static); mass balance \
         error {:.2e}; outputs in {}",
        result.run.steps,
        result.run.wall_time_s,
        result.run.cell_steps_per_s,
        100.0 * result.run.skipped_cell_fraction,
        result.mass_balance.relative_error,
        args.output.out.display()
    );
    Ok(())
}

/// The finished run's result with the `convergence` group of `numerics.convergence_levels`:
/// its coarse grids are run here, with their progress on `bar`.
pub(super) fn result_with_convergence<R: Real>(
    run: &RunOf<R>,
    threads: usize,
    level: CpuLevel,
    bar: &mut ProgressLine,
) -> anyhow::Result<RunResult> {
    let mut result = run.finish();
    let scenario = run.scenario();
    let levels = scenario.numerics.convergence_levels;
    let prefix = bar.prefix.clone();
    let mut last = None;
    attach_convergence(scenario, &mut result, threads, level, |k, p| {
        bar.prefix = format!("{prefix}convergence grid {}/{levels}  ", k + 1);
        bar.show(p);
        last = Some(*p);
        ControlFlow::Continue(())
    })?;
    if let Some(p) = last {
        bar.finish(&p);
    }
    bar.prefix = prefix;
    Ok(result)
}

/// Writes `peak_{h,speed,pressure,time_h,time_speed,time_pressure}.npy`.
fn write_peaks(dir: &Path, peaks: &PeakReport, config: &SolverConfig) -> anyhow::Result<()> {
    for (name, data) in &peaks.arrays {
        let npy = encode_npy(data, config.cells_y, config.cells_x);
        std::fs::write(dir.join(format!("peak_{name}.npy")), npy)?;
    }
    Ok(())
}

/// The JSON document in a file.
pub(super) fn read_json(path: &Path) -> anyhow::Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not valid JSON", path.display()))
}

/// An error listing every problem of an invalid `what`, one `pointer: reason` a line.
pub(super) fn invalid(what: &str, problems: &[FieldError]) -> anyhow::Error {
    let lines: Vec<String> = problems
        .iter()
        .map(|f| format!("  {}: {}", f.pointer, f.reason))
        .collect();
    anyhow::anyhow!("invalid {what}:\n{}", lines.join("\n"))
}

/// The given solver threads, or all cores.
pub(super) fn threads_or_all(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Writes `PREFIX{h,u,v,static}.npy` and `PREFIXh.png`.
pub(super) fn write_fields(
    dir: &Path,
    prefix: &str,
    f: &Fields,
    grain_diameter_m: f64,
) -> anyhow::Result<()> {
    let (rows, cols) = (f.cells_y, f.cells_x);
    for (name, data) in [
        ("h", &f.h),
        ("u", &f.u),
        ("v", &f.v),
        ("static", &f.static_mask),
    ] {
        std::fs::write(
            dir.join(format!("{prefix}{name}.npy")),
            encode_npy(data, rows, cols),
        )?;
    }
    let scale = encodings::auto_scale("h", &f.h, grain_diameter_m);
    std::fs::write(
        dir.join(format!("{prefix}h.png")),
        encodings::encode_png(&f.h, rows, cols, &f.solid, scale),
    )?;
    Ok(())
}

/// Progress on stderr: a live line on a terminal, otherwise a line every 10 s.
pub(super) struct ProgressLine {
    tty: bool,
    last: Option<Instant>,
    /// Shown before the run's progress (e.g. the member of a study).
    pub prefix: String,
}

impl ProgressLine {
    pub fn new() -> Self {
        ProgressLine {
            tty: std::io::stderr().is_terminal(),
            last: None,
            prefix: String::new(),
        }
    }

    fn line(&self, p: &Progress) -> String {
        let eta = p.eta_s.map_or("--".into(), |s| {
            format!("{}m{:02}s", (s / 60.0) as u64, (s % 60.0) as u64)
        });
        format!(
            "{}t = {:8.3} / {:.1} s  {:5.1} %  ETA {eta}  {:.1} M cell-steps/s",
            self.prefix,
            p.time_s,
            p.end_time_s,
            p.percent,
            p.cell_steps_per_s / 1e6
        )
    }

    pub fn show(&mut self, p: &Progress) {
        let every = if self.tty {
            Duration::from_millis(250)
        } else {
            Duration::from_secs(10)
        };
        if self.last.is_some_and(|t| t.elapsed() < every) {
            return;
        }
        self.last = Some(Instant::now());
        let mut err = std::io::stderr();
        if self.tty {
            let _ = write!(err, "\r{}", self.line(p));
        } else {
            let _ = writeln!(err, "{}", self.line(p));
        }
        let _ = err.flush();
    }

    pub fn finish(&mut self, p: &Progress) {
        self.last = None;
        self.show(p);
        if self.tty {
            eprintln!();
        }
    }
}
