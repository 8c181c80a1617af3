//! `chuteflow study` on the real binary: a tiny three-member study (two identical members)
//! writes the results table, every plot in both formats and each member's outputs; the
//! identical member is solved once; an invalid study names its pointer and writes nothing.

use crate::common;

use std::process::Command;

use common::small_scenario;
use serde_json::{Value, json};

fn chuteflow() -> Command {
    Command::new(env!("CARGO_BIN_EXE_chuteflow"))
}

#[test]
fn study_writes_table_plots_and_members() {
    let dir = tempfile::tempdir().unwrap();
    let mut steeper = small_scenario();
    steeper["slope_deg"] = json!(34.0);
    let study = json!({"name": "tiny", "members": [small_scenario(), steeper, small_scenario()]});
    let file = dir.path().join("study.json");
    std::fs::write(&file, study.to_string()).unwrap();
    let out = dir.path().join("out");
    let status = chuteflow()
        .args([
            "study",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "1",
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let table: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let col = |name: &str| {
        table["columns"]
            .as_array()
            .unwrap()
            .iter()
            .position(|c| c == name)
            .unwrap()
    };
    assert_eq!(rows[2][col("reused")], true);
    assert_eq!(rows[0][col("reused")], false);
    // The reused member carries the same numbers as the one it repeats.
    assert_eq!(
        rows[0][col("max_thickness_m")],
        rows[2][col("max_thickness_m")]
    );
    assert_ne!(rows[0][col("froude")], Value::Null);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    for name in ["dead-zone-collapse", "vacuum", "vacuum-froude", "deposits"] {
        for ext in ["svg", "png"] {
            let len = std::fs::metadata(out.join("plots").join(format!("{name}.{ext}")))
                .unwrap()
                .len();
            assert!(len > 1000, "{name}.{ext}: {len} bytes");
        }
    }
    for k in 0..3 {
        assert!(out.join(format!("members/{k:04}/result.json")).exists());
    }
    assert!(out.join("members/0000/deposit_h.npy").exists());
}

#[test]
fn invalid_study_names_the_pointer() {
    let dir = tempfile::tempdir().unwrap();
    let study = json!({"base": small_scenario(), "vary": [{"pointer": "/slope_deg", "values": [34.0, "steep"]}]});
    let file = dir.path().join("study.json");
    std::fs::write(&file, study.to_string()).unwrap();
    let out = dir.path().join("out");
    let output = chuteflow()
        .args([
            "study",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("/vary/0/values/1"), "{stderr}");
    assert!(!out.exists());
}
