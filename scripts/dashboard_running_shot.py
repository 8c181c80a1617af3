#!/usr/bin/env python3
"""The dashboard's picture of a job solving on the paper's grid (docs/img/dashboard-running.png).

    python3 scripts/dashboard_running_shot.py --base http://127.0.0.1:8091 --token TOKEN \
        --screenshots DIR [--until 3]

Submits examples/supercritical.json (1200 x 360 cells) without its time-step cap
(CFL-limited), for 40 s with snapshots every 0.5 s, opens the job's page in headless Chromium
(as scripts/dashboard_browser_test.py does, with its helpers in dashboard_common.py), waits until the job has simulated --until seconds
(the flow has met the block, the time series have a few points), saves DIR/running.png and
dismisses the job. A picture, not a test: it checks nothing.
"""

import argparse
import json
import os
import time

from dashboard_common import api, driver_for, shot

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "examples", "supercritical.json")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", required=True, help="the server, e.g. http://127.0.0.1:8091")
    parser.add_argument("--screenshots", required=True, help="directory for running.png")
    parser.add_argument("--token", default=os.environ.get("CHUTEFLOW_TOKEN"), help="the server's bearer token, if it has one")
    parser.add_argument("--until", type=float, default=3.0, help="simulated seconds to wait for")
    args = parser.parse_args()
    base = args.base.rstrip("/")
    os.makedirs(args.screenshots, exist_ok=True)
    with open(EXAMPLE) as f:
        scenario = json.load(f)
    scenario["name"] = "paper grid 1200 x 360, CFL-limited, 40 s"
    scenario["numerics"]["max_time_step_s"] = None
    scenario["schedule"].update({"end_time_s": 40.0, "drain_start_s": 30.0, "snapshot_interval_s": 0.5})
    status, job = api(base, "/processes/obstacle-flow/execution", method="POST", body={"inputs": scenario}, token=args.token)
    if status != 201:
        raise SystemExit(f"submission answered {status}: {job}")
    job_id = job["jobID"]
    driver = driver_for(args.screenshots)
    try:
        driver.get(base + f"/dashboard#/jobs/{job_id}")
        while (api(base, f"/jobs/{job_id}")[1].get("simulated_time_s") or 0) < args.until:
            time.sleep(2)
        time.sleep(4)  # the page's next poll (2 s) draws the newest snapshot
        driver.execute_script("window.scrollTo(0, 0)")
        shot(driver, args.screenshots, "running.png")
    finally:
        driver.quit()
        api(base, f"/jobs/{job_id}", method="DELETE", token=args.token)


if __name__ == "__main__":
    main()
