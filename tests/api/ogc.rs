//! OGC API – Processes 1.0 as a generic client sees it (issue 14): the execute request's
//! `outputs`, `response` and `Prefer` (1), the job list's parameters (3), the API definition
//! links (4) and no-such-process (5). The results (2) are in `api_ogc_results.rs`, callbacks
//! in `api_callbacks.rs`.

use crate::common;

use std::time::Duration;

use common::{config, small_scenario, spawn, temp_db};
use serde_json::{Value, json};

const NO_SUCH_PROCESS: &str =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-process";
const INVALID_REQUEST: &str = "urn:chuteflow:problem:invalid-request";
const INVALID_SCENARIO: &str = "urn:chuteflow:problem:invalid-scenario";

/// The 422 problem for `body`.
async fn refused(app: &common::Api, body: Value) -> Value {
    let r = app.execute(&body).await;
    assert_eq!(r.status(), 422, "{body}");
    r.json().await.unwrap()
}

fn pointers(problem: &Value) -> Vec<&str> {
    problem["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn execute_takes_the_ogc_request_and_prefer() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let url = app.url("/processes/obstacle-flow/execution");
    // What OWSLib sends: response, outputs, Prefer respond-async.
    let body = json!({
        "inputs": small_scenario(),
        "outputs": { "deposit": { "format": { "mediaType": "image/png" }, "transmissionMode": "reference" } },
        "response": "document",
    });
    let r = app
        .client
        .post(&url)
        .header("prefer", "respond-async")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 201);
    assert_eq!(r.headers()["preference-applied"], "respond-async");
    assert!(
        r.headers()["location"]
            .to_str()
            .unwrap()
            .starts_with("/jobs/")
    );
    // Asynchronous whatever is preferred; only respond-async is acknowledged.
    for prefer in [None, Some("respond-sync"), Some("wait=5")] {
        let mut request = app
            .client
            .post(&url)
            .json(&json!({ "inputs": small_scenario(), "response": "raw" }));
        if let Some(p) = prefer {
            request = request.header("prefer", p);
        }
        let r = request.send().await.unwrap();
        assert_eq!(r.status(), 201, "{prefer:?}");
        assert!(
            r.headers().get("preference-applied").is_none(),
            "{prefer:?}"
        );
        assert_eq!(r.json::<Value>().await.unwrap()["status"], "accepted");
    }
    // Inputs as qualified values; problems inside one point into its value.
    let mut qualified = small_scenario();
    qualified["slope_deg"] = json!({ "value": 35.0, "mediaType": "application/json" });
    qualified["domain"] = json!({ "value": small_scenario()["domain"] });
    app.execute_ok(&json!({ "inputs": qualified.clone() }))
        .await;
    qualified["domain"]["value"]["cells_x"] = json!(2);
    let problem = refused(&app, json!({ "inputs": qualified })).await;
    assert_eq!(problem["type"], INVALID_SCENARIO);
    assert_eq!(pointers(&problem), ["/inputs/domain/value/cells_x"]);

    // Envelope problems name their member, and say it is the request that is invalid.
    let s = small_scenario();
    let cases = [
        (json!({ "inputs": s, "response": "inline" }), "/response"),
        (
            json!({ "inputs": s, "outputs": { "pressure": {} } }),
            "/outputs/pressure",
        ),
        (json!({ "inputs": s, "outputs": {} }), "/outputs"),
        (
            json!({ "inputs": s, "outputs": { "deposit": { "format": { "mediaType": "text/csv" } } } }),
            "/outputs/deposit/format/mediaType",
        ),
        (
            json!({ "inputs": s, "outputs": { "result": { "transmissionMode": "ref" } } }),
            "/outputs/result/transmissionMode",
        ),
        (
            json!({ "inputs": s, "outputs": { "result": { "tx": 1 } } }),
            "/outputs/result/tx",
        ),
        (
            json!({ "inputs": s, "subscriber": { "successUri": "http://127.0.0.1:9/done" } }),
            "/subscriber/successUri",
        ),
        (json!({ "inputs": s, "mode": "async" }), "/mode"),
    ];
    for (body, pointer) in cases {
        let problem = refused(&app, body.clone()).await;
        assert_eq!(pointers(&problem), [pointer], "{body}");
        assert_eq!(problem["type"], INVALID_REQUEST, "{body}");
        let detail = problem["detail"].as_str().unwrap();
        assert!(
            detail.starts_with("the execute request is invalid"),
            "{detail}"
        );
    }
    let mut by_reference = small_scenario();
    by_reference["domain"] = json!({ "href": "http://example.org/domain.json" });
    let problem = refused(&app, json!({ "inputs": by_reference })).await;
    assert_eq!(pointers(&problem), ["/inputs/domain"]);
    // The dry run takes the same request.
    let r = app
        .client
        .post(app.url("/scenarios/validate"))
        .json(&json!({ "inputs": small_scenario(), "response": "document", "outputs": { "result": {} } }))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    app.stop().await;
}

