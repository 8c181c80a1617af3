//! The study report (issue 30): `GET /studies/{id}/report` is one self-contained HTML page
//! with the question, the table, embedded plots, each member's warnings and convergence, the
//! theory and the provenance (each member's canonical scenario hash).

use crate::common;

use std::time::Duration;

use common::{config, small_scenario, spawn, temp_db};
use serde_json::json;
use sha2::{Digest, Sha256};

#[tokio::test]
async fn the_report_is_one_self_contained_page() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let mut base = small_scenario();
    base["numerics"]["convergence_levels"] = json!(2);
    let study = json!({
        "name": "report <check>",
        "base": base,
        "vary": [{"pointer": "/obstacles/0/width_m", "values": [0.06, 0.09000000000000001]}],
    });
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap();
    let start = std::time::Instant::now();
    loop {
        let (_, s) = app.get_json(&format!("/studies/{id}")).await;
        if s["status"] == "successful" {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "{s}");
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let r = app.get(&format!("/studies/{id}/report")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "text/html; charset=utf-8");
    let html = r.text().await.unwrap();
    for section in [
        "The question",
        "Results",
        "Plots",
        "Members: warnings and grid convergence",
        "where it does not apply",
        "Provenance",
    ] {
        assert!(html.contains(section), "no section {section}");
    }
    assert!(html.contains("report &lt;check&gt;"), "the name is escaped");
    assert!(
        html.contains("<b>obstacle width w</b> (m, <span class=\"mono\">/obstacles/0/width_m</span>): 0.06, 0.09"),
        "values without float noise"
    );
    // Four figures: each embedded, or (nothing to plot on this tiny grid, e.g. Fr the same
    // in every member) the sentence that says why.
    let drawn = html.matches("data:image/png;base64,").count();
    let not_drawn = html.matches(": not drawn (").count();
    assert!(drawn >= 1, "the deposits are embedded");
    assert_eq!(drawn + not_drawn, 4, "{drawn} drawn, {not_drawn} not");
    assert!(html.contains("Fr is 2.35 in every member"));
    assert!(html.contains("final state (no drainage)"));
    assert!(
        html.contains("report &lt;check&gt; #1: width 0.09 m"),
        "members named"
    );
    assert!(html.contains("?f=xlsx"), "the XLSX link");
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "nothing fetched"
    );
    assert!(html.contains("GCI fine"), "the convergence figures");
    for row in [
        "obstacle 0: force on obstacle F_x (N)",
        "obstacle 0: peak force on obstacle F_x (N)",
        "obstacle 0: largest run-up on the obstacle (m)",
    ] {
        assert!(html.contains(row), "the loads' convergence: {row}");
    }
    assert!(
        html.contains("under_resolved_dead_zone"),
        "the members' warnings"
    );
    // Each member's canonical scenario hash: the SHA-256 of its stored scenario.
    let (_, status) = app.get_json(&format!("/studies/{id}")).await;
    for m in status["members"].as_array().unwrap() {
        let job = m["jobID"].as_str().unwrap();
        assert!(html.contains(job));
        let (_, scenarios) = app
            .get_json(&format!("/dashboard/api/scenarios?ids={job}"))
            .await;
        let scenario = &scenarios["scenarios"][job];
        assert!(scenario.is_object(), "{scenarios}");
        let canonical: chuteflow::scenario::Scenario =
            serde_json::from_value(scenario.clone()).unwrap();
        let digest: String = Sha256::digest(serde_json::to_string(&canonical).unwrap())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert!(html.contains(&digest), "hash of {job}");
    }
    let (code, _) = app
        .get_json("/studies/00000000-0000-0000-0000-000000000000/report")
        .await;
    assert_eq!(code, 404);
    app.stop().await;
}
