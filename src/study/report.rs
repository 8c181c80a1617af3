//! What a study reports: its status from its members', and the results table (one row per
//! member: the varied values, the status, the steady and deposit metrics beside the paper's
//! predictions (7.16), (7.23), (8.8) and the ratios, the wall time).

use serde::Serialize;
use serde_json::Value;

use crate::encodings::csv::{Cell, Table};

/// OGC-like status of a study, from its members'.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StudyStatus {
    Accepted,
    Running,
    Successful,
    Failed,
    Dismissed,
}

/// Members per status.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub accepted: usize,
    pub running: usize,
    pub successful: usize,
    pub failed: usize,
    pub dismissed: usize,
}

impl Counts {
    /// Counts members by their status names.
    pub fn of<'a>(statuses: impl IntoIterator<Item = &'a str>) -> Counts {
        let mut c = Counts::default();
        for s in statuses {
            match s {
                "accepted" => c.accepted += 1,
                "running" => c.running += 1,
                "successful" => c.successful += 1,
                "failed" => c.failed += 1,
                _ => c.dismissed += 1,
            }
        }
        c
    }

    pub fn total(&self) -> usize {
        self.accepted + self.running + self.successful + self.failed + self.dismissed
    }

    /// `accepted` while nothing started, `running` until every member finished, then
    /// `successful` when all succeeded, else `failed`; `dismissed` when the study was.
    pub fn status(&self, dismissed: bool) -> StudyStatus {
        if dismissed {
            StudyStatus::Dismissed
        } else if self.accepted == self.total() {
            StudyStatus::Accepted
        } else if self.accepted + self.running > 0 {
            StudyStatus::Running
        } else if self.successful == self.total() {
            StudyStatus::Successful
        } else {
            StudyStatus::Failed
        }
    }
}

impl Counts {
    /// The status of a search study: `running` until the search is `done` (even between
    /// members), then `failed` when a member failed or was dismissed, else `successful`
    /// (whether or not a value was found).
    pub fn search_status(&self, dismissed: bool, done: bool) -> StudyStatus {
        if dismissed {
            StudyStatus::Dismissed
        } else if !done {
            if self.accepted == self.total() {
                StudyStatus::Accepted
            } else {
                StudyStatus::Running
            }
        } else if self.failed + self.dismissed > 0 {
            StudyStatus::Failed
        } else {
            StudyStatus::Successful
        }
    }
}

/// One metric column: its name and where it sits in a stored job result.
struct Metric {
    column: &'static str,
    path: &'static [&'static str],
}

