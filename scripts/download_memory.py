#!/usr/bin/env python3
"""Server memory under download load (issues 15.6, 31.2).

Starts a chuteflow binary on a temporary database, runs one job on a grid of
--cols x --rows cells (a few steps), then opens --stalled connections that ask for the
deposit field (cycling through --formats) and never read (4 KiB receive buffers), and
--downloads concurrent clients per format that download it whole. Samples the server's
VmRSS (/proc/PID/status) every 20 ms and GET /health's latency every 100 ms, and prints
the figures: RSS before, peak, after the downloads and after the stalled clients are gone,
the answers per format (complete downloads, 503 refusals of the whole-field encodings),
and how many stalled connections the server dropped within --idle-timeout + 5 s.

    scripts/download_memory.py --binary target/release/chuteflow       # 50 of each format + 200 stalled
    scripts/download_memory.py --formats npy --stalled 200              # one format

Loopback only, bounded loops, standard library only.
"""

import argparse
import json
import os
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def start(binary, db, idle_timeout):
    env = dict(os.environ)
    for k in list(env):
        if k.startswith("CHUTEFLOW_"):
            del env[k]
    env.update({
        "CHUTEFLOW_BIND": "127.0.0.1:0",
        "CHUTEFLOW_DATABASE": db,
        "CHUTEFLOW_MAX_CELLS": "4000000",
        "CHUTEFLOW_SOLVER_THREADS": "2",
        "CHUTEFLOW_IDLE_TIMEOUT_S": str(idle_timeout),
        "RUST_LOG": "info",
    })
    proc = subprocess.Popen([binary, "serve"], env=env, stderr=subprocess.PIPE, text=True)
    for line in proc.stderr:
        m = re.search(r"listening on http://(\S+)", line)
        if m:
            threading.Thread(target=lambda: [None for _ in proc.stderr], daemon=True).start()
            return proc, m.group(1)
    raise SystemExit("the server did not start")


def request(address, method, path, body=None):
    req = urllib.request.Request(f"http://{address}{path}", method=method,
                                 data=None if body is None else json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json", "Accept": "application/json"})
    with urllib.request.urlopen(req, timeout=600) as r:
        return json.load(r)


FORMATS = ["npy", "f32", "asc", "tiff", "png", "npz"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", default="target/release/chuteflow")
    ap.add_argument("--cols", type=int, default=2000)
    ap.add_argument("--rows", type=int, default=2000)
    ap.add_argument("--formats", default=",".join(FORMATS))
    ap.add_argument("--downloads", type=int, default=50, help="concurrent downloads per format")
    ap.add_argument("--stalled", type=int, default=200)
    ap.add_argument("--idle-timeout", type=float, default=10.0)
    a = ap.parse_args()
    formats = [f for f in a.formats.split(",") if f]

    with tempfile.TemporaryDirectory() as tmp:
        proc, address = start(a.binary, os.path.join(tmp, "db.sqlite"), a.idle_timeout)
        host, port = address.rsplit(":", 1)
        try:
            scenario = {
                "name": "memory", "domain": {"length_m": 0.6, "width_m": 0.2, "cells_x": a.cols, "cells_y": a.rows},
                "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
                "schedule": {"end_time_s": 0.0005, "drain_start_s": None, "snapshot_interval_s": 0.0005},
                "numerics": {"max_time_step_s": None},
            }
            job = request(address, "POST", "/processes/obstacle-flow/execution", {"inputs": scenario})["jobID"]
            while (status := request(address, "GET", f"/jobs/{job}")["status"]) not in ("successful", "failed"):
                time.sleep(0.5)
            assert status == "successful", status
            path = lambda f: f"/jobs/{job}/results/deposit?field=u&f={f}"
            time.sleep(1)
            before = rss_mb(proc.pid)

            peak = [before]
            health = []
            sampling = [True]

            def sample():
                k = 0
                while sampling[0]:
                    peak[0] = max(peak[0], rss_mb(proc.pid))
                    if k % 5 == 0:
                        t = time.time()
                        try:
                            urllib.request.urlopen(f"http://{address}/health", timeout=30).read()
                            health.append(time.time() - t)
                        except OSError:
                            pass
                    k += 1
                    time.sleep(0.02)
            sampler = threading.Thread(target=sample)
            sampler.start()

            stalled = []
            for k in range(a.stalled):
                s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
                s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
                s.connect((host, int(port)))
                s.sendall(f"GET {path(formats[k % len(formats)])} HTTP/1.1\r\nHost: {address}\r\n\r\n".encode())
                stalled.append(s)
            answers = {f: {"complete": 0, "503": 0, "other": 0} for f in formats}
            lock = threading.Lock()

            def download(f):
                try:
                    with urllib.request.urlopen(f"http://{address}{path(f)}", timeout=600) as r:
                        n = 0
                        while chunk := r.read(1 << 16):
                            n += len(chunk)
                        outcome = "complete" if n > 0 else "other"
                except urllib.error.HTTPError as e:
                    outcome = "503" if e.code == 503 else "other"
                except OSError:
                    outcome = "other"
                with lock:
                    answers[f][outcome] += 1
            t0 = time.time()
            clients = [threading.Thread(target=download, args=(f,)) for f in formats for _ in range(a.downloads)]
            for c in clients:
                c.start()
            for c in clients:
                c.join()
            took = time.time() - t0
            after = rss_mb(proc.pid)

            # The stalled connections: closed by the server after the idle timeout?
            deadline = time.time() + a.idle_timeout + 5
            closed = 0
            for s in stalled:
                s.settimeout(max(0.01, deadline - time.time()))
                try:
                    while s.recv(1 << 16):
                        pass
                    closed += 1
                except socket.timeout:
                    pass
                except OSError:
                    closed += 1
                s.close()
            time.sleep(2)
            left = rss_mb(proc.pid)
            sampling[0] = False
            sampler.join()
            print(json.dumps({
                "binary": a.binary, "cells": a.cols * a.rows, "field_mb": 4 * a.cols * a.rows / 2**20,
                "downloads_per_format": a.downloads, "answers": answers, "download_s": round(took, 2),
                "stalled": a.stalled, "stalled_closed_within_idle_timeout_plus_5s": closed,
                "health_max_ms": round(1000 * max(health, default=0), 1),
                "health_median_ms": round(1000 * sorted(health)[len(health) // 2], 1) if health else None,
                "rss_before_mb": round(before, 1), "rss_peak_mb": round(peak[0], 1),
                "rss_after_downloads_mb": round(after, 1), "rss_after_all_left_mb": round(left, 1),
            }, indent=2))
        finally:
            proc.terminate()
            proc.wait(timeout=20)


if __name__ == "__main__":
    sys.exit(main())
