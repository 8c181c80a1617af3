//! `chuteflow study STUDY.json --out DIR`: a design study run locally, member after member,
//! with the service's validation, results table (`results.csv`, `results.xlsx`,
//! `results.json`) and plots
//! (`plots/*.svg`, `plots/*.png`), with `--report` the print-ready `report.html`; each
//! member's result and deposit under `members/NNNN/`.
//! Identical members are solved once.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use serde_json::Value;

use super::OfflineArgs;
use super::run::{
    ProgressLine, invalid, read_json, result_with_convergence, threads_or_all, write_fields,
};
use crate::encodings::plot::Format;
use crate::encodings::xlsx::table_xlsx;
use crate::run::{Advance, Run};
use crate::scenario::plan::Limits;
use crate::scenario::validate::MAX_CELLS;
use crate::study::plots;
use crate::study::report::{MemberResult, results_table, table_json};
use crate::study::report_html::{GIT_REVISION, Provenance, ReportInput, ReportMember, render};
use crate::study::{StudyLimits, expand};

/// `chuteflow study STUDY.json --out DIR [--threads N]`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Study JSON file (the body of `POST /studies`).
    pub study: PathBuf,
    #[command(flatten)]
    pub output: OfflineArgs,
    /// Also write `report.html`: the study's self-contained, print-ready report.
    #[arg(long)]
    pub report: bool,
}

