//! A search that understands the grid and open vacuums (issue 30): the widest member's
//! vacuum does not close inside the domain, which meets an `at_least` target; midpoints
//! whose block covers a member's cells are not solved; the search ends within one cell.

use crate::common;

use std::time::Duration;

use common::{config, spawn, temp_db};
use serde_json::json;

const LONG: Duration = Duration::from_secs(240);

/// Cell centres across the slope a block of width `w` covers on 12.5 mm cells centred at 0.
fn covered(w: f64) -> i64 {
    ((0.5 * w / 0.0125 + 0.5).ceil() as i64 - 1) * 2
}

#[tokio::test]
async fn a_search_whose_widest_member_has_an_open_vacuum() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let base = json!({
        "domain": {"length_m": 0.6, "width_m": 0.4, "cells_x": 48, "cells_y": 32},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 3.0, "drain_start_s": null, "snapshot_interval_s": 0.5}
    });
    let study = json!({
        "name": "width for a 0.15 m vacuum",
        "base": base,
        "search": {"pointer": "/obstacles/0/width_m", "range": [0.04, 0.14],
                   "target": {"metric": "vacuum_length_m", "at_least": 0.15}, "tolerance": 0.001},
    });
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap();
    let start = std::time::Instant::now();
    let done = loop {
        let (_, s) = app.get_json(&format!("/studies/{id}")).await;
        if s["search"]["done"] == true {
            break s;
        }
        assert!(start.elapsed() < LONG, "{s}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    };
    println!("{}", serde_json::to_string_pretty(&done["search"]).unwrap());
    let search = &done["search"];
    assert_eq!(done["status"], "successful", "{done}");
    assert_eq!(search["found"], true, "{search}");
    assert_eq!(
        done["warnings"][0]["code"],
        "search_tolerance_finer_than_cell"
    );
    // The widest member's vacuum is open: no length, and still it meets the target.
    let widest = &done["members"][1];
    assert_eq!(widest["values"]["/obstacles/0/width_m"], 0.14);
    let (_, result) = app
        .get_json(&format!(
            "/jobs/{}/results/result",
            widest["jobID"].as_str().unwrap()
        ))
        .await;
    assert_eq!(
        result["steady"]["vacuum_closed"], false,
        "{}",
        result["steady"]
    );
    assert!(result["steady"]["vacuum_length_m"].is_null());
    // No two solved members cover the same cells; the snapped values do not become members.
    let widths: Vec<f64> = done["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["values"]["/obstacles/0/width_m"].as_f64().unwrap())
        .collect();
    let mut classes: Vec<i64> = widths.iter().map(|w| covered(*w)).collect();
    classes.sort();
    classes.dedup();
    assert_eq!(classes.len(), widths.len(), "widths {widths:?}");
    assert!(
        !search["snapped"].as_array().unwrap().is_empty(),
        "{search}"
    );
    assert_eq!(
        search["evaluations"].as_u64().unwrap() as usize,
        widths.len()
    );
    // The bracket ends a cell step apart: the answer's cells differ from the low end's.
    let [a, b] = [0, 1].map(|k| search["bracket"][k].as_f64().unwrap());
    assert!(b - a <= 0.001 * (1.0 + 1e-9), "[{a}, {b}]");
    assert_ne!(covered(a), covered(b));
    let message = search["message"].as_str().unwrap();
    assert!(message.contains("one cell"), "{message}");
    app.stop().await;
}
