//! The smaller items of issue 31.6, one test each: a colour range out of f32's range named
//! as such, `/health` degraded on a full disk, `running` told to a short job's subscriber,
//! a failed search counting the members that ran, control characters in a name refused,
//! the grid-size refusal citing the server's limit, and a reused study member that names no
//! other job.

use crate::common;
use crate::faults_common;

use std::time::Duration;

use common::{Api, config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpListener;
use tokio::sync::mpsc;

#[tokio::test]
async fn a_colour_range_beyond_f32_is_refused_for_its_range() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let id = app.submit_ok(&small_scenario()).await;
    let (status, body) = app
        .get_json(&format!(
            "/jobs/{id}/results/deposit?f=png&vmin=-1e308&vmax=1e308"
        ))
        .await;
    assert_eq!(status, 400, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(detail.contains("out of range"), "{detail}");
    assert!(!detail.contains("not a finite") && !detail.contains("must be a finite"));
    app.stop().await;
}

#[tokio::test]
#[ignore = "needs root: mounts a tmpfs to fill (.ci/run runs it)"]
async fn health_is_degraded_while_writes_fail_on_a_full_disk() {
    let disk = faults_common::Tmpfs::mount(16);
    let server = faults_common::start(&disk.path("chuteflow.db"), &[]);
    let api = Api::new(&server.base);
    let (status, health) = api.get_json("/health").await;
    assert_eq!((status, &health["status"]), (200, &json!("ok")), "{health}");
    disk.fill();
    let (status, health) = api.get_json("/health").await;
    assert_eq!(status, 200, "{health}");
    assert_eq!(health["status"], "degraded", "{health}");
    let reason = health["reason"].as_str().unwrap();
    assert!(reason.contains("writes fail"), "{reason}");
    assert!(reason.to_lowercase().contains("no space"), "{reason}");
    disk.free();
    let (_, health) = api.get_json("/health").await;
    assert_eq!(health["status"], "ok", "{health}");
}

/// Listens on 127.0.0.1, answers every POST 204 and reports (path, JSON body).
async fn callbacks() -> (
    std::net::SocketAddr,
    mpsc::UnboundedReceiver<(String, Value)>,
) {
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let address = listener.local_addr().unwrap();
    let (tx, rx) = mpsc::unbounded_channel();
    tokio::spawn(async move {
        while let Ok((mut stream, _)) = listener.accept().await {
            let tx = tx.clone();
            tokio::spawn(async move {
                let mut request = Vec::new();
                let mut buf = [0u8; 4096];
                loop {
                    let Ok(n) = stream.read(&mut buf).await else {
                        return;
                    };
                    if n == 0 {
                        return;
                    }
                    request.extend_from_slice(&buf[..n]);
                    let text = String::from_utf8_lossy(&request).to_string();
                    let Some((head, body)) = text.split_once("\r\n\r\n") else {
                        continue;
                    };
                    let length: usize = head
                        .lines()
                        .find_map(|l| {
                            l.to_ascii_lowercase()
                                .strip_prefix("content-length:")
                                .map(|v| v.trim().parse().unwrap())
                        })
                        .unwrap_or(0);
                    if body.len() < length {
                        continue;
                    }
                    let _ = stream
                        .write_all(b"HTTP/1.1 204 No Content\r\ncontent-length: 0\r\nconnection: close\r\n\r\n")
                        .await;
                    let path = head.split_whitespace().nth(1).unwrap().to_string();
                    let _ = tx.send((path, serde_json::from_str(body).unwrap()));
                    return;
                }
            });
        }
    });
    (address, rx)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_short_jobs_subscriber_is_told_it_ran() {
    let (_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.callback_hosts = vec!["127.0.0.1".into()];
    let app = spawn(cfg).await;
    let (address, mut rx) = callbacks().await;
    // A job of a few steps: over between two polls of the notifier (250 ms).
    let mut scenario = small_scenario();
    scenario["schedule"]["end_time_s"] = json!(0.002);
    scenario["schedule"]["snapshot_interval_s"] = json!(0.002);
    let subscriber = json!({
        "successUri": format!("http://{address}/success"),
        "inProgressUri": format!("http://{address}/progress"),
    });
    let id = app
        .execute_ok(&json!({ "inputs": scenario, "subscriber": subscriber }))
        .await;
    let mut told = Vec::new();
    while told
        .last()
        .is_none_or(|(p, _): &(String, Value)| p != "/success")
    {
        let next = tokio::time::timeout(Duration::from_secs(30), rx.recv()).await;
        told.push(next.expect("a callback within 30 s").unwrap());
    }
    let running: Vec<&Value> = told
        .iter()
        .filter(|(p, b)| p == "/progress" && b["status"] == "running")
        .map(|(_, b)| b)
        .collect();
    assert_eq!(running.len(), 1, "{told:?}");
    assert_eq!(running[0]["jobID"], id.as_str());
    assert!(running[0].get("finished").is_none(), "{}", running[0]);
    assert_eq!(told.last().unwrap().1["status"], "successful");
    app.stop().await;
}

#[tokio::test]
async fn a_search_whose_metric_is_null_counts_the_members_that_ran() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    // No steady dead zone in 0.5 s: the metric is null for every member.
    let study = json!({
        "name": "null metric",
        "base": small_scenario(),
        "search": {
            "pointer": "/obstacles/0/width_m", "range": [0.04, 0.12], "tolerance": 0.01,
            "target": { "metric": "dead_zone_length_m", "at_least": 0.01 },
        },
    });
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let id = created["studyID"].as_str().unwrap();
    let t = std::time::Instant::now();
    let done = loop {
        let (_, body) = app.get_json(&format!("/studies/{id}")).await;
        if body["search"]["done"] == true {
            break body;
        }
        assert!(t.elapsed() < Duration::from_secs(120), "{body}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    let search = &done["search"];
    assert_eq!(search["found"], false, "{search}");
    assert!(
        search["message"]
            .as_str()
            .unwrap()
            .contains("no value of dead_zone_length_m"),
        "{search}"
    );
    assert_eq!(search["evaluations"], 2, "{search}");
    app.stop().await;
}

#[tokio::test]
async fn names_with_control_characters_and_huge_grids_are_refused_in_the_servers_terms() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    for name in ["\u{0}", "a\tb", "line\nbreak", "\u{7f}", "\u{9b}"] {
        let mut s = small_scenario();
        s["name"] = json!(name);
        let (status, body) = app.submit(&s).await;
        assert_eq!(status, 422, "{name:?}: {body}");
        let e = &body["errors"][0];
        assert_eq!(e["pointer"], "/inputs/name", "{body}");
        assert!(
            e["reason"].as_str().unwrap().contains("control characters"),
            "{body}"
        );
    }
    // 10^9 cells: refused citing this server's limit (20 000 in the tests), not 10^8.
    let mut s = small_scenario();
    s["domain"]["cells_x"] = json!(100_000);
    s["domain"]["cells_y"] = json!(10_000);
    let (status, body) = app.submit(&s).await;
    assert_eq!(status, 422, "{body}");
    let reasons: Vec<&str> = body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["pointer"] == "/inputs/domain")
        .map(|e| e["reason"].as_str().unwrap())
        .collect();
    assert_eq!(
        reasons,
        ["cells_x × cells_y = 100000 × 10000 exceeds this server's limit of 20000 cells"],
        "{body}"
    );
    app.stop().await;
}

#[tokio::test]
async fn a_reused_member_names_no_other_job() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let mut base = small_scenario();
    base["schedule"]["end_time_s"] = json!(0.05);
    base["schedule"]["snapshot_interval_s"] = json!(0.05);
    let original = app.submit_ok(&base).await;
    app.wait_status(&original, "successful", Duration::from_secs(60))
        .await;
    let study = json!({
        "name": "reuse", "base": base,
        "vary": [{ "pointer": "/obstacles/0/width_m", "values": [0.08] }],
    });
    let (code, created) = app.post_json("/studies", &study).await;
    assert_eq!(code, 201, "{created}");
    let member = &created["members"][0];
    assert_eq!(member["reused"], true, "{created}");
    let job = member["jobID"].as_str().unwrap();
    let (_, status) = app.get_json(&format!("/jobs/{job}")).await;
    let message = status["message"].as_str().unwrap();
    assert!(message.contains("reused"), "{message}");
    assert!(!message.contains(&original), "{message}");
    let (_, result) = app.get_json(&format!("/jobs/{job}/results/result")).await;
    assert_eq!(result["run"]["reused"], true, "{result}");
    assert_eq!(result["run"]["wall_time_s"], 0.0, "{result}");
    assert!(!result.to_string().contains(&original), "{result}");
    app.stop().await;
}
