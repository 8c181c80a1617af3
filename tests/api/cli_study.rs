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
            // A plot with nothing to show (this tiny domain's vacuums) is a message panel.
            assert!(len > 500, "{name}.{ext}: {len} bytes");
        }
    }
    same_numbers_in_xlsx_and_csv(&csv, &std::fs::read(out.join("results.xlsx")).unwrap());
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

/// The XLSX table has the CSV's cells: numbers as numbers, equal to the last bit; text as
/// text; empty cells empty; headers with names and units (the CSV's numbers are parsed
/// exactly, unlike serde_json's without `float_roundtrip`).
pub(crate) fn same_numbers_in_xlsx_and_csv(csv: &str, xlsx: &[u8]) {
    use calamine::{Data, Reader, Xlsx};
    let mut book = Xlsx::new(std::io::Cursor::new(xlsx)).unwrap();
    let sheet = book.worksheet_range("results").unwrap();
    let rows: Vec<Vec<Data>> = sheet.rows().map(|r| r.to_vec()).collect();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), lines.len());
    let header: Vec<&str> = lines[0].split(',').collect();
    let force = header.iter().position(|c| *c == "force_x_n").unwrap();
    assert_eq!(
        rows[0][force],
        Data::String("force on obstacle F_x (N)".into())
    );
    let mut numbers = 0;
    for (line, row) in lines[1..].iter().zip(&rows[1..]) {
        // No text cell of this table has a comma.
        for (k, text) in line.split(',').enumerate() {
            let cell = row.get(k).cloned().unwrap_or(Data::Empty);
            match (text.parse::<f64>(), &cell) {
                (Ok(x), Data::Float(y)) => {
                    assert_eq!(x.to_bits(), y.to_bits(), "{} {x} {y}", header[k]);
                    numbers += 1;
                }
                (Ok(_), other) => panic!("{}: {other:?} is not a number", header[k]),
                (Err(_), Data::Empty) if text.is_empty() => {}
                (Err(_), Data::Bool(b)) => assert_eq!(text, b.to_string()),
                (Err(_), Data::String(s)) => assert_eq!(text, s),
                (Err(_), other) => panic!("{}: {text:?} against {other:?}", header[k]),
            }
        }
    }
    assert!(
        numbers >= 15 * (lines.len() - 1),
        "{numbers} numbers compared"
    );
    assert!(book.worksheet_range("provenance").is_ok());
}
