//! The one-parameter search mode of studies on the real server: the obstacle width where the
//! theory's vacuum length (8.8), x_v = μ w² / (4 η0² h0), reaches a threshold is found by
//! bisection to within the tolerance of the closed-form crossing, one member job per
//! evaluation; ends that decide the search early; bad searches named by `/search/...`
//! pointers.

use crate::common;

use std::time::Duration;

use chuteflow::scenario::parse_scenario;
use chuteflow::theory;
use common::{config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

const LONG: Duration = Duration::from_secs(180);
const WIDTH: &str = "/obstacles/0/width_m";

/// The theory's vacuum length of the small scenario with obstacle width `w` (m).
fn theory_vacuum_length(w: f64) -> f64 {
    let mut s = small_scenario();
    s["obstacles"][0]["width_m"] = json!(w);
    let scenario = parse_scenario(&s).expect("valid scenario");
    theory::predict(&scenario.theory_input())
        .vacuum_length_m
        .expect("a vacuum length")
}

fn search_study(target: Value, tolerance: f64) -> Value {
    json!({
        "name": "width for a vacuum",
        "base": small_scenario(),
        "search": {"pointer": WIDTH, "range": [0.04, 0.12], "target": target, "tolerance": tolerance},
    })
}

#[tokio::test]
async fn search_finds_the_width_where_the_theory_vacuum_length_reaches_a_threshold() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // x_v ∝ w²: the threshold reached exactly at w* = 0.0937 m.
    let exact = 0.0937;
    let threshold = theory_vacuum_length(0.08) * (exact / 0.08f64).powi(2);
    let tolerance = 0.005;
    let target = json!({"metric": "theory_vacuum_length_m", "at_least": threshold});
    let (code, created) = app
        .post_json("/studies", &search_study(target.clone(), tolerance))
        .await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap().to_string();
    assert_eq!(created["parameters"], json!([WIDTH]));
    // The first members are the ends of the range.
    let values: Vec<&Value> = created["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| &m["values"][WIDTH])
        .collect();
    assert_eq!(values, [&json!(0.04), &json!(0.12)]);
    assert_eq!(created["search"]["done"], false);
    assert_eq!(created["search"]["target"], target);

    let done = app.wait_search(&id, LONG).await;
    assert_eq!(done["status"], "successful", "{done}");
    let search = &done["search"];
    assert_eq!(search["found"], true, "{done}");
    assert_eq!(search["pointer"], WIDTH);
    // (0.12 − 0.04) / 0.005 = 16 = 2⁴: the two ends and four midpoints.
    assert_eq!(search["evaluations"], 6, "{done}");
    assert_eq!(done["members"].as_array().unwrap().len(), 6);
    let answer = search["answer"].as_f64().unwrap();
    let [a, b] = [0, 1].map(|k| search["bracket"][k].as_f64().unwrap());
    assert!(a < exact && exact <= b, "bracket [{a}, {b}] around {exact}");
    assert!(b - a <= tolerance * (1.0 + 1e-9), "bracket [{a}, {b}]");
    assert_eq!(answer, b);
    println!("threshold {threshold} m: answer {answer} m, bracket [{a}, {b}], exact {exact}");
    assert!(
        (answer - exact).abs() <= tolerance,
        "answer {answer} vs {exact}"
    );
    assert!(
        (answer - 0.095).abs() < 1e-12,
        "midpoints 0.08, 0.1, 0.09, 0.095: {answer}"
    );
    // The members' table column agrees: the answer meets the target, the bracket's low end not.
    let (_, table) = app.get_json(&format!("/studies/{id}/results")).await;
    let col = |name: &str| {
        table["columns"]
            .as_array()
            .unwrap()
            .iter()
            .position(|c| c == name)
            .unwrap()
    };
    for row in table["rows"].as_array().unwrap() {
        let (w, xv) = (
            row[col(WIDTH)].as_f64().unwrap(),
            row[col("theory_vacuum_length_m")].as_f64().unwrap(),
        );
        assert_eq!(
            xv >= threshold,
            w >= answer,
            "width {w}: x_v {xv} vs {threshold}"
        );
    }
    // Every member, the midpoints queued by the search driver too, is labelled after the
    // study and its width in the job list.
    let (_, list) = app.get_json("/jobs?limit=20").await;
    let labels = crate::studies::member_labels(&list, &id);
    let widths = ["0.04", "0.12", "0.08", "0.1", "0.09", "0.095"];
    let want: Vec<(i64, String)> = (0..6)
        .map(|k| {
            (
                k,
                format!("width for a vacuum #{k}: width {} m", widths[k as usize]),
            )
        })
        .collect();
    assert_eq!(labels, want);

    // Ends that decide: both reuse the first study's results (identical scenarios).
    for (at_least, found, answer, bracket) in [
        (threshold * 0.01, true, json!(0.04), json!([null, 0.04])),
        (threshold * 100.0, false, Value::Null, json!([0.12, null])),
    ] {
        let target = json!({"metric": "theory_vacuum_length_m", "at_least": at_least});
        let (code, created) = app
            .post_json("/studies", &search_study(target, tolerance))
            .await;
        assert_eq!(code, 201, "{created}");
        let done = app
            .wait_search(created["studyID"].as_str().unwrap(), LONG)
            .await;
        assert_eq!(done["status"], "successful", "{done}");
        assert_eq!(done["search"]["found"], found, "{done}");
        assert_eq!(done["search"]["answer"], answer, "{done}");
        assert_eq!(done["search"]["bracket"], bracket, "{done}");
        assert_eq!(done["search"]["evaluations"], 2, "{done}");
    }
    app.stop().await;
}

#[tokio::test]
async fn bad_searches_are_named_by_pointers_into_the_search() {
    let (_dir, db) = temp_db();
    let mut c = config(&db);
    c.max_study_members = 10;
    let app = spawn(c).await;
    let target = json!({"metric": "theory_vacuum_length_m", "at_least": 0.1});
    let with = |pointer: &str, value: Value| {
        let mut s = search_study(target.clone(), 0.005);
        *s.pointer_mut(pointer).expect("a member of the study") = value;
        s
    };
    let mut with_vary = search_study(target.clone(), 0.005);
    with_vary["vary"] = json!([{"pointer": "/slope_deg", "values": [34.0]}]);
    let mut both = search_study(target.clone(), 0.005);
    both["search"]["target"]["at_most"] = json!(0.2);
    let mut steep = search_study(target.clone(), 10.0);
    steep["search"]["pointer"] = json!("/slope_deg");
    steep["search"]["range"] = json!([34.0, 89.0]);
    for (body, pointer) in [
        (
            with("/search/pointer", json!("/obstacles/0/widht_m")),
            "/search/pointer",
        ),
        (with("/search/pointer", json!("/name")), "/search/pointer"),
        (with("/search/range", json!([0.12, 0.04])), "/search/range"),
        (steep, "/search/range/1"),
        (
            with("/search/target/metric", json!("vacuum")),
            "/search/target/metric",
        ),
        (both, "/search/target"),
        (with("/search/tolerance", json!(0)), "/search/tolerance"),
        // 2 + ⌈log₂(0.08 / 0.0001)⌉ = 12 evaluations > 10 members.
        (
            with("/search/tolerance", json!(0.0001)),
            "/search/tolerance",
        ),
        (with_vary, "/search"),
    ] {
        let (code, resp) = app.post_json("/studies", &body).await;
        assert_eq!(code, 422, "{resp}");
        let found: Vec<&str> = resp["errors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["pointer"].as_str().unwrap())
            .collect();
        assert_eq!(found, [pointer], "{resp}");
    }
    let (_, list) = app.get_json("/studies").await;
    assert_eq!(list["studies"], json!([]));
    app.stop().await;
}