pub fn study(args: StudyArgs) -> anyhow::Result<()> {
    let body = read_json(&args.study)?;
    let threads = threads_or_all(args.output.threads);
    let level = args.output.cpu.resolve()?;
    let limits = StudyLimits {
        member: Limits {
            max_cells: MAX_CELLS,
            max_snapshots: usize::MAX,
            max_job_seconds: f64::INFINITY,
            solver_threads: threads,
        },
        max_members: usize::MAX,
        max_seconds: f64::INFINITY,
        solver_threads: threads,
    };
    let study = expand(&body, &limits).map_err(|e| invalid("study", &e))?;
    if study.search.is_some() {
        anyhow::bail!("a search study runs on the server only (POST /studies)");
    }
    let n = study.members.len();
    eprintln!(
        "study {:?}: {n} members, estimated {:.0} s on {threads} threads",
        study.name,
        study.estimated_seconds(threads)
    );
    let members_dir = args.output.out.join("members");
    let plots_dir = args.output.out.join("plots");
    for dir in [&members_dir, &plots_dir] {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut solved: HashMap<String, Value> = HashMap::new();
    let mut results: Vec<(Value, bool)> = Vec::with_capacity(n);
    let mut panels = Vec::new();
    let mut grain = 0.0;
    let mut bar = ProgressLine::new();
    let values: Vec<Value> = study
        .members
        .iter()
        .map(|m| Value::Object(m.values.iter().cloned().collect()))
        .collect();
    for (k, member) in study.members.iter().enumerate() {
        let key = serde_json::to_string(&member.scenario)?;
        let dir = members_dir.join(format!("{k:04}"));
        std::fs::create_dir_all(&dir)?;
        if let Some(result) = solved.get(&key) {
            std::fs::write(
                dir.join("result.json"),
                serde_json::to_string_pretty(result)?,
            )?;
            results.push((result.clone(), true));
            continue;
        }
        bar.prefix = format!("member {}/{n}  ", k + 1);
        let mut run = Run::new(&member.scenario, threads)?;
        run.set_cpu_level(level)?;
        while !matches!(run.advance()?, Advance::Finished) {
            bar.show(&run.progress());
        }
        bar.finish(&run.progress());
        let result =
            serde_json::to_value(result_with_convergence(&run, threads, level, &mut bar)?)?;
        let fields = run.fields();
        grain = member.scenario.material.material().grain_diameter_m;
        write_fields(&dir, "deposit_", &fields, grain)?;
        std::fs::write(
            dir.join("result.json"),
            serde_json::to_string_pretty(&result)?,
        )?;
        if panels.len() < plots::MAX_DEPOSIT_PANELS {
            panels.push(plots::deposit_panel(
                plots::member_label(
                    &study.name,
                    k,
                    &study.parameters,
                    &values[k],
                    &member.scenario.name,
                ),
                &member.scenario,
                fields.h,
                fields.solid,
            ));
        }
        solved.insert(key, result.clone());
        results.push((result, false));
    }
    let ids: Vec<String> = (0..n).map(|k| format!("member-{k:04}")).collect();
    let rows: Vec<MemberResult> = results
        .iter()
        .enumerate()
        .map(|(k, (result, reused))| MemberResult {
            index: k,
            job_id: &ids[k],
            status: "successful",
            values: &values[k],
            result: Some(result),
            reused: *reused,
        })
        .collect();
    let table = results_table(&study.parameters, &rows);
    std::fs::write(args.output.out.join("results.csv"), table.to_csv())?;
    let about = [
        ("study".to_string(), study.name.clone()),
        ("chuteflow version".into(), env!("CARGO_PKG_VERSION").into()),
        ("git revision".into(), GIT_REVISION.into()),
        ("solver threads".into(), threads.to_string()),
        (
            "command".into(),
            format!("chuteflow study {}", args.study.display()),
        ),
    ];
    std::fs::write(
        args.output.out.join("results.xlsx"),
        table_xlsx(&table, &about)?,
    )?;
    std::fs::write(
        args.output.out.join("results.json"),
        serde_json::to_string_pretty(&table_json(&table))?,
    )?;
    let figures = [
        ("dead-zone-collapse", plots::dead_zone_collapse(&table)),
        ("vacuum", plots::vacuum(&table)),
        ("vacuum-froude", plots::vacuum_froude(&table)),
    ];
    // The force on the obstacle against the first varied parameter.
    let force = study.parameters.first().map(|p| {
        (
            "metric-vs-parameter",
            plots::metric_vs_parameter(&table, "force_x_n", p),
        )
    });
    for (name, chart) in figures.into_iter().chain(force) {
        let chart = chart.map_err(anyhow::Error::msg)?;
        write_both(&plots_dir, name, |f| chart.render(f))?;
    }
    let drained = study
        .members
        .iter()
        .all(|m| m.scenario.schedule.drain_start_s.is_some());
    let deposits = plots::deposits(&study.name, panels, grain, drained);
    write_both(&plots_dir, "deposits", |f| deposits.render(f))?;
    if args.report {
        let members = study
            .members
            .iter()
            .zip(&results)
            .enumerate()
            .map(|(k, (m, (result, _)))| {
                Ok(ReportMember {
                    index: k,
                    job_id: ids[k].clone(),
                    status: "successful".into(),
                    values: values[k].clone(),
                    result: Some(result.clone()),
                    scenario_json: Some(serde_json::to_string(&m.scenario)?),
                })
            })
            .collect::<Result<Vec<_>, serde_json::Error>>()?;
        let input = ReportInput {
            name: study.name.clone(),
            spec: body.clone(),
            parameters: study.parameters.clone(),
            search: None,
            plots: plots::report_figures(&table, &deposits, drained),
            downloads: vec![
                ("CSV".into(), "results.csv".into()),
                ("XLSX".into(), "results.xlsx".into()),
            ],
            table,
            members,
            provenance: Provenance {
                version: env!("CARGO_PKG_VERSION").into(),
                git_revision: GIT_REVISION.into(),
                cpu_level: level.name().into(),
                settings: vec![
                    ("solver threads".into(), threads.to_string()),
                    (
                        "command".into(),
                        format!("chuteflow study {} --report", args.study.display()),
                    ),
                ],
                generated: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            },
        };
        std::fs::write(args.output.out.join("report.html"), render(&input))?;
    }
    eprintln!(
        "done: {n} members; results and plots in {}",
        args.output.out.display()
    );
    Ok(())
}

/// Writes `NAME.svg` and `NAME.png`.
fn write_both(
    dir: &Path,
    name: &str,
    render: impl Fn(Format) -> Result<Vec<u8>, crate::encodings::plot::PlotError>,
) -> anyhow::Result<()> {
    for (format, ext) in [(Format::Svg, "svg"), (Format::Png, "png")] {
        std::fs::write(dir.join(format!("{name}.{ext}")), render(format)?)?;
    }
    Ok(())
}
