//! OGC API – Processes 1.0 results (issue 14, item 2): `GET /jobs/{jobId}/results` maps
//! each declared output to its value or a link, in every response mode of OGC 1.0 table 11
//! (document; raw one value, all by reference, several as multipart/related).

use crate::common;

use std::time::Duration;

use base64::Engine;
use common::{config, read_npy, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

const OUTPUTS: [&str; 3] = ["result", "deposit", "snapshots"];

/// The member names of a JSON object, sorted.
fn keys(v: &Value) -> Vec<&str> {
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    keys
}

fn sorted_outputs() -> Vec<&'static str> {
    let mut outputs = OUTPUTS.to_vec();
    outputs.sort();
    outputs
}

/// Splits a `multipart/related` body into (headers, body) per part.
fn parts(content_type: &str, body: &[u8]) -> Vec<(String, Vec<u8>)> {
    let boundary = content_type
        .split("boundary=\"")
        .nth(1)
        .and_then(|b| b.split('"').next())
        .expect("boundary");
    let delimiter = format!("--{boundary}");
    split_at(body, delimiter.as_bytes())
        .into_iter()
        .skip(1)
        .filter(|p| !p.starts_with(b"--"))
        .map(|p| {
            let p = &p[2..p.len() - 2]; // CRLF after the delimiter, CRLF before the next
            let end = p
                .windows(4)
                .position(|w| w == b"\r\n\r\n")
                .expect("part headers");
            (
                String::from_utf8(p[..end].to_vec()).unwrap(),
                p[end + 4..].to_vec(),
            )
        })
        .collect()
}

