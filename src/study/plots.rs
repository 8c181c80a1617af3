//! The figures of a study, from its results table: the dead-zone collapse (the paper's
//! figure 20(b)), the vacuum length against (8.8) and against Fr (figure 22), any metric
//! against a varied parameter, and (with the members' fields) the deposits side by side.

use serde_json::Value;

use crate::encodings::ColourScale;
use crate::encodings::csv::{Cell, Table};
use crate::encodings::plot::{Chart, Panel, Series, SmallMultiples};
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

fn label(c: &Cell) -> String {
    match c {
        Cell::Number(x) => crate::study::report_html::number(*x),
        Cell::Integer(i) => i.to_string(),
        Cell::Text(s) => s.clone(),
        Cell::Empty => "–".into(),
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
        let name = group.map_or_else(
            || all.to_string(),
            |g| format!("{} = {}", t.columns[g], label(&row[g])),
        );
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

/// The first varied parameter of the table (the columns between `status` and the metrics).
fn parameters(t: &Table) -> Vec<usize> {
    let first = column(t, "status").map_or(0, |s| s + 1);
    (first..t.columns.len())
        .take_while(|&k| t.columns[k].starts_with('/'))
        .collect()
}

/// Simulated against theory, with y = x: `simulated` and `theory` are column names.
fn collapse(
    t: &Table,
    title: &str,
    simulated: &str,
    theory: &str,
    what: &str,
) -> Result<Chart, String> {
    let (Some(y), Some(x)) = (column(t, simulated), column(t, theory)) else {
        return Err(format!("the results table has no {simulated} or {theory}"));
    };
    let group = parameters(t).first().copied();
    Ok(Chart {
        title: title.into(),
        x_label: format!("{what}, theory (m)"),
        y_label: format!("{what}, simulated (m)"),
        series: grouped(t, x, y, group, "members"),
        identity_line: true,
    })
}

/// The simulated dead-zone length against (7.23): the paper's figure 20(b).
pub fn dead_zone_collapse(t: &Table) -> Result<Chart, String> {
    collapse(
        t,
        "Dead-zone length against theory (7.23)",
        "dead_zone_length_m",
        "theory_dead_zone_length_m",
        "dead-zone length L",
    )
}

/// The simulated vacuum length against (8.8) (figure 22).
pub fn vacuum(t: &Table) -> Result<Chart, String> {
    collapse(
        t,
        "Vacuum length against theory (8.8)",
        "vacuum_length_m",
        "theory_vacuum_length_m",
        "vacuum length x_v",
    )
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
        s.joined = true;
    }
    series.append(&mut theory);
    Ok(Chart {
        title: "Vacuum length against the inflow Froude number".into(),
        x_label: "inflow Froude number Fr (–)".into(),
        y_label: "vacuum length x_v (m)".into(),
        series,
        identity_line: false,
    })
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
    let mut series = grouped(t, x, y, group, metric);
    for s in series.iter_mut() {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
        s.joined = true;
    }
    Ok(Chart {
        title: format!("{metric} against {parameter}"),
        x_label: parameter.trim_start_matches('/').to_string(),
        y_label: metric.to_string(),
        series,
        identity_line: false,
    })
}

/// One member's final thickness as a panel of the `deposits` figure, titled by its index and
/// its varied values in parameter order (`#3 slope_deg = 35, width_m = 0.06`).
pub fn deposit_panel(
    index: usize,
    parameters: &[String],
    values: &Value,
    scenario: &Scenario,
    h: Vec<f32>,
    solid: Vec<bool>,
) -> Panel {
    let varied: Vec<String> = parameters
        .iter()
        .map(|p| {
            let name = p.rsplit('/').next().unwrap_or(p);
            match values.get(p).and_then(Value::as_f64) {
                Some(x) => format!("{name} = {}", crate::study::report_html::number(x)),
                None => format!("{name} = {}", values.get(p).unwrap_or(&Value::Null)),
            }
        })
        .collect();
    Panel {
        title: format!("#{index} {}", varied.join(", ")),
        values: h,
        solid,
        rows: scenario.domain.cells_y,
        cols: scenario.domain.cells_x,
        length_m: scenario.domain.length_m,
        width_m: scenario.domain.width_m,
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
            if drained {
                "final thickness (the deposit)"
            } else {
                "final thickness (the state at the end; no drainage)"
            },
            panels.len()
        ),
        panels,
        scale: ColourScale::Thickness {
            min_m: 0.0,
            max_m: max,
            grain_free_below_m: grain_m as f32,
        },
        range: (0.0, max),
        bar_label: "thickness h (m); grain-free light grey, obstacle grey".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        let mut t = Table::new(
            [
                "index",
                "jobID",
                "status",
                "/slope_deg",
                "/obstacles/0/width_m",
                "dead_zone_length_m",
                "theory_dead_zone_length_m",
            ]
            .map(String::from)
            .to_vec(),
        );
        for (k, (slope, w, l)) in [
            (34.0, 0.06, 0.1),
            (34.0, 0.08, 0.12),
            (35.0, 0.06, 0.08),
            (35.0, 0.08, 0.1),
        ]
        .into_iter()
        .enumerate()
        {
            t.push(vec![
                Cell::Integer(k as i64),
                Cell::Text(format!("j{k}")),
                Cell::Text("successful".into()),
                Cell::Number(slope),
                Cell::Number(w),
                Cell::Number(l),
                Cell::Number(l * 1.1),
            ]);
        }
        t
    }

    #[test]
    fn collapse_groups_by_the_first_parameter() {
        let c = dead_zone_collapse(&table()).unwrap();
        assert_eq!(c.series.len(), 2);
        assert_eq!(c.series[0].label, "/slope_deg = 34");
        assert_eq!(
            c.series[0].points,
            vec![(0.11000000000000001, 0.1), (0.132, 0.12)]
        );
    }

    #[test]
    fn metric_against_a_parameter_one_line_per_other_value() {
        let c =
            metric_vs_parameter(&table(), "dead_zone_length_m", "/obstacles/0/width_m").unwrap();
        assert_eq!(c.series.len(), 2);
        assert_eq!(c.series[1].points, vec![(0.06, 0.08), (0.08, 0.1)]);
        assert!(metric_vs_parameter(&table(), "nope", "/slope_deg").is_err());
    }
}
