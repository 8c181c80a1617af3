//! Obstacles that close the chute are refused by connectivity (issue 31.4): a V of two
//! slanted posts that meet, and a zigzag of four, are refused with a pointer to each of
//! the obstacles that close the chute; a V with a gap at its apex is accepted, and so is
//! the diagonal band, which the periodic sides leave open (material passes the
//! seam: `chuteflow run` of it on 100 × 40 cells for 3 s lets 7.7e-5 of 5.3e-4 m³ out).

use crate::common;

use common::{config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

/// A slanted bar from `a` to `b`, `t` m thick in x.
fn bar(a: [f64; 2], b: [f64; 2], t: f64) -> Value {
    json!({ "type": "polygon", "vertices_m": [a, [a[0] + t, a[1]], [b[0] + t, b[1]], b] })
}

/// The small scenario on the grid (100 × 40 cells over 0.6 × 0.2 m) with `obstacles`.
fn with(obstacles: Value) -> Value {
    let mut s = small_scenario();
    s["domain"]["cells_x"] = json!(100);
    s["domain"]["cells_y"] = json!(40);
    s["obstacles"] = obstacles;
    s
}

#[tokio::test]
async fn obstacles_that_close_the_chute_are_refused_by_connectivity() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let validate = |scenario: Value| {
        let api = &app.api;
        async move {
            let r = api
                .client
                .post(api.url("/scenarios/validate"))
                .json(&json!({ "inputs": scenario }))
                .send()
                .await
                .unwrap();
            let status = r.status().as_u16();
            (status, r.json::<Value>().await.unwrap())
        }
    };
    let closing = |body: &Value| -> Vec<String> {
        body["errors"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["reason"].as_str().unwrap().contains("closes the chute"))
            .map(|e| e["pointer"].as_str().unwrap().to_string())
            .collect()
    };

    // A V of two posts meeting at its apex, a post upstream of it.
    let v = json!([
        { "type": "circle", "center_x_m": 0.1, "center_y_m": 0.0, "radius_m": 0.02 },
        bar([0.3, 0.0], [0.4, 0.1], 0.02),
        bar([0.3, 0.0], [0.4, -0.1], 0.02),
    ]);
    let (status, body) = validate(with(v)).await;
    assert_eq!(status, 422, "{body}");
    assert_eq!(body["type"], "urn:chuteflow:problem:invalid-scenario");
    assert_eq!(
        closing(&body),
        ["/inputs/obstacles/1", "/inputs/obstacles/2"],
        "{body}"
    );
    let reason = body["errors"][0]["reason"].as_str().unwrap();
    assert!(reason.contains("together with /obstacles/2"), "{reason}");

    // A zigzag of four bars from side to side, no column closed.
    let zigzag = json!([
        bar([0.2, -0.1], [0.3, -0.05], 0.02),
        bar([0.3, -0.05], [0.2, 0.0], 0.02),
        bar([0.2, 0.0], [0.3, 0.05], 0.02),
        bar([0.3, 0.05], [0.2, 0.1], 0.02),
    ]);
    let (status, body) = validate(with(zigzag)).await;
    assert_eq!(status, 422, "{body}");
    assert_eq!(closing(&body).len(), 4, "{body}");

    // The same V with a gap of 2 cm at its apex lets the flow through.
    let gap = json!([
        bar([0.3, 0.01], [0.4, 0.1], 0.02),
        bar([0.3, -0.01], [0.4, -0.1], 0.02),
    ]);
    let (status, body) = validate(with(gap)).await;
    assert_eq!(status, 200, "{body}");

    // The diagonal band: its ends do not meet across the periodic sides.
    let band = json!([{ "type": "polygon", "vertices_m": [[0.2, -0.1], [0.26, -0.1], [0.46, 0.1], [0.4, 0.1]] }]);
    let (status, body) = validate(with(band)).await;
    assert_eq!(status, 200, "{body}");
    app.stop().await;
}
