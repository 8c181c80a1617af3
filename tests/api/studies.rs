//! Design studies on the real server (random loopback port, temporary SQLite file): a 2 × 2
//! grid runs to completion and its table carries the member jobs' own numbers; bad axes are
//! named by pointers into the study body; a resubmitted study reuses every result; DELETE
//! dismisses the members; a single job is not starved by a study queued before it; plots.

use crate::common;

use std::time::Duration;

use common::{Api, config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

const LONG: Duration = Duration::from_secs(120);

fn grid_study() -> Value {
    json!({
        "name": "slope x width",
        "base": small_scenario(),
        "vary": [
            {"pointer": "/slope_deg", "values": [34.0, 35.0]},
            {"pointer": "/obstacles/0/width_m", "values": [0.06, 0.08]},
        ],
    })
}

/// The labels of [`grid_study`]'s members, by index: the study's name and the values.
const LABELS: [&str; 4] = [
    "slope x width #0: slope 34°, width 0.06 m",
    "slope x width #1: slope 34°, width 0.08 m",
    "slope x width #2: slope 35°, width 0.06 m",
    "slope x width #3: slope 35°, width 0.08 m",
];

/// Polls the study until its status is `want`.
async fn wait_study(api: &Api, id: &str, want: &str) -> Value {
    let start = std::time::Instant::now();
    loop {
        let (code, body) = api.get_json(&format!("/studies/{id}")).await;
        assert_eq!(code, 200, "{body}");
        if body["status"] == want {
            return body;
        }
        assert!(start.elapsed() < LONG, "study did not reach {want}: {body}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

fn column(table: &Value, name: &str) -> usize {
    table["columns"]
        .as_array()
        .unwrap()
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[tokio::test]
async fn grid_study_runs_and_its_table_matches_the_member_jobs() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let (code, created) = app.post_json("/studies", &grid_study()).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap().to_string();
    assert_eq!(created["members"].as_array().unwrap().len(), 4);
    // Grid order: the first axis slowest.
    let values: Vec<Value> = created["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["values"].clone())
        .collect();
    assert_eq!(
        values[1],
        json!({"/slope_deg": 34.0, "/obstacles/0/width_m": 0.08})
    );
    assert_eq!(
        values[2],
        json!({"/slope_deg": 35.0, "/obstacles/0/width_m": 0.06})
    );

    let done = wait_study(&app, &id, "successful").await;
    assert_eq!(done["counts"]["successful"], 4);
    assert_eq!(done["progress"], 100);

    let (code, table) = app.get_json(&format!("/studies/{id}/results")).await;
    assert_eq!(code, 200, "{table}");
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    let (job_col, slope_col) = (column(&table, "jobID"), column(&table, "/slope_deg"));
    for (k, row) in rows.iter().enumerate() {
        let job = row[job_col].as_str().unwrap();
        // The member is an ordinary job that knows its study.
        let (_, status) = app.get_json(&format!("/jobs/{job}")).await;
        assert_eq!(
            status["study"],
            json!({"studyID": id, "index": k, "label": LABELS[k]})
        );
        // The `result` output: `/results` itself is raw multipart for a member (OGC default).
        let (_, result) = app.get_json(&format!("/jobs/{job}/results/result")).await;
        assert_eq!(row[slope_col], values[k]["/slope_deg"]);
        for (col, path) in [
            ("froude", ["inflow", "froude"]),
            ("dead_zone_length_m", ["steady", "dead_zone_length_m"]),
            (
                "theory_dead_zone_length_m",
                ["theory", "dead_zone_length_m"],
            ),
            ("dead_zone_cells", ["resolution", "dead_zone_cells"]),
            ("vacuum_length_m", ["steady", "vacuum_length_m"]),
            (
                "deposit_far_field_thickness_m",
                ["deposit", "far_field_thickness_m"],
            ),
            ("wall_time_s", ["run", "wall_time_s"]),
        ] {
            assert_eq!(
                row[column(&table, col)],
                result[path[0]][path[1]],
                "{col} of member {k}"
            );
        }
    }
    // The job list names each member after the study and its values (its scenario keeps
    // the base's name), as statusInfo does.
    let (code, list) = app.get_json("/jobs?limit=10").await;
    assert_eq!(code, 200, "{list}");
    let labels = member_labels(&list, &id);
    assert_eq!(
        labels,
        LABELS
            .iter()
            .enumerate()
            .map(|(k, l)| (k as i64, l.to_string()))
            .collect::<Vec<_>>()
    );
    // The same table as CSV: a header and one line per member.
    let csv = app.get_csv(&format!("/studies/{id}/results")).await;
    assert_eq!(csv.lines().count(), 5);
    assert!(
        csv.starts_with("index,jobID,status,/slope_deg,/obstacles/0/width_m,"),
        "{csv}"
    );

    for (plot, media) in [
        ("dead-zone-collapse?format=svg", "image/svg+xml"),
        ("vacuum?format=png", "image/png"),
        (
            "metric-vs-parameter?metric=max_thickness_m&parameter=/slope_deg&format=svg",
            "image/svg+xml",
        ),
        ("deposits?format=png", "image/png"),
    ] {
        let r = app.get(&format!("/studies/{id}/plots/{plot}")).await;
        if r.status() != 200 {
            panic!("{plot}: {} {}", r.status(), r.text().await.unwrap());
        }
        assert_eq!(r.headers()["content-type"], media, "{plot}");
        let bytes = r.bytes().await.unwrap();
        assert!(bytes.len() > 1000, "{plot}: {} bytes", bytes.len());
    }
    let r = app.get(&format!("/studies/{id}/plots/nope")).await;
    assert_eq!(r.status(), 404);

    // The deposits as SVG: each member's field one embedded PNG, not a rect a cell.
    let r = app
        .get(&format!("/studies/{id}/plots/deposits?format=svg"))
        .await;
    let svg = r.text().await.unwrap();
    let rects = svg.matches("<rect").count();
    assert!(rects < 50, "{rects} <rect> elements");
    assert_eq!(
        svg.matches("<image").count(),
        4 + 1,
        "4 fields and the colour bar"
    );
    assert!(svg.contains("href=\"data:image/png;base64,"));

    // The table as XLSX: the CSV's numbers, as numbers, headers with units.
    let r = app.get(&format!("/studies/{id}/results?f=xlsx")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(
        r.headers()["content-type"],
        "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
    );
    let bytes = r.bytes().await.unwrap().to_vec();
    crate::cli_study::same_numbers_in_xlsx_and_csv(&csv, &bytes);

    // Resubmitting costs nothing: every member reuses a finished job's results at once.
    let (code, again) = app.post_json("/studies", &grid_study()).await;
    assert_eq!(code, 201, "{again}");
    assert_eq!(again["status"], "successful", "{again}");
    assert!(
        again["members"]
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["reused"] == true)
    );
    let again_id = again["studyID"].as_str().unwrap();
    let (_, table2) = app.get_json(&format!("/studies/{again_id}/results")).await;
    let dz = column(&table, "dead_zone_length_m");
    for (a, b) in rows.iter().zip(table2["rows"].as_array().unwrap()) {
        assert_eq!(a[dz], b[dz]);
    }
    // A reused member's fields are its own copy.
    let reused_job = again["members"][0]["jobID"].as_str().unwrap();
    let r = app
        .get(&format!("/jobs/{reused_job}/results/deposit?field=h"))
        .await;
    assert_eq!(r.status(), 200);
    app.stop().await;
}

#[tokio::test]
async fn invalid_axes_are_named_by_pointers_into_the_study() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let mut bad = grid_study();
    bad["vary"][0]["values"] = json!([34.0, 89.0]);
    bad["vary"][1]["pointer"] = json!("/obstacles/0/widht_m");
    let (code, body) = app.post_json("/studies", &bad).await;
    assert_eq!(code, 422, "{body}");
    let pointers: Vec<&str> = body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect();
    assert_eq!(pointers, ["/vary/1/pointer"], "{body}");

    bad["vary"][1]["pointer"] = json!("/obstacles/0/width_m");
    let (code, body) = app.post_json("/studies", &bad).await;
    assert_eq!(code, 422, "{body}");
    let errors = body["errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1, "{body}");
    assert_eq!(errors[0]["pointer"], "/vary/0/values/1");
    assert!(
        errors[0]["reason"]
            .as_str()
            .unwrap()
            .contains("/slope_deg = 89.0 gives /slope_deg"),
        "{body}"
    );

    for (body, pointer) in [
        (
            json!({"base": small_scenario(), "vary": [{"pointer": "/slope_deg", "values": [34.0]}, {"pointer": "/domain/cells_x", "values": [48, 40]}], "combine": "zip"}),
            "/vary/1/values",
        ),
        (
            json!({"members": [small_scenario(), {"slope_deg": "steep"}]}),
            "/members/1/slope_deg",
        ),
        (
            json!({"base": small_scenario(), "vary": [], "extra": 1}),
            "/extra",
        ),
    ] {
        let (code, resp) = app.post_json("/studies/validate", &body).await;
        assert_eq!(code, 422, "{resp}");
        let found: Vec<&str> = resp["errors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["pointer"].as_str().unwrap())
            .collect();
        assert!(found.contains(&pointer), "{pointer} not in {found:?}");
    }
    // Nothing was queued by the refused studies.
    let (_, jobs) = app.get_json("/jobs").await;
    assert_eq!(jobs["jobs"].as_array().unwrap().len(), 0);
    app.stop().await;
}

#[tokio::test]
async fn dismissing_a_study_dismisses_its_members_and_single_jobs_are_not_starved() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // Six members (1 worker), then a single job: it runs next, not seventh.
    let mut base = small_scenario();
    base["schedule"]["end_time_s"] = json!(2.0);
    base["schedule"]["snapshot_interval_s"] = json!(1.0);
    let study = json!({"name": "long", "base": base, "vary": [{"pointer": "/slope_deg", "values": [33.0, 33.5, 34.0, 34.5, 35.0, 35.5]}]});
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap().to_string();
    let single = app.submit_ok(&small_scenario()).await;
    let single_done = app.wait_status(&single, "successful", LONG).await;
    // Fairness: after the single job was created, the next claim is the single job's (the
    // study was served last); at most one member claim may have been in flight already.
    let (created_at, started_at) = (
        single_done["created"].as_str().unwrap().to_string(),
        single_done["started"].as_str().unwrap().to_string(),
    );
    let mut overtaken = 0;
    for m in created["members"].as_array().unwrap() {
        let (_, job) = app
            .get_json(&format!("/jobs/{}", m["jobID"].as_str().unwrap()))
            .await;
        if let Some(s) = job["started"].as_str()
            && s > created_at.as_str()
            && s < started_at.as_str()
        {
            overtaken += 1;
        }
    }
    assert!(
        overtaken <= 1,
        "{overtaken} members started between the single job's creation and start"
    );

    let r = app
        .client
        .delete(app.url(&format!("/studies/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let dismissed: Value = r.json().await.unwrap();
    assert_eq!(dismissed["status"], "dismissed");
    assert_eq!(dismissed["counts"]["dismissed"], 6, "{dismissed}");
    for m in dismissed["members"].as_array().unwrap() {
        let job = m["jobID"].as_str().unwrap();
        app.wait_status(job, "dismissed", LONG).await;
    }
    let (code, _) = app
        .get_json("/studies/7f0c0000-0000-4000-8000-000000000000")
        .await;
    assert_eq!(code, 404);
    app.stop().await;
}

/// The (index, label) of each member of study `id` in a job list, by index.
pub fn member_labels(list: &Value, id: &str) -> Vec<(i64, String)> {
    let mut labels: Vec<(i64, String)> = list["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|j| j["study"]["studyID"] == id)
        .map(|j| {
            let s = &j["study"];
            (
                s["index"].as_i64().unwrap(),
                s["label"].as_str().unwrap().into(),
            )
        })
        .collect();
    labels.sort();
    labels
}
