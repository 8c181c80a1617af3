//! Several users on the real binary (issue 15.14): with `CHUTEFLOW_TOKENS_FILE` every route
//! but the open ones needs a client's token; jobs and studies record their owner; a
//! non-admin client sees and touches only its own (others' are 404), a reader cannot write
//! (403), an admin sees and dismisses everything. A bad tokens file stops the start-up with
//! its line named.

use crate::common;
use crate::faults_common;

use std::time::Duration;

use common::Api;
use faults_common::{Server, run_to_exit, start, tiny, watch};
use serde_json::{Value, json};
use sha2::{Digest, Sha256};

const ALICE: &str = "alice-submits";
const ALICE_READS: &str = "alice-reads";
const BOB: &str = "bob-submits";
const EVE: &str = "eve-reads";
const OPS: &str = "ops-admin";

/// The tokens file of these tests: alice (a submitter token and a reader token), bob (his
/// token given as its SHA-256), eve (a reader) and ops (an admin).
fn tokens_file(dir: &std::path::Path) -> std::path::PathBuf {
    let bob_sha: String = Sha256::digest(BOB.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let clients = json!([
        { "name": "alice", "token": ALICE, "role": "submitter" },
        { "name": "alice", "token": ALICE_READS, "role": "reader" },
        { "name": "bob", "token_sha256": bob_sha, "role": "submitter" },
        { "name": "eve", "token": EVE, "role": "reader" },
        { "name": "ops", "token": OPS, "role": "admin" },
    ]);
    let path = dir.join("clients.json");
    std::fs::write(&path, serde_json::to_string_pretty(&clients).unwrap()).unwrap();
    path
}

/// The binary serving with the tokens file of [`tokens_file`], and a client without a token.
fn with_clients() -> (tempfile::TempDir, Server, Api) {
    let (dir, db) = common::temp_db();
    let file = tokens_file(dir.path());
    let server = start(&db, &[("CHUTEFLOW_TOKENS_FILE", file.to_str().unwrap())]);
    let api = Api::new(&server.base);
    (dir, server, api)
}

/// A request with `token` (none: anonymous); returns status and JSON body (null if none).
async fn call(
    api: &Api,
    method: reqwest::Method,
    path: &str,
    token: Option<&str>,
    body: Option<&Value>,
) -> (u16, Value) {
    let mut r = api.client.request(method, api.url(path));
    if let Some(t) = token {
        r = r.bearer_auth(t);
    }
    if let Some(b) = body {
        r = r.json(b);
    }
    let r = r.send().await.unwrap();
    let status = r.status().as_u16();
    if status >= 400 {
        let media = r.headers()["content-type"].to_str().unwrap().to_string();
        assert_eq!(media, "application/problem+json", "{path}");
    }
    (status, r.json().await.unwrap_or(Value::Null))
}

async fn get(api: &Api, path: &str, token: Option<&str>) -> (u16, Value) {
    call(api, reqwest::Method::GET, path, token, None).await
}

async fn delete(api: &Api, path: &str, token: &str) -> (u16, Value) {
    call(api, reqwest::Method::DELETE, path, Some(token), None).await
}

async fn submit(api: &Api, token: &str) -> (u16, Value) {
    let body = json!({ "inputs": tiny(0.1) });
    let path = "/processes/obstacle-flow/execution";
    call(api, reqwest::Method::POST, path, Some(token), Some(&body)).await
}

fn ids(list: &Value) -> Vec<String> {
    list["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["jobID"].as_str().unwrap().to_string())
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clients_see_and_touch_only_their_own() {
    let (_dir, server, api) = with_clients();

    // The open routes need no token; every other one does.
    for open in [
        "/conformance",
        "/health",
        "/openapi.yaml",
        "/processes/obstacle-flow",
    ] {
        assert_eq!(api.get(open).await.status(), 200, "{open}");
    }
    for closed in ["/jobs", "/studies", "/dashboard/api/scenarios?ids=x"] {
        assert_eq!(get(&api, closed, None).await.0, 401, "{closed}");
        assert_eq!(get(&api, closed, Some("wrong")).await.0, 401, "{closed}");
    }

    // A reader cannot submit, whoever it is.
    for reader in [EVE, ALICE_READS] {
        let (status, problem) = submit(&api, reader).await;
        assert_eq!(status, 403, "{problem}");
        assert!(problem["detail"].as_str().unwrap().contains("reader"));
    }

    let (status, a) = submit(&api, ALICE).await;
    assert_eq!(status, 201, "{a}");
    assert_eq!(a["owner"], "alice");
    let a = a["jobID"].as_str().unwrap().to_string();
    let (_, b) = submit(&api, BOB).await;
    assert_eq!(b["owner"], "bob");
    let b = b["jobID"].as_str().unwrap().to_string();

    // Each submitter sees its own only; others' jobs are not there (404).
    assert_eq!(ids(&get(&api, "/jobs", Some(ALICE)).await.1), [a.as_str()]);
    assert_eq!(
        ids(&get(&api, "/jobs", Some(ALICE_READS)).await.1),
        [a.as_str()]
    );
    assert_eq!(
        ids(&get(&api, "/jobs?owner=bob", Some(ALICE)).await.1),
        [""; 0]
    );
    assert!(ids(&get(&api, "/jobs", Some(EVE)).await.1).is_empty());
    assert_eq!(get(&api, &format!("/jobs/{a}"), Some(BOB)).await.0, 404);
    assert_eq!(get(&api, &format!("/jobs/{a}"), Some(EVE)).await.0, 404);
    let (status, own) = get(&api, &format!("/jobs/{a}"), Some(ALICE_READS)).await;
    assert_eq!((status, &own["owner"]), (200, &json!("alice")));

    // Bob cannot dismiss alice's job; alice's reader token cannot either.
    assert_eq!(delete(&api, &format!("/jobs/{a}"), BOB).await.0, 404);
    assert_eq!(
        delete(&api, &format!("/jobs/{a}"), ALICE_READS).await.0,
        403
    );
    let (_, untouched) = get(&api, &format!("/jobs/{a}"), Some(OPS)).await;
    assert_ne!(untouched["status"], "dismissed", "{untouched}");

    // Nor read its results once it finished.
    let mut as_alice = Api::new(&server.base);
    as_alice.client = client_with(ALICE);
    watch(&as_alice, &a, Duration::from_secs(60), |s| {
        s["status"] == "successful"
    })
    .await;
    for path in [
        "results",
        "results/result",
        "results/deposit",
        "snapshots",
        "timeseries",
    ] {
        let path = format!("/jobs/{a}/{path}");
        assert_eq!(get(&api, &path, Some(BOB)).await.0, 404, "{path}");
        assert_eq!(as_alice.get(&path).await.status(), 200, "{path}");
    }
    let scenarios = format!("/dashboard/api/scenarios?ids={a}");
    assert_eq!(
        get(&api, &scenarios, Some(BOB)).await.1["scenarios"],
        json!({})
    );

    // The admin sees all, filters by owner and dismisses anyone's.
    let all = ids(&get(&api, "/jobs", Some(OPS)).await.1);
    assert_eq!(all, [b.as_str(), a.as_str()]);
    assert_eq!(
        ids(&get(&api, "/jobs?owner=bob", Some(OPS)).await.1),
        [b.as_str()]
    );
    let (status, dismissed) = delete(&api, &format!("/jobs/{b}"), OPS).await;
    assert_eq!((status, &dismissed["status"]), (200, &json!("dismissed")));
    // A submitter dismisses its own.
    let (status, _) = delete(&api, &format!("/jobs/{a}"), ALICE).await;
    assert_eq!(status, 200);
    drop(server);
}

/// A client that sends `token` on every request.
fn client_with(token: &str) -> reqwest::Client {
    let mut headers = reqwest::header::HeaderMap::new();
    let value = format!("Bearer {token}").parse().unwrap();
    headers.insert(reqwest::header::AUTHORIZATION, value);
    crate::common::tls_provider();
    reqwest::Client::builder()
        .default_headers(headers)
        .build()
        .unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn studies_and_their_members_belong_to_the_submitter() {
    let (_dir, server, api) = with_clients();
    let study = json!({
        "name": "two slopes",
        "base": tiny(0.1),
        "vary": [{ "pointer": "/slope_deg", "values": [34.0, 35.0] }],
    });
    let post = |token| {
        call(
            &api,
            reqwest::Method::POST,
            "/studies",
            Some(token),
            Some(&study),
        )
    };
    let (status, created) = post(EVE).await;
    assert_eq!(status, 403, "{created}");
    let (status, created) = post(ALICE).await;
    assert_eq!(status, 201, "{created}");
    assert_eq!(created["owner"], "alice");
    let id = created["studyID"].as_str().unwrap();
    let member = created["members"][0]["jobID"].as_str().unwrap();

    assert_eq!(get(&api, &format!("/studies/{id}"), Some(BOB)).await.0, 404);
    assert_eq!(delete(&api, &format!("/studies/{id}"), BOB).await.0, 404);
    let (_, member_status) = get(&api, &format!("/jobs/{member}"), Some(ALICE)).await;
    assert_eq!(member_status["owner"], "alice");
    assert_eq!(
        get(&api, &format!("/jobs/{member}"), Some(BOB)).await.0,
        404
    );
    let listed = |list: &Value| list["studies"].as_array().unwrap().len();
    assert_eq!(listed(&get(&api, "/studies", Some(BOB)).await.1), 0);
    assert_eq!(listed(&get(&api, "/studies", Some(ALICE_READS)).await.1), 1);
    assert_eq!(listed(&get(&api, "/studies", Some(OPS)).await.1), 1);
    let (status, dismissed) = delete(&api, &format!("/studies/{id}"), OPS).await;
    assert_eq!((status, &dismissed["status"]), (200, &json!("dismissed")));
    drop(server);
}

/// Jobs from before the tokens file (no owner) are the admins' only.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn jobs_without_an_owner_are_for_admins() {
    let (dir, db) = common::temp_db();
    let server = start(&db, &[]);
    let api = Api::new(&server.base);
    let (status, legacy) = submit(&api, "ignored").await;
    assert_eq!((status, &legacy["owner"]), (201, &Value::Null), "{legacy}");
    let legacy = legacy["jobID"].as_str().unwrap().to_string();
    drop(server);

    let file = tokens_file(dir.path());
    let server = start(&db, &[("CHUTEFLOW_TOKENS_FILE", file.to_str().unwrap())]);
    let api = Api::new(&server.base);
    let path = format!("/jobs/{legacy}");
    assert_eq!(get(&api, &path, Some(ALICE)).await.0, 404);
    assert_eq!(delete(&api, &path, ALICE).await.0, 404);
    assert!(ids(&get(&api, "/jobs", Some(ALICE)).await.1).is_empty());
    assert_eq!(get(&api, &path, Some(OPS)).await.0, 200);
    assert_eq!(delete(&api, &path, OPS).await.0, 200);
    drop(server);
}

/// Starts the binary with `env`, which must refuse to start naming `needles`.
fn refused(env: &[(&str, &str)], needles: &[&str]) {
    let (_dir, db) = common::temp_db();
    let (status, log) = run_to_exit(&db, env);
    let status = status.unwrap_or_else(|| panic!("the server started:\n{log}"));
    assert!(!status.success() && status.code() != Some(101), "{log}");
    for needle in needles {
        assert!(log.contains(needle), "{needle:?} not in:\n{log}");
    }
}

#[test]
fn a_bad_tokens_file_stops_the_start_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("clients.json");
    let file = path.to_str().unwrap();
    let write = |text: &str| std::fs::write(&path, text).unwrap();
    let var = "CHUTEFLOW_TOKENS_FILE";

    write(
        "[\n  {\"name\": \"alice\", \"token\": \"a\", \"role\": \"submitter\"},\n  {\"name\": \"bob\", \"token\": \"b\", \"role\": \"owner\"}\n]\n",
    );
    refused(&[(var, file)], &[var, "line 3", "owner"]);
    write(
        "[\n  {\"name\": \"alice\", \"token\": \"a\", \"role\": \"submitter\"},\n\n  {\"name\": \"bob\",\n   \"token_sha256\": \"zz\", \"role\": \"admin\"}\n]\n",
    );
    refused(&[(var, file)], &[var, "line 4", "token_sha256"]);
    write(
        "[\n  {\"name\": \"alice\", \"token\": \"a\", \"role\": \"submitter\"},\n  {\"name\": \"bob\", \"token\": \"a\", \"role\": \"reader\"}\n]\n",
    );
    refused(&[(var, file)], &[var, "line 3", "same token"]);
    write("[{\"name\": \"alice\", \"token\": \"a\", \"role\": \"admin\"}");
    refused(&[(var, file)], &[var, "line 1"]);
    refused(
        &[(var, "/nonexistent/clients.json")],
        &[var, "cannot be read"],
    );
    write("[{\"name\": \"alice\", \"token\": \"a\", \"role\": \"admin\"}]");
    refused(
        &[(var, file), ("CHUTEFLOW_TOKEN", "x")],
        &[var, "CHUTEFLOW_TOKEN"],
    );
}
