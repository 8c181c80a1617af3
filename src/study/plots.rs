//! The figures of a study, from its results table: the dead-zone collapse (the paper's
//! figure 20(b)), the vacuum length against (8.8) and against Fr (figure 22), any metric
//! against a varied parameter, and (with the members' fields) the deposits side by side.
//! Axis labels, legend titles and member labels come from the one table of quantities
//! ([`Quantity::of_column`]); a plot with nothing to show says why instead.

use serde_json::Value;

use super::names;
use crate::encodings::csv::{Cell, Table};
use crate::encodings::plot::{Chart, Format, Panel, Series, SmallMultiples};
use crate::encodings::{ColourScale, Quantity, significant};
use crate::scenario::Scenario;

/// Most members shown side by side in `deposits`.
pub const MAX_DEPOSIT_PANELS: usize = 9;

/// The study plot names, as in `GET /studies/{id}/plots/{name}`.
pub const PLOTS: [&str; 5] = [
    "dead-zone-collapse",
    "vacuum",
    "vacuum-froude",
    "metric-vs-parameter",
    "deposits",
];

fn column(t: &Table, name: &str) -> Option<usize> {
    t.columns.iter().position(|c| c == name)
}

fn number(c: &Cell) -> Option<f64> {
    match c {
        Cell::Number(x) => Some(*x),
        Cell::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A member's value of a column as a legend entry: `slope 35°`.
fn entry(t: &Table, column: usize, c: &Cell) -> String {
    let q = Quantity::of_column(&t.columns[column]);
    match c {
        Cell::Number(x) => q.value_text(*x),
        Cell::Integer(i) => q.value_text(*i as f64),
        Cell::Text(s) => format!("{} {s}", q.short),
        Cell::Empty => format!("{} –", q.short),
    }
}

/// Points (x column, y column) of the table, one series per value of `group` (a column),
/// or one series named `all` without it.
fn grouped(t: &Table, x: usize, y: usize, group: Option<usize>, all: &str) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    for row in &t.rows {
        let (Some(px), Some(py)) = (number(&row[x]), number(&row[y])) else {
            continue;
        };
        let name = group.map_or_else(|| all.to_string(), |g| entry(t, g, &row[g]));
        match series.iter_mut().find(|s| s.label == name) {
            Some(s) => s.points.push((px, py)),
            None => series.push(Series {
                label: name,
                points: vec![(px, py)],
                joined: false,
            }),
        }
    }
    series
}

/// The varied parameters of the table (the pointer columns after `status`).
fn parameters(t: &Table) -> Vec<usize> {
    let first = column(t, "status").map_or(0, |s| s + 1);
    (first..t.columns.len())
        .take_while(|&k| t.columns[k].starts_with('/'))
        .collect()
}

/// The legend's title for series told apart by `group`.
fn legend_title(t: &Table, group: Option<usize>) -> String {
    group.map_or_else(String::new, |g| Quantity::of_column(&t.columns[g]).label)
}

/// The chart, or a message when no member has a point to plot yet.
fn or_empty(chart: Chart, what: &str) -> Chart {
    if chart.message.is_none() && chart.series.iter().all(|s| s.points.is_empty()) {
        let title = chart.title.clone();
        return Chart::message(
            title,
            format!("No member has a value of {what} (yet): nothing to plot."),
        );
    }
    chart
}

/// Simulated against theory, with y = x: `simulated` and `theory` are column names.
fn collapse(t: &Table, title: &str, simulated: &str, theory: &str) -> Result<Chart, String> {
    let (Some(y), Some(x)) = (column(t, simulated), column(t, theory)) else {
        return Err(format!("the results table has no {simulated} or {theory}"));
    };
    let group = parameters(t).first().copied();
    let q = Quantity::of_column(simulated);
    let chart = Chart {
        title: title.into(),
        x_label: Quantity::of_column(theory).heading(),
        y_label: format!("{}, simulated ({})", q.label, q.units),
        legend_title: legend_title(t, group),
        series: grouped(t, x, y, group, "members"),
        identity_line: true,
        message: None,
    };
    Ok(or_empty(chart, &q.label))
}

/// The simulated dead-zone length against (7.23): the paper's figure 20(b).
pub fn dead_zone_collapse(t: &Table) -> Result<Chart, String> {
    collapse(
        t,
        "Dead-zone length against the theory (7.23)",
        "dead_zone_length_m",
        "theory_dead_zone_length_m",
    )
}

/// The simulated vacuum length against (8.8) (figure 22).
pub fn vacuum(t: &Table) -> Result<Chart, String> {
    collapse(
        t,
        "Vacuum length against the theory (8.8)",
        "vacuum_length_m",
        "theory_vacuum_length_m",
    )
}

/// A message instead of a chart whose x values are all one: a vertical line tells nothing.
fn flat_x(chart: Chart, x: &Quantity) -> Chart {
    let xs: Vec<f64> = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .collect();
    match xs.first() {
        Some(&first) if xs.len() > 1 && xs.iter().all(|&v| v == first) => {
            let title = chart.title.clone();
            Chart::message(
                title,
                format!(
                    "The {} is {} in every member: there is nothing to plot against it. Vary what sets it (the slope, the inflow or the material) to see how it matters.",
                    x.label,
                    significant(first)
                ),
            )
        }
        _ => chart,
    }
}

/// The vacuum length against the inflow Froude number, simulated and (8.8).
pub fn vacuum_froude(t: &Table) -> Result<Chart, String> {
    let (Some(fr), Some(sim), Some(th)) = (
        column(t, "froude"),
        column(t, "vacuum_length_m"),
        column(t, "theory_vacuum_length_m"),
    ) else {
        return Err("the results table has no froude or vacuum columns".into());
    };
    let mut series = grouped(t, fr, sim, None, "simulated");
    let mut theory = grouped(t, fr, th, None, "theory (8.8)");
    for s in theory.iter_mut() {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        // A line only where (8.8) is a curve in Fr over the members: with other parameters
        // varied too (slope, width), members of one Fr have several theory values, and a
        // line through them would zigzag.
        s.joined = s.points.windows(2).all(|w| w[0].0 != w[1].0);
    }
    series.append(&mut theory);
    let froude = Quantity::of_column("froude");
    let chart = Chart {
        title: "Vacuum length against the inflow Froude number".into(),
        x_label: froude.heading(),
        y_label: Quantity::of_column("vacuum_length_m").heading(),
        legend_title: String::new(),
        series,
        identity_line: false,
        message: None,
    };
    Ok(or_empty(flat_x(chart, &froude), "the vacuum length"))
}

/// `metric` against the varied `parameter`, one line per value of another varied parameter.
pub fn metric_vs_parameter(t: &Table, metric: &str, parameter: &str) -> Result<Chart, String> {
    let y = column(t, metric).ok_or_else(|| {
        format!(
            "no metric {metric:?}; the table's columns are {}",
            t.columns.join(", ")
        )
    })?;
    let x = column(t, parameter).ok_or_else(|| {
        format!(
            "no column {parameter:?}; the varied parameters are {}",
            parameters(t)
                .iter()
                .map(|&k| t.columns[k].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    let group = parameters(t).into_iter().find(|&k| k != x);
    let (qy, qx) = (Quantity::of_column(metric), Quantity::of_column(parameter));
    let mut series = grouped(t, x, y, group, &qy.label);
    for s in series.iter_mut() {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        s.joined = true;
    }
    let chart = Chart {
        title: format!("{} against {}", capitalised(&qy.label), qx.label),
        x_label: qx.heading(),
        y_label: qy.heading(),
        legend_title: legend_title(t, group),
        series,
        identity_line: false,
        message: None,
    };
    Ok(or_empty(chart, &qy.label))
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// One member's final thickness as a panel of the `deposits` figure, titled by the
/// member's name (`width_slope #3: slope 35°, width 0.06 m`).
pub fn deposit_panel(name: String, scenario: &Scenario, h: Vec<f32>, solid: Vec<bool>) -> Panel {
    Panel {
        title: name,
        values: h,
        solid,
        rows: scenario.domain.cells_y,
        cols: scenario.domain.cells_x,
        length_m: scenario.domain.length_m,
        width_m: scenario.domain.width_m,
    }
}

/// A member's name for plots and the report: after the study and its varied values (a
/// listed member's, varying nothing, after its own name `own`).
pub fn member_label(
    study: &str,
    index: usize,
    parameters: &[String],
    values: &Value,
    own: &str,
) -> String {
    names::member_name(study, index, &names::member_what(parameters, values, own))
}

/// The title of the deposits figure: a deposit only when every member drains.
pub fn deposits_title(drained: bool) -> &'static str {
    if drained {
        "final deposit thickness h"
    } else {
        "final state (no drainage), thickness h"
    }
}

/// The members' final thickness side by side on one colour scale (0 to the largest value),
/// grain-free (thinner than a grain diameter `grain_m`) light grey; a deposit only when every
/// member drains (`drained`), else the final state.
pub fn deposits(
    study_name: &str,
    panels: Vec<Panel>,
    grain_m: f64,
    drained: bool,
) -> SmallMultiples {
    let max = panels
        .iter()
        .flat_map(|p| p.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold(1e-6f32, f32::max);
    SmallMultiples {
        title: format!(
            "{study_name}: {}, {} members",
            deposits_title(drained),
            panels.len()
        ),
        panels,
        scale: ColourScale::Thickness {
            min_m: 0.0,
            max_m: max,
            grain_free_below_m: grain_m as f32,
        },
        range: (0.0, max),
        quantity: Quantity::of_field("h"),
        grain_free_note: format!(
            "grain-free (h < one grain, {} mm)",
            significant(1e3 * grain_m)
        ),
    }
}

/// The report's figures as PNGs (title, bytes or why not drawn): the collapses, the
/// vacuum against Fr, and the deposits.
pub fn report_figures(
    t: &Table,
    deposits: &SmallMultiples,
    drained: bool,
) -> Vec<(String, Result<Vec<u8>, String>)> {
    // A chart with nothing to show is the report's sentence, not a picture of one.
    let png = |c: Result<Chart, String>| match c {
        Ok(Chart {
            message: Some(why), ..
        }) => Err(why),
        c => c.and_then(|c| c.render(Format::Png).map_err(|e| e.to_string())),
    };
    vec![
        (
            "Dead-zone length against the theory (7.23)".into(),
            png(dead_zone_collapse(t)),
        ),
        (
            "Vacuum length against the theory (8.8)".into(),
            png(vacuum(t)),
        ),
        (
            "Vacuum length against the inflow Froude number".into(),
            png(vacuum_froude(t)),
        ),
        (
            format!("The members' {}", deposits_title(drained)),
            deposits.render(Format::Png).map_err(|e| e.to_string()),
        ),
    ]
}

#[cfg(test)]
mod tests;
