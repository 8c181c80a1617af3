#!/usr/bin/env python3
"""chuteflow through a standard OGC API - Processes client, OWSLib (from PyPI).

Lists and describes the process, reads the API definition and conformance, executes the
process asynchronously asking for a results document, polls the job to `successful`,
fetches every declared output through the client, dismisses a second job and reads the
job list filtered by processID. Any error or unexpected answer exits non-zero; CI
(.ci/run) runs it against the live server. The part between the README markers is the
"Using a standard client" snippet of docs/api.md (a test checks that they agree).

OWSLib 0.35 has methods for the landing page, the API definition, conformance, the
process list and description and execution; jobs, results and dismissal go through its
generic request helper `_request` (same session headers, same error handling).

Usage: python3 scripts/owslib_client.py BASE_URL [--token TOKEN]
"""
import argparse
import json
import sys

PROCESS = "obstacle-flow"
OUTPUTS = {"result", "deposit", "snapshots"}
CONFORMANCE = "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/"
NPY_MAGIC = b"\x93NUMPY"


def check(condition, what):
    if not condition:
        raise SystemExit(f"FAILED: {what}")
    print(f"ok: {what}")


def scenario(end_time_s):
    """The README's small scenario: 0.6 m x 0.2 m at 48 x 16 cells, the paper's block."""
    return {
        "name": "owslib",
        "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0,
                       "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": end_time_s, "drain_start_s": None,
                     "snapshot_interval_s": end_time_s / 2},
        "numerics": {"max_time_step_s": None},
    }


def run(base, headers):
    inputs = scenario(0.5)
    # --- README snippet: begin ---
    import time
    from owslib.ogcapi.processes import Processes

    api = Processes(base, headers=headers)           # base = "http://127.0.0.1:8080"
    print([p["id"] for p in api.processes()])         # ['obstacle-flow']
    description = api.process("obstacle-flow")        # inputs: the Scenario's members
    print(sorted(description["outputs"]))             # ['deposit', 'result', 'snapshots']

    job = api.execute("obstacle-flow", inputs, async_=True, response="document",
                      outputs={"result": {}, "deposit": {"transmissionMode": "reference"},
                               "snapshots": {"transmissionMode": "reference"}})
    job_id = job["jobID"]
    location = api.response_headers["Location"]       # "/jobs/<job_id>"
    while api._request(path=f"jobs/{job_id}")["status"] in ("accepted", "running"):
        time.sleep(0.5)

    results = api._request(path=f"jobs/{job_id}/results")
    result = results["result"]["value"]               # inflow, steady, deposit, theory, ...
    print(result["deposit"]["volume_m3"], result["mass_balance"]["relative_error"])
    deposit = results["deposit"]                      # {"href": ..., "type": "application/x-npy"}
    npy = api._request(path=deposit["href"].lstrip("/"), as_dict=False)
    # numpy.load(io.BytesIO(npy)) is the final deposit thickness h, shape (cells_y, cells_x)
    # --- README snippet: end ---

    check(PROCESS in [p["id"] for p in api.processes()], "list: the process is offered")
    check(set(description["outputs"]) == OUTPUTS, f"describe: outputs {sorted(OUTPUTS)}")
    check(all("schema" in o for o in description["outputs"].values()),
          "describe: every output has a schema")
    check("paths" in api.api(), "api(): the service-desc link gives the OpenAPI document")
    classes = api.conformance()["conformsTo"]
    check(all(CONFORMANCE + c in classes for c in ("core", "job-list", "dismiss", "callback")),
          "conformance: core, job-list, dismiss, callback")
    check(job["status"] == "accepted", "execute: 201 with a statusInfo")
    check(location == f"/jobs/{job_id}", "execute: Location names the job")
    status = api._request(path=f"jobs/{job_id}")
    check(status["status"] == "successful", f"poll: job {job_id} successful")

    check(set(results) == OUTPUTS, "results: one entry per declared output, nothing else")
    check(results["result"]["mediaType"] == "application/json" and "theory" in result,
          "results: result in-line as a qualified JSON value")
    check(deposit["type"] == "application/x-npy" and npy.startswith(NPY_MAGIC),
          f"results: deposit by reference, {len(npy)} bytes of NPY")
    snapshots = results["snapshots"]
    index = api._request(path=snapshots["href"].lstrip("/"))
    check(snapshots["type"] == "application/json" and len(index["snapshots"]) == 3,
          "results: snapshots by reference, 3 stored")
    field = index["snapshots"][-1]["links"][0]
    last = api._request(path=field["href"].lstrip("/"), as_dict=False)
    check(last.startswith(NPY_MAGIC), "results: a snapshot field through its link")

    second = api.execute(PROCESS, scenario(10000.0), async_=True)["jobID"]
    check(api.response_headers.get("Preference-Applied") == "respond-async",
          "execute: Preference-Applied respond-async")
    dismissed = api._request(method="DELETE", path=f"jobs/{second}")
    check(dismissed["status"] == "dismissed", f"dismiss: job {second} dismissed")

    listed = api._request(path="jobs", kwargs={"processID": PROCESS})
    ids = [j["jobID"] for j in listed["jobs"]]
    check({job_id, second} <= set(ids), "job list with processID: both jobs")
    other = api._request(path="jobs", kwargs={"processID": "other", "type": "process"})
    check(other["jobs"] == [], "job list with processID=other: none")
    print(json.dumps({"job": job_id, "deposit_volume_m3": result["deposit"]["volume_m3"]}))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", help="the server's base URL, e.g. http://127.0.0.1:8080")
    parser.add_argument("--token", help="bearer token (CHUTEFLOW_TOKEN) for execute and dismiss")
    args = parser.parse_args()
    headers = {"Authorization": f"Bearer {args.token}"} if args.token else {}
    try:
        run(args.base, headers)
    except SystemExit:
        raise
    except Exception as e:  # an HTTP error (OWSLib raises RuntimeError), a missing member, ...
        raise SystemExit(f"FAILED: {type(e).__name__}: {e}")
    print("all OWSLib checks passed")


if __name__ == "__main__":
    sys.exit(main())