const fn m(column: &'static str, path: &'static [&'static str]) -> Metric {
    Metric { column, path }
}

/// The metric columns, in table order. Ratios follow their pair (simulated / theory).
const METRICS: [Metric; 21] = [
    m("froude", &["inflow", "froude"]),
    m("inflow_thickness_m", &["inflow", "thickness_m"]),
    m("dead_zone_length_m", &["steady", "dead_zone_length_m"]),
    m(
        "theory_dead_zone_length_m",
        &["theory", "dead_zone_length_m"],
    ),
    // (7.23) in cells: which members resolve their dead zone (README, "Is the grid fine
    // enough?").
    m("dead_zone_cells", &["resolution", "dead_zone_cells"]),
    m("vacuum_length_m", &["steady", "vacuum_length_m"]),
    m("theory_vacuum_length_m", &["theory", "vacuum_length_m"]),
    m(
        "stagnation_thickness_m",
        &["steady", "stagnation_thickness_m"],
    ),
    m(
        "theory_stagnation_thickness_m",
        &["theory", "stagnation_thickness_m"],
    ),
    m("corner_thickness_m", &["steady", "corner_thickness_m"]),
    m("max_thickness_m", &["steady", "max_thickness_m"]),
    // The first obstacle's loads (the top-level diagnostics are the first obstacle's too).
    m("force_x_n", &["loads", "0", "force_x_n"]),
    m("peak_force_x_n", &["loads", "0", "peak_force_x_n"]),
    m("max_run_up_m", &["loads", "0", "max_run_up_m"]),
    m("deposit_pile_length_m", &["deposit", "pile_length_m"]),
    m("deposit_vacuum_length_m", &["deposit", "vacuum_length_m"]),
    m(
        "deposit_far_field_thickness_m",
        &["deposit", "far_field_thickness_m"],
    ),
    m("h_stop_m", &["theory", "h_stop_m"]),
    m(
        "theory_drained_deposit_thickness_m",
        &["theory", "drained_deposit_thickness_m"],
    ),
    m(
        "mass_balance_relative_error",
        &["mass_balance", "relative_error"],
    ),
    m("wall_time_s", &["run", "wall_time_s"]),
];

/// (ratio column, numerator column, denominator column).
const RATIOS: [(&str, &str, &str); 5] = [
    (
        "dead_zone_ratio",
        "dead_zone_length_m",
        "theory_dead_zone_length_m",
    ),
    ("vacuum_ratio", "vacuum_length_m", "theory_vacuum_length_m"),
    (
        "stagnation_ratio",
        "stagnation_thickness_m",
        "theory_stagnation_thickness_m",
    ),
    (
        "deposit_far_field_ratio",
        "deposit_far_field_thickness_m",
        "h_stop_m",
    ),
    (
        "deposit_drained_ratio",
        "deposit_far_field_thickness_m",
        "theory_drained_deposit_thickness_m",
    ),
];

/// The grid convergence index columns, present when a member ran with
/// `numerics.convergence_levels` 2 or 3: each the `gci_fine` of a quantity of the `convergence`
/// group (the first obstacle's loads, like the load columns). A relative uncertainty as a
/// fraction (0.05 = 5 %), like `mass_balance_relative_error`: the table's one rule for
/// relative numbers.
const GCI_COLUMNS: [Metric; 7] = [
    m(
        "gci_dead_zone_length",
        &["convergence", "metrics", "dead_zone_length_m", "gci_fine"],
    ),
    m(
        "gci_vacuum_length",
        &["convergence", "metrics", "vacuum_length_m", "gci_fine"],
    ),
    m(
        "gci_stagnation_thickness",
        &[
            "convergence",
            "metrics",
            "stagnation_thickness_m",
            "gci_fine",
        ],
    ),
    m(
        "gci_deposit_far_field_thickness",
        &[
            "convergence",
            "metrics",
            "far_field_thickness_m",
            "gci_fine",
        ],
    ),
    m(
        "gci_force_x",
        &["convergence", "obstacles", "0", "force_x_n", "gci_fine"],
    ),
    m(
        "gci_peak_force",
        &[
            "convergence",
            "obstacles",
            "0",
            "peak_force_x_n",
            "gci_fine",
        ],
    ),
    m(
        "gci_run_up",
        &["convergence", "obstacles", "0", "max_run_up_m", "gci_fine"],
    ),
];

/// The GCI column names, in table order.
pub fn gci_columns() -> impl Iterator<Item = &'static str> {
    GCI_COLUMNS.iter().map(|m| m.column)
}

/// The metric and ratio column names.
pub fn metric_columns() -> impl Iterator<Item = &'static str> {
    METRICS
        .iter()
        .map(|m| m.column)
        .chain(RATIOS.iter().map(|r| r.0))
}

/// The value of the metric column `column` for a member with the stored result `result`.
pub fn metric(result: &Value, column: &str) -> Option<f64> {
    let at = |name: &str| {
        METRICS
            .iter()
            .find(|m| m.column == name)
            .and_then(|m| number_at(result, m.path))
    };
    match RATIOS.iter().find(|r| r.0 == column) {
        Some((_, num, den)) => match (at(num), at(den)) {
            (Some(a), Some(b)) if b != 0.0 => Some(a / b),
            _ => None,
        },
        None => at(column),
    }
}

/// The metric a search compares with its target: [`metric`], but a vacuum that does not
/// close inside the domain (`vacuum_closed: false`) is longer than the domain, +∞, which
/// meets any `at_least` and no `at_most` target.
pub fn search_metric(result: &Value, column: &str) -> Option<f64> {
    let open = |group: &str| result[group]["vacuum_closed"] == Value::Bool(false);
    match column {
        "vacuum_length_m" | "vacuum_ratio" if open("steady") => Some(f64::INFINITY),
        "deposit_vacuum_length_m" if open("deposit") => Some(f64::INFINITY),
        _ => metric(result, column),
    }
}

/// Whether the metric column is measured on the grid alone (no theory, no scenario input in
/// it): then two members whose obstacles cover the same cells have the same value.
pub fn measured_on_the_grid(column: &str) -> bool {
    !(column.starts_with("theory_")
        || column.ends_with("_ratio")
        || [
            "froude",
            "inflow_thickness_m",
            "dead_zone_cells",
            "h_stop_m",
            "wall_time_s",
        ]
        .contains(&column))
}

