//! The service's documents and its errors: landing page, conformance, processes, OpenAPI,
//! health, 404/405 problems, 400/413/415/422 on bad bodies, 401 with a token, the dry run.

use crate::common;

use common::{config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

const NO_SUCH_JOB: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-job";

async fn post_raw(
    app: &common::TestApp,
    path: &str,
    content_type: &str,
    body: Vec<u8>,
) -> (u16, String, Value) {
    let r = app
        .client
        .post(app.url(path))
        .header("content-type", content_type)
        .body(body)
        .send()
        .await
        .unwrap();
    let status = r.status().as_u16();
    let ct = r
        .headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default();
    (status, ct, r.json().await.unwrap_or(Value::Null))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn documents_are_served() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;

    let (status, landing) = app.get_json("/").await;
    assert_eq!(status, 200);
    let rels: Vec<&str> = landing["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["rel"].as_str().unwrap())
        .collect();
    assert!(
        rels.contains(&"service-desc") && rels.contains(&"self"),
        "{rels:?}"
    );

    let (_, conf) = app.get_json("/conformance").await;
    assert!(
        conf["conformsTo"]
            .as_array()
            .unwrap()
            .iter()
            .any(|c| c.as_str().unwrap().ends_with("/conf/core"))
    );

    let (_, processes) = app.get_json("/processes").await;
    assert_eq!(processes["processes"][0]["id"], "obstacle-flow");

    let (status, process) = app.get_json("/processes/obstacle-flow").await;
    assert_eq!(status, 200);
    assert_eq!(
        process["inputs"]["domain"]["schema"]["properties"]["cells_x"]["minimum"],
        4
    );
    assert!(
        process["jobControlOptions"]
            .as_array()
            .unwrap()
            .contains(&json!("dismiss"))
    );

    let r = app.get("/openapi.yaml").await;
    assert_eq!(r.status(), 200);
    assert_eq!(
        r.headers()["content-type"],
        "application/vnd.oai.openapi;version=3.0"
    );
    assert!(r.text().await.unwrap().starts_with("openapi: 3.0"));

    let (status, health) = app.get_json("/health").await;
    assert_eq!(status, 200);
    assert_eq!(health["status"], "ok");
    assert_eq!(health["workers"], 1);
    // The solver's CPU level: one this machine supports, the best unless forced (issue 17).
    let level: chuteflow::solver::CpuLevel = health["cpu_level"].as_str().unwrap().parse().unwrap();
    assert!(level.is_supported(), "{level}");
    if std::env::var_os("CHUTEFLOW_CPU_LEVEL").is_none() {
        assert_eq!(level, chuteflow::solver::CpuLevel::best());
    }
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn unknown_routes_jobs_and_methods_are_problems() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;

    let r = app.get("/nowhere").await;
    assert_eq!(r.status(), 404);
    assert_eq!(r.headers()["content-type"], "application/problem+json");

    let unknown = "00000000-0000-4000-8000-000000000000";
    for path in [
        format!("/jobs/{unknown}"),
        format!("/jobs/{unknown}/results"),
        format!("/jobs/{unknown}/results/deposit"),
        format!("/jobs/{unknown}/timeseries"),
        format!("/jobs/{unknown}/snapshots"),
        format!("/jobs/{unknown}/snapshots/0/h"),
        "/jobs/not-a-uuid".to_string(),
    ] {
        let r = app.get(&path).await;
        assert_eq!(r.status(), 404, "{path}");
        assert_eq!(
            r.headers()["content-type"],
            "application/problem+json",
            "{path}"
        );
        let body: Value = r.json().await.unwrap();
        assert_eq!(body["type"], NO_SUCH_JOB, "{path}: {body}");
        assert_eq!(body["status"], 404);
    }
    let r = app
        .client
        .delete(app.url(&format!("/jobs/{unknown}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);

    let r = app.client.put(app.url("/jobs")).send().await.unwrap();
    assert_eq!(r.status(), 405);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    assert!(r.headers()["allow"].to_str().unwrap().contains("GET"));
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn malformed_wrong_type_and_oversized_bodies() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.max_body_bytes = 4096;
    let app = spawn(cfg).await;
    let path = "/processes/obstacle-flow/execution";

    let (status, ct, body) =
        post_raw(&app, path, "application/json", b"{\"inputs\": ".to_vec()).await;
    assert_eq!(
        (status, ct.as_str()),
        (400, "application/problem+json"),
        "{body}"
    );

    let (status, _, _) = post_raw(&app, path, "text/plain", b"{}".to_vec()).await;
    assert_eq!(status, 415);

    let big = serde_json::to_vec(&json!({ "inputs": { "name": "x".repeat(10_000) } })).unwrap();
    let (status, ct, body) = post_raw(&app, path, "application/json", big).await;
    assert_eq!(
        (status, ct.as_str()),
        (413, "application/problem+json"),
        "{body}"
    );

    let (status, _, body) = post_raw(&app, path, "application/json", b"[1, 2]".to_vec()).await;
    assert_eq!(status, 422, "{body}");
    app.stop().await;
}

/// Submits `{"inputs": scenario}` and returns the pointers of the 422 errors.
async fn pointers(app: &common::TestApp, body: Value) -> Vec<String> {
    let r = app
        .client
        .post(app.url("/processes/obstacle-flow/execution"))
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 422, "expected 422 for {body}");
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let problem: Value = r.json().await.unwrap();
    assert_eq!(problem["status"], 422);
    problem["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            assert!(!e["reason"].as_str().unwrap().is_empty());
            e["pointer"].as_str().unwrap().to_string()
        })
        .collect()
}

/// Masonry sand with β = 5e-324, 𝓛 = 1e-300 m and κ = 1e300: signs right, values absurd.
fn extreme_material() -> Value {
    let mut m = serde_json::to_value(chuteflow::solver::material::Material::MASONRY_SAND).unwrap();
    m["beta"] = json!(5e-324);
    m["friction_length_m"] = json!(1e-300);
    m["kappa"] = json!(1e300);
    m
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn invalid_scenarios_name_their_fields() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let with = |patch: Value| {
        let mut s = small_scenario();
        for (k, v) in patch.as_object().unwrap() {
            s[k] = v.clone();
        }
        json!({ "inputs": s })
    };
    let cases = [
        (with(json!({ "slope_deg": 10.0 })), "/inputs/slope_deg"),
        (with(json!({ "slope_deg": "steep" })), "/inputs/slope_deg"),
        (
            with(json!({ "material": { "preset": "granite" } })),
            "/inputs/material/preset",
        ),
        (
            with(json!({ "inflow": { "froude": -1.0 } })),
            "/inputs/inflow/froude",
        ),
        (
            with(
                json!({ "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 0, "cells_y": 16 } }),
            ),
            "/inputs/domain/cells_x",
        ),
        (
            with(json!({ "schedule": { "end_time_s": -1.0 } })),
            "/inputs/schedule/end_time_s",
        ),
        (
            with(json!({ "numerics": { "cfl": 3.0, "max_time_step_s": null } })),
            "/inputs/numerics/cfl",
        ),
        (
            with(
                json!({ "obstacles": [{ "type": "circle", "center_x_m": 0.3, "center_y_m": 0.0 }] }),
            ),
            "/inputs/obstacles/0/radius_m",
        ),
        (with(json!({ "colour": "red" })), "/inputs/colour"),
        (json!({ "inputs": small_scenario(), "extra": 1 }), "/extra"),
        (json!({}), "/inputs"),
        // This server's limits: 20 000 cells, 200 snapshots.
        (
            with(
                json!({ "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 400, "cells_y": 100 } }),
            ),
            "/inputs/domain",
        ),
        (
            with(
                json!({ "schedule": { "end_time_s": 10.0, "drain_start_s": null, "snapshot_interval_s": 0.01 } }),
            ),
            "/inputs/schedule/snapshot_interval_s",
        ),
        (
            with(json!({ "numerics": { "max_time_step_s": 1e-12 } })),
            "/inputs/numerics/max_time_step_s",
        ),
        (
            with(json!({
                "schedule": { "end_time_s": 0.5, "drain_start_s": 0.25, "drain_duration_s": 0.1, "snapshot_interval_s": 0.25 },
                "numerics": { "max_time_step_s": null, "deposit_max_time_step_s": 1e-12 }
            })),
            "/inputs/numerics/deposit_max_time_step_s",
        ),
        // Masonry sand 1e-6° above zeta1 = 28.95°: ν (2.11) is huge and the viscous limit
        // would need ~1e13 steps; refused instead of queued.
        (
            with(json!({ "slope_deg": 28.950001, "numerics": { "max_time_step_s": null } })),
            "/inputs/slope_deg",
        ),
    ];
    for (body, pointer) in cases {
        let found = pointers(&app, body.clone()).await;
        assert!(
            found.iter().any(|p| p == pointer),
            "{body}: expected {pointer}, got {found:?}"
        );
    }
    // Right signs, but beyond the material bounds (the solver would fail at step 0): each
    // field is named, and nothing else.
    assert_eq!(
        pointers(&app, with(json!({ "material": extreme_material() }))).await,
        [
            "/inputs/material/beta",
            "/inputs/material/friction_length_m",
            "/inputs/material/kappa"
        ]
    );
    // The dry run answers the same 422.
    let r = app
        .client
        .post(app.url("/scenarios/validate"))
        .json(&with(json!({ "slope_deg": 10.0 })))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 422);
    let (_, list) = app.get_json("/jobs").await;
    assert_eq!(
        list["jobs"].as_array().unwrap().len(),
        0,
        "no job was created"
    );
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn dry_run_reports_inflow_theory_and_cost() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let r = app
        .client
        .post(app.url("/scenarios/validate"))
        .json(&json!({ "inputs": small_scenario() }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let report: Value = r.json().await.unwrap();
    assert_eq!(report["valid"], true);
    // Paper's supercritical inflow: Fr 2.35 at 35° on masonry sand.
    assert_eq!(report["inflow"]["froude"], 2.35);
    let h0 = report["inflow"]["thickness_m"].as_f64().unwrap();
    assert!(h0 > 1e-3 && h0 < 1e-2, "{report}");
    assert!((report["theory"]["inflow_thickness_m"].as_f64().unwrap() - h0).abs() < 1e-9);
    assert_eq!(report["cost"]["cells"], 48 * 16);
    let steps = report["cost"]["estimated_steps"].as_f64().unwrap();
    assert!(steps >= 1.0, "{report}");
    assert!(report["cost"]["estimated_seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(report["scenario"]["domain"]["cells_x"], 48);
    // 0.6 m over 48 cells: Δx = 12.5 mm, refined by 2 round the block (the default).
    let res = &report["resolution"];
    assert!(
        (res["cell_length_m"].as_f64().unwrap() - 0.0125).abs() < 1e-12,
        "{res}"
    );
    assert!(
        (res["cell_width_m"].as_f64().unwrap() - 0.0125).abs() < 1e-12,
        "{res}"
    );
    // Refined by default: the dead zone is read on the patch's 6.25 mm cells.
    assert!(
        (res["refined_cell_length_m"].as_f64().unwrap() - 0.00625).abs() < 1e-12,
        "{res}"
    );
    let dead_zone = report["theory"]["dead_zone_length_m"].as_f64().unwrap();
    let cells = res["dead_zone_cells"].as_f64().unwrap();
    assert!((cells - dead_zone / 0.00625).abs() < 1e-9, "{res}");
    assert!(
        cells < 20.0,
        "a 12.5 mm grid resolves the 7 cm dead zone coarsely: {res}"
    );
    // The contact flux, the default, was within 5 % from 50 cells along (7.23).
    assert_eq!(res["dead_zone_cells_for_5_percent"], 50.0, "{res}");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn token_guards_creation_and_dismissal() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.token = Some("s3cret".into());
    let app = spawn(cfg).await;
    let url = app.url("/processes/obstacle-flow/execution");
    let body = json!({ "inputs": small_scenario() });

    let r = app.client.post(&url).json(&body).send().await.unwrap();
    assert_eq!(r.status(), 401);
    assert_eq!(r.headers()["www-authenticate"], "Bearer");
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let r = app
        .client
        .post(&url)
        .bearer_auth("wrong")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 401);

    let r = app
        .client
        .post(&url)
        .bearer_auth("s3cret")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    let id = r.json::<Value>().await.unwrap()["jobID"]
        .as_str()
        .unwrap()
        .to_string();

    // Reads stay open.
    let (status, _) = app.get_json(&format!("/jobs/{id}")).await;
    assert_eq!(status, 200);

    let job = app.url(&format!("/jobs/{id}"));
    assert_eq!(app.client.delete(&job).send().await.unwrap().status(), 401);
    assert_eq!(
        app.client
            .delete(&job)
            .bearer_auth("nope")
            .send()
            .await
            .unwrap()
            .status(),
        401
    );
    let r = app
        .client
        .delete(&job)
        .bearer_auth("s3cret")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "dismissed");
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cors_is_configurable() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.cors_origins = vec!["https://dash.example".into()];
    let app = spawn(cfg).await;
    let r = app
        .client
        .get(app.url("/jobs"))
        .header("origin", "https://dash.example")
        .send()
        .await
        .unwrap();
    assert_eq!(
        r.headers()["access-control-allow-origin"],
        "https://dash.example"
    );
    let r = app
        .client
        .get(app.url("/jobs"))
        .header("origin", "https://evil.example")
        .send()
        .await
        .unwrap();
    assert!(r.headers().get("access-control-allow-origin").is_none());
    app.stop().await;
}
