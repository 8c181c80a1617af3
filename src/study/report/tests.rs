//! The study's status from its members' and the results table's rows.

use super::*;
use serde_json::json;

#[test]
fn status_from_counts() {
    let c = |s: &[&str]| Counts::of(s.iter().copied());
    assert_eq!(
        c(&["accepted", "accepted"]).status(false),
        StudyStatus::Accepted
    );
    assert_eq!(
        c(&["successful", "accepted"]).status(false),
        StudyStatus::Running
    );
    assert_eq!(
        c(&["successful", "successful"]).status(false),
        StudyStatus::Successful
    );
    assert_eq!(
        c(&["successful", "failed"]).status(false),
        StudyStatus::Failed
    );
    assert_eq!(c(&["successful"]).status(true), StudyStatus::Dismissed);
}

#[test]
fn rows_carry_values_metrics_and_ratios() {
    let result = json!({
        "warnings": [{"code": "thin_inflow"}, {"code": "not_steady"}],
        "steady": {"dead_zone_length_m": 0.2, "vacuum_length_m": null},
        "theory": {"dead_zone_length_m": 0.25, "vacuum_length_m": 0.3},
    });
    let values = json!({"/slope_deg": 34.0});
    let t = results_table(
        &["/slope_deg".into()],
        &[MemberResult {
            index: 0,
            job_id: "j",
            status: "successful",
            values: &values,
            result: Some(&result),
            reused: false,
        }],
    );
    let col = |name: &str| t.columns.iter().position(|c| c == name).unwrap();
    let row = &t.rows[0];
    assert_eq!(row[col("/slope_deg")], Cell::Number(34.0));
    assert_eq!(row[col("dead_zone_length_m")], Cell::Number(0.2));
    assert_eq!(row[col("dead_zone_ratio")], Cell::Number(0.2 / 0.25));
    assert_eq!(row[col("vacuum_ratio")], Cell::Empty);
    assert_eq!(
        row[col("warnings")],
        Cell::Text("thin_inflow not_steady".into())
    );
    assert_eq!(row.len(), t.columns.len());
}

fn member<'a>(index: usize, values: &'a Value, result: &'a Value) -> MemberResult<'a> {
    MemberResult {
        index,
        job_id: "j",
        status: "successful",
        values,
        result: Some(result),
        reused: false,
    }
}

/// A member with levels brings the GCI columns (fractions, as stored); a member without
/// has empty cells there; a table whose members have no levels has no such columns.
#[test]
fn gci_columns_only_with_levels() {
    let gci = |g: f64| json!({"gci_fine": g});
    let with = json!({
        "steady": {"dead_zone_length_m": 0.2},
        "convergence": {
            "metrics": {"dead_zone_length_m": gci(0.04), "vacuum_length_m": {"gci_fine": null}},
            "obstacles": [{"index": 0, "force_x_n": gci(0.02), "peak_force_x_n": gci(0.125), "max_run_up_m": gci(0.5)}],
        },
    });
    let without = json!({"steady": {"dead_zone_length_m": 0.21}});
    let values = json!({});
    let t = results_table(
        &[],
        &[member(0, &values, &with), member(1, &values, &without)],
    );
    let col = |name: &str| t.columns.iter().position(|c| c == name).unwrap();
    let gci_names: Vec<&str> = gci_columns().collect();
    assert_eq!(
        gci_names,
        [
            "gci_dead_zone_length",
            "gci_vacuum_length",
            "gci_stagnation_thickness",
            "gci_deposit_far_field_thickness",
            "gci_force_x",
            "gci_peak_force",
            "gci_run_up"
        ]
    );
    assert_eq!(
        col("gci_dead_zone_length"),
        col("deposit_drained_ratio") + 1,
        "after the ratios"
    );
    let (row_with, row_without) = (&t.rows[0], &t.rows[1]);
    assert_eq!(row_with[col("gci_dead_zone_length")], Cell::Number(0.04));
    assert_eq!(row_with[col("gci_vacuum_length")], Cell::Empty);
    assert_eq!(row_with[col("gci_stagnation_thickness")], Cell::Empty);
    assert_eq!(row_with[col("gci_force_x")], Cell::Number(0.02));
    assert_eq!(row_with[col("gci_peak_force")], Cell::Number(0.125));
    assert_eq!(row_with[col("gci_run_up")], Cell::Number(0.5));
    for name in &gci_names {
        assert_eq!(row_without[col(name)], Cell::Empty, "{name}");
    }
    assert!(t.rows.iter().all(|r| r.len() == t.columns.len()));
    let t = results_table(&[], &[member(1, &values, &without)]);
    assert!(
        t.columns.iter().all(|c| !c.starts_with("gci_")),
        "{:?}",
        t.columns
    );
    assert_eq!(t.rows[0].len(), t.columns.len());
}