/// A member as the table needs it.
pub struct MemberResult<'a> {
    pub index: usize,
    pub job_id: &'a str,
    pub status: &'a str,
    /// pointer → value.
    pub values: &'a Value,
    /// The stored result JSON of a successful member.
    pub result: Option<&'a Value>,
    pub reused: bool,
}

/// The results table of a study with `parameters` varied: a row per member, in order; the
/// [`GCI_COLUMNS`] when some member has a `convergence` group (empty in the others' rows).
pub fn results_table(parameters: &[String], members: &[MemberResult]) -> Table {
    let with_levels = members
        .iter()
        .any(|m| m.result.is_some_and(|r| r["convergence"].is_object()));
    let gci = if with_levels { &GCI_COLUMNS[..] } else { &[] };
    let mut columns: Vec<String> = ["index", "jobID", "status"].map(String::from).to_vec();
    columns.extend(parameters.iter().cloned());
    columns.extend(metric_columns().map(String::from));
    columns.extend(gci.iter().map(|m| m.column.to_string()));
    columns.push("warnings".into());
    columns.push("reused".into());
    let mut table = Table::new(columns);
    for member in members {
        let mut row = vec![
            Cell::Integer(member.index as i64),
            Cell::Text(member.job_id.into()),
            Cell::Text(member.status.into()),
        ];
        row.extend(parameters.iter().map(|p| value_cell(member.values.get(p))));
        let metrics: Vec<Option<f64>> = METRICS
            .iter()
            .map(|m| member.result.and_then(|r| number_at(r, m.path)))
            .collect();
        let by_name = |name: &str| {
            METRICS
                .iter()
                .position(|m| m.column == name)
                .and_then(|k| metrics[k])
        };
        let ratios: Vec<Option<f64>> = RATIOS
            .iter()
            .map(|(_, num, den)| match (by_name(num), by_name(den)) {
                (Some(a), Some(b)) if b != 0.0 => Some(a / b),
                _ => None,
            })
            .collect();
        let gcis = gci
            .iter()
            .map(|m| member.result.and_then(|r| number_at(r, m.path)));
        row.extend(
            metrics
                .into_iter()
                .chain(ratios)
                .chain(gcis)
                .map(Cell::from),
        );
        row.push(warning_codes(member.result));
        row.push(Cell::Text(member.reused.to_string()));
        table.push(row);
    }
    table
}

/// The `warnings` cell: the codes of a result's warnings, space-separated (empty: none).
fn warning_codes(result: Option<&Value>) -> Cell {
    let codes: Vec<&str> = result
        .and_then(|r| r["warnings"].as_array())
        .into_iter()
        .flatten()
        .filter_map(|w| w["code"].as_str())
        .collect();
    if codes.is_empty() {
        Cell::Empty
    } else {
        Cell::Text(codes.join(" "))
    }
}

/// The number at `path` in a result document; array elements are named by their index.
fn number_at(doc: &Value, path: &[&str]) -> Option<f64> {
    path.iter()
        .try_fold(doc, |v, k| match v {
            Value::Array(items) => items.get(k.parse::<usize>().ok()?),
            _ => v.get(k),
        })?
        .as_f64()
}

fn value_cell(v: Option<&Value>) -> Cell {
    match v {
        None | Some(Value::Null) => Cell::Empty,
        Some(Value::Number(n)) => n.as_f64().map_or(Cell::Empty, Cell::Number),
        Some(Value::String(s)) => Cell::Text(s.clone()),
        Some(other) => Cell::Text(other.to_string()),
    }
}

/// A table as JSON: `{"columns": [...], "rows": [[...], ...]}` with numbers, strings and nulls.
pub fn table_json(table: &Table) -> Value {
    let cell = |c: &Cell| match c {
        Cell::Empty => Value::Null,
        Cell::Integer(i) => Value::from(*i),
        Cell::Number(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        Cell::Text(s) if s == "true" || s == "false" => Value::Bool(s == "true"),
        Cell::Text(s) => Value::String(s.clone()),
    };
    serde_json::json!({
        "columns": table.columns,
        "rows": table.rows.iter().map(|r| r.iter().map(cell).collect::<Vec<_>>()).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests;