/// A page of the job list, asserting 200.
async fn list(app: &common::Api, query: &str) -> Value {
    let path = format!("/jobs?{query}");
    let (status, page) = app.get_json(&path).await;
    assert_eq!(status, 200, "{path}: {page}");
    page
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_job_list_takes_the_ogc_parameters() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let done = app.submit_ok(&small_scenario()).await;
    app.wait_status(&done, "successful", Duration::from_secs(60))
        .await;
    let running = app.submit_ok(&common::scenario_until(10_000.0)).await;
    app.wait_status(&running, "running", Duration::from_secs(30))
        .await;
    let queued = app.submit_ok(&small_scenario()).await;
    let ids = |page: &Value| -> Vec<String> {
        page["jobs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["jobID"].as_str().unwrap().to_string())
            .collect()
    };
    let all = vec![queued.clone(), running.clone(), done.clone()];
    for query in [
        "processID=obstacle-flow",
        "type=process",
        "f=json",
        "processID=other,obstacle-flow",
    ] {
        assert_eq!(ids(&list(&app, query).await), all, "{query}");
    }
    for query in ["processID=other", "type=wps", "minDuration=3600"] {
        assert!(ids(&list(&app, query).await).is_empty(), "{query}");
    }
    // Repeated or comma-separated lists.
    assert_eq!(
        ids(&list(&app, "status=running&status=successful").await),
        [running.clone(), done.clone()]
    );
    // Durations: queued jobs have none; the others ran well under an hour.
    assert_eq!(
        ids(&list(&app, "maxDuration=3600").await),
        [running.clone(), done.clone()]
    );
    assert_eq!(
        ids(&list(&app, "minDuration=0").await),
        [running.clone(), done.clone()]
    );
    // datetime: the creation instant of one job, open and closed intervals.
    let (_, job) = app.get_json(&format!("/jobs/{running}")).await;
    let created = job["created"].as_str().unwrap();
    let enc = |s: &str| s.replace(':', "%3A").replace('+', "%2B");
    assert_eq!(
        ids(&list(&app, &format!("datetime={}", enc(created))).await),
        [running.as_str()]
    );
    assert_eq!(
        ids(&list(&app, &format!("datetime={}/..", enc(created))).await),
        [queued.clone(), running.clone()]
    );
    assert_eq!(
        ids(&list(&app, &format!("datetime=../{}", enc(created))).await),
        [running.clone(), done.clone()]
    );
    assert!(
        ids(&list(
            &app,
            "datetime=2000-01-01T00:00:00Z/2000-01-02T00:00:00%2B01:00"
        )
        .await)
        .is_empty()
    );
    // Paging keeps the filters.
    let page = list(&app, "processID=obstacle-flow&limit=1").await;
    let next = page["links"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["rel"] == "next")
        .unwrap();
    let href = next["href"].as_str().unwrap();
    assert!(
        href.contains("processID=obstacle-flow") && href.contains("limit=1"),
        "{href}"
    );
    assert_eq!(ids(&app.get_json(href).await.1), [running.as_str()]);
    for bad in [
        "f=xml",
        "datetime=yesterday",
        "datetime=../..",
        "minDuration=-1",
        "limit=5&limit=6",
        "processID=",
        "colour=red",
    ] {
        let (status, problem) = app.get_json(&format!("/jobs?{bad}")).await;
        assert_eq!(status, 400, "{bad}: {problem}");
    }
    app.client
        .delete(app.url(&format!("/jobs/{running}")))
        .send()
        .await
        .unwrap();
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_landing_page_links_the_api_definition_as_clients_look_for_it() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let (_, landing) = app.get_json("/").await;
    let link = |rel: &str, kind: &str| -> String {
        let links = landing["links"].as_array().unwrap();
        let found = links.iter().find(|l| l["rel"] == rel && l["type"] == kind);
        found.unwrap_or_else(|| panic!("no {rel} {kind}: {landing}"))["href"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let yaml = link("service-desc", "application/vnd.oai.openapi;version=3.0");
    let json = link(
        "service-desc",
        "application/vnd.oai.openapi+json;version=3.0",
    );
    let html = link("service-doc", "text/html");
    // Absolute: OWSLib requests the href as it is.
    assert_eq!(yaml, app.url("/openapi.yaml"));
    let r = app.client.get(&json).send().await.unwrap();
    assert_eq!(
        r.headers()["content-type"],
        "application/vnd.oai.openapi+json;version=3.0"
    );
    let from_json: Value = r.json().await.unwrap();
    let r = app.client.get(&yaml).send().await.unwrap();
    assert_eq!(
        r.headers()["content-type"],
        "application/vnd.oai.openapi;version=3.0"
    );
    let from_yaml: Value = serde_yaml_ng::from_str(&r.text().await.unwrap()).unwrap();
    assert_eq!(from_json, from_yaml);
    let r = app.client.get(&html).send().await.unwrap();
    assert!(
        r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/html")
    );
    assert!(r.text().await.unwrap().contains("<code>/jobs</code>"));
    // Behind a proxy.
    let r = app
        .client
        .get(app.url("/"))
        .header("x-forwarded-proto", "https")
        .header("x-forwarded-host", "chute.example")
        .send()
        .await
        .unwrap();
    let behind: Value = r.json().await.unwrap();
    assert_eq!(behind["links"][0]["href"], "https://chute.example/");
    let (_, conformance) = app.get_json("/conformance").await;
    let classes = conformance["conformsTo"].as_array().unwrap();
    for class in [
        "core",
        "ogc-process-description",
        "json",
        "job-list",
        "dismiss",
        "callback",
        "oas30",
    ] {
        let uri = format!("http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/{class}");
        assert!(classes.contains(&json!(uri)), "{class}");
    }
    app.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn unknown_processes_are_no_such_process() {
    let (_dir, db) = temp_db();
    let app = spawn(config(&db)).await;
    let r = app.get("/processes/foo").await;
    assert_eq!(r.status(), 404);
    assert_eq!(r.json::<Value>().await.unwrap()["type"], NO_SUCH_PROCESS);
    // Before the body is looked at.
    for body in [
        json!({ "inputs": small_scenario() }),
        json!({ "nonsense": true }),
    ] {
        let r = app
            .client
            .post(app.url("/processes/foo/execution"))
            .json(&body)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 404);
        assert_eq!(r.headers()["content-type"], "application/problem+json");
        assert_eq!(r.json::<Value>().await.unwrap()["type"], NO_SUCH_PROCESS);
    }
    let (status, list) = app.get_json("/processes?limit=1&f=json").await;
    assert_eq!(
        (status, list["processes"].as_array().unwrap().len()),
        (200, 1)
    );
    assert_eq!(list["links"][0]["rel"], "self");
    for bad in ["limit=0", "f=xml"] {
        assert_eq!(
            app.get(&format!("/processes?{bad}")).await.status(),
            400,
            "{bad}"
        );
    }
    app.stop().await;
}

/// The execute request's inputs are the Scenario's members, each plain or qualified.
#[test]
fn execute_inputs_are_the_scenario_members() {
    let doc: Value = serde_yaml_ng::from_str(chuteflow::api::OPENAPI_YAML).unwrap();
    let schemas = &doc["components"]["schemas"];
    let names = |schema: &str| -> Vec<String> {
        schemas[schema]["properties"]
            .as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect()
    };
    assert_eq!(names("ExecuteInputs"), names("Scenario"));
    for (name, member) in schemas["ExecuteInputs"]["properties"].as_object().unwrap() {
        let plain = format!("#/components/schemas/Scenario/properties/{name}");
        assert_eq!(member["oneOf"][0]["$ref"], plain.as_str(), "{name}");
        assert_eq!(
            member["oneOf"][1]["allOf"][1]["properties"]["value"]["$ref"],
            plain.as_str()
        );
    }
}

/// The OWSLib snippet of `docs/api.md` is the part of `scripts/owslib_client.py` that CI runs.
#[test]
fn the_readme_shows_the_owslib_snippet_that_ci_runs() {
    let script = include_str!("../../scripts/owslib_client.py");
    let (begin, end) = (
        "# --- README snippet: begin ---\n",
        "# --- README snippet: end ---",
    );
    let start = script.find(begin).expect("begin marker") + begin.len();
    let stop = script.find(end).expect("end marker");
    let snippet: String = script[start..stop]
        .trim_end()
        .lines()
        .map(|l| format!("{}\n", l.strip_prefix("    ").unwrap_or(l)))
        .collect();
    let api_doc = include_str!("../../docs/api.md");
    assert!(
        api_doc.contains(&format!("```python\n{snippet}```")),
        "docs/api.md lacks the snippet of scripts/owslib_client.py:\n{snippet}"
    );
}
