//! Warnings (issue 30) on the real server: each code raised by a scenario made to trigger it,
//! none on the paper's supercritical case at its 1.67 mm grid; `?strict=` refusing them; the
//! job's statusInfo, its result and the study table carrying them.

use crate::common;

use std::time::Duration;

use common::{Api, config, spawn, temp_db};
use serde_json::{Value, json};

const LONG: Duration = Duration::from_secs(120);

/// README's first job: 12.5 mm cells, the paper's block, 1.5 s.
fn first_job() -> Value {
    json!({
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 1.5, "drain_start_s": null, "snapshot_interval_s": 0.25}
    })
}

fn codes(warnings: &Value) -> Vec<String> {
    warnings
        .as_array()
        .unwrap_or_else(|| panic!("a warnings list: {warnings}"))
        .iter()
        .map(|w| w["code"].as_str().unwrap().to_string())
        .collect()
}

async fn dry_run(api: &Api, scenario: &Value) -> Value {
    let (code, body) = api
        .post_json("/scenarios/validate", &json!({"inputs": scenario}))
        .await;
    assert_eq!(code, 200, "{body}");
    body
}

#[tokio::test]
async fn each_scenario_code_is_raised_by_a_scenario_made_to_trigger_it() {
    let (_dir, db) = temp_db();
    let mut c = config(&db);
    c.max_cells = 500_000;
    let app = spawn(c).await;

    // The paper's supercritical case (every default) at 1.67 mm: no warning.
    let paper = dry_run(&app, &json!({})).await;
    assert_eq!(paper["warnings"], json!([]), "{}", paper["warnings"]);
    assert_eq!(paper["peaks"]["from_s"], 0.0);

    let coarse = dry_run(&app, &first_job()).await;
    let w = &coarse["warnings"];
    assert_eq!(
        codes(w),
        ["under_resolved_dead_zone", "under_resolved_vacuum"]
    );
    assert_eq!(w[0]["pointer"], "/domain");
    let cells = w[0]["values"]["dead_zone_cells"].as_f64().unwrap();
    // 5.64 base cells of 12.5 mm: 11.28 of the patch's 6.25 mm cells, where it is read.
    assert!((cells - 11.28).abs() < 0.05, "{cells}");
    assert_eq!(w[0]["values"]["cells_for_5_percent"], 42.0);

    let mut thin = json!({});
    // 1.5 mm: 4.3 grains of 0.35 mm (the flow rule allows 1.2 mm at 35°).
    thin["inflow"] = json!({"thickness_m": 0.0015});
    let w = dry_run(&app, &thin).await["warnings"].clone();
    assert!(codes(&w).contains(&"thin_inflow".into()), "{w}");

    let mut wide = json!({});
    wide["obstacles"] = json!([{"type": "rectangle", "front_x_m": 0.7, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.2}]);
    let w = dry_run(&app, &wide).await["warnings"].clone();
    assert_eq!(codes(&w), ["open_vacuum"], "{w}");
    assert!(w[0]["values"]["closes_at_x_m"].as_f64().unwrap() > 2.0);

    let mut post = json!({});
    // A 1 mm plate on 1.67 mm cells: it covers one column of cell centres.
    post["obstacles"] = json!([{"type": "rectangle", "front_x_m": 0.7, "center_y_m": 0.0, "length_m": 0.001, "width_m": 0.08}]);
    let w = dry_run(&app, &post).await["warnings"].clone();
    assert_eq!(codes(&w), ["obstacle_finer_than_cell"], "{w}");
    assert_eq!(w[0]["pointer"], "/obstacles/0/length_m");

    // A search finer than the cell the width acts along (12.5 mm).
    let study = json!({
        "name": "fine search",
        "base": first_job(),
        "search": {"pointer": "/obstacles/0/width_m", "range": [0.04, 0.12],
                   "target": {"metric": "vacuum_length_m", "at_least": 0.1}, "tolerance": 0.001},
    });
    let (code, body) = app.post_json("/studies/validate", &study).await;
    assert_eq!(code, 200, "{body}");
    assert_eq!(
        codes(&body["warnings"]),
        ["search_tolerance_finer_than_cell"]
    );
    assert_eq!(body["warnings"][0]["pointer"], "/search/tolerance");
    app.stop().await;
}

#[tokio::test]
async fn strict_refuses_chosen_warnings() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let body = json!({"inputs": first_job()});
    let (code, problem) = app
        .post_json("/processes/obstacle-flow/execution?strict=true", &body)
        .await;
    assert_eq!(code, 422, "{problem}");
    assert_eq!(problem["type"], "urn:chuteflow:problem:strict-warnings");
    assert_eq!(problem["errors"][0]["pointer"], "/inputs/domain");
    let reason = problem["errors"][0]["reason"].as_str().unwrap();
    assert!(reason.starts_with("under_resolved_dead_zone"), "{reason}");
    let (code, _) = app
        .post_json("/scenarios/validate?strict=under_resolved_vacuum", &body)
        .await;
    assert_eq!(code, 422);
    let (code, problem) = app
        .post_json("/scenarios/validate?strict=nonsense", &body)
        .await;
    assert_eq!(code, 400, "{problem}");
    // Not among the chosen codes: the job is created, its statusInfo names its warnings.
    let (code, info) = app
        .post_json(
            "/processes/obstacle-flow/execution?strict=thin_inflow,high_gci",
            &body,
        )
        .await;
    assert_eq!(code, 201, "{info}");
    assert_eq!(
        codes(&info["warnings"]),
        ["under_resolved_dead_zone", "under_resolved_vacuum"]
    );
    app.stop().await;
}