/// Splits bytes at every occurrence of `delimiter`.
fn split_at<'a>(bytes: &'a [u8], delimiter: &[u8]) -> Vec<&'a [u8]> {
    let mut pieces = Vec::new();
    let mut start = 0;
    let mut i = 0;
    while i + delimiter.len() <= bytes.len() {
        if &bytes[i..i + delimiter.len()] == delimiter {
            pieces.push(&bytes[start..i]);
            i += delimiter.len();
            start = i;
        } else {
            i += 1;
        }
    }
    pieces.push(&bytes[start..]);
    pieces
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn results_present_the_declared_outputs_as_asked() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let (_, process) = app.get_json("/processes/obstacle-flow").await;
    assert_eq!(keys(&process["outputs"]), sorted_outputs());
    // OGC input and output descriptions: a schema each, descriptions strings (not null).
    for (name, input) in process["inputs"].as_object().unwrap() {
        assert!(input["schema"].is_object(), "{name}");
        assert!(
            input.get("description").is_none_or(Value::is_string),
            "{name}"
        );
    }
    assert_eq!(
        process["outputs"]["deposit"]["schema"]["oneOf"][0]["contentMediaType"],
        "application/x-npy"
    );
    let s = small_scenario();
    let reference = json!({ "transmissionMode": "reference" });
    let bodies = [
        json!({ "inputs": s, "response": "document" }),
        json!({ "inputs": s, "response": "document", "outputs": { "result": reference, "deposit": { "format": { "mediaType": "image/png" }, "transmissionMode": "reference" } } }),
        json!({ "inputs": s }),
        json!({ "inputs": s, "outputs": { "deposit": { "format": { "mediaType": "application/octet-stream" } } } }),
        json!({ "inputs": s, "response": "raw", "outputs": { "result": {} } }),
        json!({ "inputs": s, "outputs": { "deposit": reference, "snapshots": reference } }),
        json!({ "inputs": s, "outputs": { "result": {}, "deposit": reference } }),
    ];
    let mut ids = Vec::new();
    for body in bodies {
        ids.push(app.execute_ok(&body).await);
    }
    for id in &ids {
        app.wait_status(id, "successful", Duration::from_secs(60))
            .await;
    }
    let npy = app
        .get(&format!("/jobs/{}/results/deposit?f=npy", ids[0]))
        .await
        .bytes()
        .await
        .unwrap();
    let (h, rows, cols) = read_npy(&npy);
    assert_eq!((rows, cols), (16, 48));
    let paths: Vec<String> = ids.iter().map(|id| format!("/jobs/{id}/results")).collect();
    let results = |i: usize| app.get(&paths[i]);

    // Document, every output by value: exactly the declared ids, each a qualified value.
    let (status, doc) = app.get_json(&format!("/jobs/{}/results", ids[0])).await;
    assert_eq!(status, 200);
    assert_eq!(keys(&doc), sorted_outputs(), "{doc}");
    assert_eq!(doc["result"]["mediaType"], "application/json");
    for group in common::RESULT_GROUPS {
        assert!(doc["result"]["value"][group].is_object(), "{group}");
    }
    assert_eq!(doc["deposit"]["mediaType"], "application/x-npy");
    assert_eq!(doc["deposit"]["encoding"], "base64");
    let inline = base64::engine::general_purpose::STANDARD
        .decode(doc["deposit"]["value"].as_str().unwrap())
        .unwrap();
    assert_eq!(inline, npy);
    assert_eq!(
        doc["snapshots"]["value"]["snapshots"]
            .as_array()
            .unwrap()
            .len(),
        3
    );

    // Document with references: links whose href serves that type.
    let (_, doc) = app.get_json(&format!("/jobs/{}/results", ids[1])).await;
    assert_eq!(doc.as_object().unwrap().len(), 2, "{doc}");
    assert_eq!(doc["deposit"]["type"], "image/png");
    let r = app.get(doc["deposit"]["href"].as_str().unwrap()).await;
    assert_eq!(r.headers()["content-type"], "image/png");
    let (status, result) = app.get_json(doc["result"]["href"].as_str().unwrap()).await;
    assert_eq!(
        (status, doc["result"]["type"].as_str()),
        (200, Some("application/json"))
    );
    assert!(result["mass_balance"].is_object());

    // Raw (the default), all outputs by value: multipart/related, one part per output.
    let r = results(2).await;
    let content_type = r.headers()["content-type"].to_str().unwrap().to_string();
    assert!(
        content_type.starts_with("multipart/related"),
        "{content_type}"
    );
    let body = r.bytes().await.unwrap();
    let got = parts(&content_type, &body);
    let ids_of: Vec<bool> = OUTPUTS
        .iter()
        .zip(&got)
        .map(|(o, (headers, _))| headers.contains(&format!("Content-ID: <{o}>")))
        .collect();
    assert_eq!(ids_of, [true; 3], "{got:?}");
    assert_eq!(got[1].1, npy);
    let result: Value = serde_json::from_slice(&got[0].1).unwrap();
    assert!(result["theory"].is_object());
    // Counted on the refined cells (half the base cell) round the block.
    let cells = result["resolution"]["vacuum_cells"].as_f64().unwrap();
    let vacuum = result["theory"]["vacuum_length_m"].as_f64().unwrap();
    assert!((cells - vacuum * 2.0 * 48.0 / 0.6).abs() < 1e-9, "{result}");

    // Raw, one output by value: the output itself, in the format asked for.
    let r = results(3).await;
    assert_eq!(r.headers()["content-type"], "application/octet-stream");
    assert_eq!(r.headers()["x-array-shape"], "16,48");
    let raw = r.bytes().await.unwrap();
    assert_eq!(common::f32_le(&raw), h);
    let r = results(4).await;
    assert_eq!(r.headers()["content-type"], "application/json");
    assert!(r.json::<Value>().await.unwrap()["run"].is_object());

    // Raw, all by reference: 204 with a Link header per output.
    let r = results(5).await;
    assert_eq!(r.status(), 204);
    let links: Vec<&str> = r
        .headers()
        .get_all("link")
        .iter()
        .map(|v| v.to_str().unwrap())
        .collect();
    assert_eq!(links.len(), 2, "{links:?}");
    assert!(
        links[0].contains("title=\"deposit\"") && links[0].contains("f=npy"),
        "{links:?}"
    );
    assert!(
        links[1].contains(&format!("</jobs/{}/snapshots>", ids[5])),
        "{links:?}"
    );

    // Raw, mixed: the reference is an empty part with Content-Location.
    let r = results(6).await;
    let content_type = r.headers()["content-type"].to_str().unwrap().to_string();
    let body = r.bytes().await.unwrap();
    let got = parts(&content_type, &body);
    assert_eq!(got.len(), 2);
    let location = format!(
        "Content-Location: /jobs/{}/results/deposit?field=h&f=npy",
        ids[6]
    );
    assert!(
        got[1].0.contains(&location) && got[1].1.is_empty(),
        "{got:?}"
    );
    app.stop().await;
}
