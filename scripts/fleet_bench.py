#!/usr/bin/env python3
"""Throughput and database load of a chuteflow fleet on one PostgreSQL (docs/scaling.md).

Starts an API-only server (`serve --workers 0`) and W `chuteflow worker` processes (one job
at a time, one solver thread each) on a fresh database of the server DATABASE_URL names,
submits a batch of jobs, waits for all of them and reports:

- jobs per hour (batch size / wall time from the first submission to the last success);
- per job and per job-second of solving: transactions committed, rows written
  (inserted + updated + deleted) and WAL bytes (pg_stat_database, pg_current_wal_lsn);
- connections the fleet held (pg_stat_activity, sampled every second, the most seen);
- the claim gap: on each worker, from one job's `finished` to its next job's `started`
  (the completion's commit, the idle poll and the claim), median and 95th percentile.

    python3 scripts/fleet_bench.py --database "$CHUTEFLOW_TEST_POSTGRES" --workers 2 \
        --kind small --jobs 40

Loopback only; every loop is bounded by --timeout. Needs psql on PATH.
"""

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import time
import urllib.parse
import urllib.request
import uuid
from datetime import datetime


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def psql(url, sql):
    out = subprocess.run(["psql", url, "-Atqc", sql], check=True, capture_output=True, text=True)
    return out.stdout.strip()


def fresh_database(url):
    name = "bench_" + uuid.uuid4().hex[:12]
    psql(url, f"CREATE DATABASE {name}")
    parts = urllib.parse.urlsplit(url)
    return parts._replace(path="/" + name).geturl(), name


def stats(admin_url, name):
    row = psql(
        admin_url,
        "SELECT xact_commit, tup_inserted + tup_updated + tup_deleted, "
        f"pg_current_wal_lsn() - '0/0' FROM pg_stat_database WHERE datname = '{name}'",
    )
    commits, rows, wal = row.split("|")
    return int(commits), int(rows), int(float(wal))


def connections(admin_url, name):
    return int(psql(admin_url, f"SELECT COUNT(*) FROM pg_stat_activity WHERE datname = '{name}'"))


def request(base, method, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as r:
        return json.loads(r.read() or b"null")


def scenario(kind, i):
    if kind == "tiny":
        # 48 x 16 cells, 0.05 s simulated: a few milliseconds of solving, so the claim and
        # the completion's writes dominate (the claim latency under competing workers).
        return {
            "name": f"bench tiny {i}",
            "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16},
            "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0,
                           "length_m": 0.03, "width_m": 0.08}],
            "schedule": {"end_time_s": 0.05 + 0.0001 * i, "drain_start_s": None,
                         "snapshot_interval_s": 0.05},
        }
    if kind == "small":
        # 96 x 32 cells, 1 s simulated: about half a second on one thread.
        return {
            "name": f"bench small {i}",
            "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": 96, "cells_y": 32},
            "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0,
                           "length_m": 0.03, "width_m": 0.08}],
            "schedule": {"end_time_s": 1.0 + 0.01 * i, "drain_start_s": None,
                         "snapshot_interval_s": 0.5},
            "numerics": {"max_time_step_s": 0.0001},
        }
    # The paper grid (2 m x 0.6 m at 1200 x 360, the 3 x 8 cm block at x = 0.7 m), 1 s
    # simulated from a uniform start: 1/25 of the paper's 25 s run.
    return {
        "name": f"bench paper grid {i}",
        "domain": {"length_m": 2.0, "width_m": 0.6, "cells_x": 1200, "cells_y": 360},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.7, "center_y_m": 0.0,
                       "length_m": 0.03, "width_m": 0.08}],
        "initial": {"type": "uniform_flow"},
        "schedule": {"end_time_s": 1.0 + 0.01 * i, "drain_start_s": None,
                     "snapshot_interval_s": 0.5},
    }


def stamp(s):
    return datetime.fromisoformat(s.replace("Z", "+00:00")).timestamp()


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--database", required=True, help="postgres:// URL of a server (a role that may create databases)")
    p.add_argument("--binary", default="target/release/chuteflow")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--kind", choices=["tiny", "small", "paper"], default="small")
    p.add_argument("--jobs", type=int, default=20)
    p.add_argument("--timeout", type=float, default=1800)
    args = p.parse_args()

    url, name = fresh_database(args.database)
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    env = dict(os.environ, CHUTEFLOW_DATABASE=url, CHUTEFLOW_SOLVER_THREADS="1",
               CHUTEFLOW_MAX_QUEUED="100000", CHUTEFLOW_MAX_CELLS="1000000", RUST_LOG="warn")
    procs = [subprocess.Popen([args.binary, "serve", "--workers", "0", "--bind", f"127.0.0.1:{port}"],
                              env=env, stderr=subprocess.DEVNULL)]
    try:
        for _ in range(150):
            try:
                request(base, "GET", "/health")
                break
            except OSError:
                time.sleep(0.2)
        for _ in range(args.workers):
            procs.append(subprocess.Popen([args.binary, "worker", "--jobs", "1"], env=env,
                                          stderr=subprocess.DEVNULL))
        time.sleep(1.0)
        before = stats(args.database, name)
        t0 = time.time()
        ids = [request(base, "POST", "/processes/obstacle-flow/execution",
                       {"inputs": scenario(args.kind, i)})["jobID"] for i in range(args.jobs)]
        most_connections, done = 0, {}
        while len(done) < len(ids):
            if time.time() - t0 > args.timeout:
                sys.exit(f"timed out with {len(done)} of {len(ids)} jobs done")
            most_connections = max(most_connections, connections(args.database, name))
            for i in ids:
                if i not in done:
                    s = request(base, "GET", f"/jobs/{i}")
                    if s["status"] == "failed":
                        sys.exit(f"job {i} failed: {s}")
                    if s["status"] == "successful":
                        done[i] = s
            time.sleep(1.0)
        wall = max(stamp(s["finished"]) for s in done.values()) - t0
        after = stats(args.database, name)
        solving = sum(stamp(s["finished"]) - stamp(s["started"]) for s in done.values())
        gaps = []
        by_worker = {}
        for s in done.values():
            by_worker.setdefault(s["worker"], []).append(s)
        for jobs in by_worker.values():
            jobs.sort(key=lambda s: stamp(s["started"]))
            gaps += [stamp(b["started"]) - stamp(a["finished"]) for a, b in zip(jobs, jobs[1:])]
        commits, rows, wal = (a - b for a, b in zip(after, before))
        n = len(ids)
        report = {
            "kind": args.kind, "workers": args.workers, "jobs": n,
            "wall_s": round(wall, 1), "jobs_per_hour": round(n / wall * 3600, 1),
            "jobs_per_worker": {w: len(j) for w, j in by_worker.items()},
            "commits_per_job": round(commits / n, 1), "rows_written_per_job": round(rows / n, 1),
            "wal_bytes_per_job": round(wal / n), "commits_per_solving_s": round(commits / solving, 2),
            "wal_bytes_per_solving_s": round(wal / solving), "most_connections": most_connections,
            "claim_gap_median_s": round(statistics.median(gaps), 3) if gaps else None,
            "claim_gap_p95_s": round(sorted(gaps)[int(0.95 * (len(gaps) - 1))], 3) if gaps else None,
        }
        print(json.dumps(report))
    finally:
        for proc in procs:
            proc.terminate()
        for proc in procs:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()


if __name__ == "__main__":
    main()