/// The run-time codes: a run that ends before the flow reaches the block (`not_steady`), a
/// two-grid convergence study on coarse cells (`high_gci`), a vacuum that did not close
/// (`open_vacuum`, measured); the codes reach the result, the statusInfo and the table.
#[tokio::test]
async fn run_codes_reach_the_result_the_status_and_the_table() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let mut early = first_job();
    early["schedule"]["end_time_s"] = json!(0.3);
    early["schedule"]["snapshot_interval_s"] = json!(0.1);
    let mut gci = first_job();
    gci["domain"]["cells_x"] = json!(64);
    gci["domain"]["cells_y"] = json!(32);
    gci["initial"] = json!({"type": "uniform_flow"});
    gci["numerics"] = json!({"convergence_levels": 2});
    let mut open = first_job();
    open["domain"]["width_m"] = json!(0.4);
    open["domain"]["cells_y"] = json!(32);
    open["obstacles"][0]["width_m"] = json!(0.14);
    open["schedule"]["end_time_s"] = json!(3.0);
    let study = json!({"name": "weak runs", "members": [early, gci, open]});
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap();
    let start = std::time::Instant::now();
    let done = loop {
        let (_, s) = app.get_json(&format!("/studies/{id}")).await;
        if s["status"] == "successful" || s["status"] == "failed" {
            break s;
        }
        assert!(start.elapsed() < LONG, "{s}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    };
    assert_eq!(done["status"], "successful", "{done}");
    let mut per_member = Vec::new();
    for m in done["members"].as_array().unwrap() {
        let job = m["jobID"].as_str().unwrap();
        let (_, result) = app.get_json(&format!("/jobs/{job}/results/result")).await;
        let (_, info) = app.get_json(&format!("/jobs/{job}")).await;
        assert_eq!(
            info["warnings"], result["warnings"],
            "statusInfo and result agree"
        );
        per_member.push(codes(&result["warnings"]));
    }
    println!("{per_member:?}");
    assert!(
        per_member[0].contains(&"not_steady".into()),
        "{per_member:?}"
    );
    assert!(per_member[1].contains(&"high_gci".into()), "{per_member:?}");
    assert!(
        per_member[2].contains(&"open_vacuum".into()),
        "{per_member:?}"
    );
    let (_, table) = app.get_json(&format!("/studies/{id}/results")).await;
    let col = table["columns"]
        .as_array()
        .unwrap()
        .iter()
        .position(|c| c == "warnings")
        .unwrap();
    for (row, codes) in table["rows"].as_array().unwrap().iter().zip(&per_member) {
        assert_eq!(row[col].as_str().unwrap(), codes.join(" "));
    }
    // The member with levels brings the GCI columns: its gci_fine values, empty elsewhere.
    let gci_columns = [
        (
            "gci_dead_zone_length",
            "/convergence/metrics/dead_zone_length_m/gci_fine",
        ),
        (
            "gci_vacuum_length",
            "/convergence/metrics/vacuum_length_m/gci_fine",
        ),
        (
            "gci_stagnation_thickness",
            "/convergence/metrics/stagnation_thickness_m/gci_fine",
        ),
        (
            "gci_deposit_far_field_thickness",
            "/convergence/metrics/far_field_thickness_m/gci_fine",
        ),
        ("gci_force_x", "/convergence/obstacles/0/force_x_n/gci_fine"),
        (
            "gci_peak_force",
            "/convergence/obstacles/0/peak_force_x_n/gci_fine",
        ),
        (
            "gci_run_up",
            "/convergence/obstacles/0/max_run_up_m/gci_fine",
        ),
    ];
    let columns = table["columns"].as_array().unwrap();
    let rows = table["rows"].as_array().unwrap();
    let (_, with_levels) = app
        .get_json(&format!(
            "/jobs/{}/results/result",
            done["members"][1]["jobID"].as_str().unwrap()
        ))
        .await;
    for (name, pointer) in gci_columns {
        let k = columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no {name}"));
        let expected = with_levels
            .pointer(pointer)
            .unwrap_or_else(|| panic!("{pointer}"));
        assert_eq!(&rows[1][k], expected, "{name}");
        assert_eq!(
            (&rows[0][k], &rows[2][k]),
            (&Value::Null, &Value::Null),
            "{name}"
        );
    }
    assert!(rows[1][columns.iter().position(|c| c == "gci_force_x").unwrap()].is_number());
    let csv = app
        .get(&format!("/studies/{id}/results?f=csv"))
        .await
        .text()
        .await
        .unwrap();
    assert!(csv.lines().next().unwrap().contains("gci_run_up"), "{csv}");
    app.stop().await;
}
