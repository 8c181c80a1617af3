#!/usr/bin/env python3
"""A georeferenced job's GeoTIFF read by rasterio (GDAL), checked against an independent
computation of where its cells lie.

Submits a tiny job whose scenario has a `georeference` (EPSG:2056, a 38° slope running
south-east, azimuth 135°), waits for it, downloads the deposit's GeoTIFF and NPY and checks:

- the CRS is EPSG:2056;
- the transform puts cell centres where this script computes them from the origin, azimuth
  and slope (E = E0 + x cos ζ sin α − y cos α, N = N0 + x cos ζ cos α + y sin α; +y is to the
  left of the downslope direction seen from above), to 1 mm;
- the band's description, unit and no-data value;
- the value rasterio samples at a known map point (a cell centre computed here) is the NPY
  download's value of that cell, bit for bit, and the whole band is the NPY flipped (image
  row 0 is the row of largest y; NPY row 0 the smallest);
- the ESRI ASCII grid of a rotated slope is refused with 406 naming the GeoTIFF, and that of
  an axis-aligned one (azimuth 90°) reads in rasterio at the same map points.

Any failure exits non-zero. CI (.ci/run) runs it against the live server.

Usage: python3 scripts/georeference_check.py BASE_URL [--token TOKEN]
"""
import argparse
import io
import json
import math
import sys
import time
import urllib.error
import urllib.request

import numpy as np
import rasterio

ORIGIN = (2_600_000.0, 1_200_000.0)
SLOPE_DEG = 38.0
LENGTH, WIDTH, CELLS_X, CELLS_Y = 0.6, 0.2, 48, 16


def check(condition, what):
    if not condition:
        raise SystemExit(f"FAILED: {what}")
    print(f"ok: {what}")


class Client:
    def __init__(self, base, token):
        self.base = base.rstrip("/")
        self.headers = {"Authorization": f"Bearer {token}"} if token else {}

    def request(self, path, body=None, accept=None):
        headers = dict(self.headers)
        if body is not None:
            headers["Content-Type"] = "application/json"
        if accept:
            headers["Accept"] = accept
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                return r.status, dict(r.headers), r.read()
        except urllib.error.HTTPError as e:
            return e.code, dict(e.headers), e.read()


def scenario(azimuth_deg):
    """The README's small job (1.5 s: the flow wraps around the block) on a 38° slope, placed
    on the map."""
    return {
        "name": f"georeference {azimuth_deg}",
        "slope_deg": SLOPE_DEG,
        "domain": {"length_m": LENGTH, "width_m": WIDTH, "cells_x": CELLS_X, "cells_y": CELLS_Y},
        # Off the centre line, so that the field is not symmetric in y: a mirrored file would
        # sample other values.
        "obstacles": [{"type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.03,
                       "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": 1.5, "drain_start_s": None, "snapshot_interval_s": 0.75},
        "georeference": {"epsg": 2056, "origin": list(ORIGIN), "azimuth_deg": azimuth_deg},
    }


def run_job(client, azimuth_deg):
    status, headers, body = client.request(
        "/processes/obstacle-flow/execution", {"inputs": scenario(azimuth_deg)})
    check(status == 201, f"job at azimuth {azimuth_deg} accepted (got {status}: {body[:200]!r})")
    job = "/jobs/" + json.loads(body)["jobID"]
    for _ in range(600):
        _, _, body = client.request(job)
        state = json.loads(body)["status"]
        if state in ("successful", "failed", "dismissed"):
            break
        time.sleep(0.1)
    check(state == "successful", f"job {job} successful (got {state})")
    return job


def map_point(x, y, azimuth_deg):
    """Independent of the server: the slope point (x, y) on the map."""
    a = math.radians(azimuth_deg)
    k = math.cos(math.radians(SLOPE_DEG))
    e0, n0 = ORIGIN
    return (e0 + x * k * math.sin(a) - y * math.cos(a),
            n0 + x * k * math.cos(a) + y * math.sin(a))


def cell_centre(i, j):
    """Slope-frame centre of storage cell (column i, row j): x from 0, y from −width/2."""
    return ((i + 0.5) * LENGTH / CELLS_X, -WIDTH / 2 + (j + 0.5) * WIDTH / CELLS_Y)


def unique_peak(h):
    """(row, column) of the largest value that only one cell has."""
    values, counts = np.unique(h, return_counts=True)
    peak = values[counts == 1].max()
    j, i = np.argwhere(h == peak)[0]
    return int(j), int(i)


def npy(client, path):
    status, _, body = client.request(path)
    check(status == 200, f"NPY of {path}")
    return np.load(io.BytesIO(body))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("base")
    p.add_argument("--token")
    args = p.parse_args()
    client = Client(args.base, args.token)

    job = run_job(client, 135.0)
    h = npy(client, f"{job}/results/deposit?field=h")
    check(h.shape == (CELLS_Y, CELLS_X), f"NPY shape {h.shape}")
    status, headers, tif = client.request(f"{job}/results/deposit?field=h&f=tiff")
    check(status == 200 and "geotiff" in headers.get("content-type", ""), "GeoTIFF downloaded")

    with rasterio.MemoryFile(tif) as mem, mem.open() as ds:
        check(ds.crs is not None and ds.crs.to_epsg() == 2056, f"CRS is EPSG:2056 (got {ds.crs})")
        check((ds.width, ds.height, ds.count) == (CELLS_X, CELLS_Y, 1), "one band, 48 x 16")
        check(ds.dtypes[0] == "float32", "float32 samples")
        check(ds.descriptions[0] == "thickness h, final state",
              f"band description {ds.descriptions[0]!r}")
        check(ds.units[0] == "m", f"band unit {ds.units[0]!r}")
        check(ds.nodata is not None and math.isnan(ds.nodata), f"no data is NaN (got {ds.nodata})")
        band = ds.read(1)
        # Every cell centre: the transform against the independent map point, to 1 mm.
        worst = 0.0
        for j in range(CELLS_Y):
            for i in range(CELLS_X):
                row = CELLS_Y - 1 - j          # image row 0 is the row of largest y
                e, n = ds.transform * (i + 0.5, row + 0.5)
                we, wn = map_point(*cell_centre(i, j), 135.0)
                worst = max(worst, abs(e - we), abs(n - wn))
        check(worst < 1e-3, f"every cell centre within 1 mm of its map point (worst {worst:.2e} m)")
        check(np.array_equal(band, h[::-1]), "the band is the NPY with its rows flipped (north up)")
        # Values at known map points: the centre of the thickest cell (the flow piled against
        # the block: a value no other cell has), and of a cell on each side of the centre line
        # (a flipped or mirrored file samples another cell).
        j, i = unique_peak(h)
        check(h[2, 30] != h[13, 30], "the field is not symmetric across the slope")
        for i, j in [(i, j), (30, 2), (30, 13), (40, 3)]:
            e, n = map_point(*cell_centre(i, j), 135.0)
            sampled = next(ds.sample([(e, n)]))[0]
            check(sampled.tobytes() == h[j, i].tobytes(),
                  f"value at E {e:.4f}, N {n:.4f} is the NPY's h[{j}, {i}] = {h[j, i]!r}")

    status, _, body = client.request(f"{job}/results/deposit?field=h&f=asc")
    check(status == 406 and b"GeoTIFF" in body, f"ESRI ASCII of a rotated slope refused (got {status})")

    # Axis-aligned (downslope east): the ASCII grid is in map coordinates too.
    job = run_job(client, 90.0)
    h = npy(client, f"{job}/results/deposit?field=h")
    status, _, asc = client.request(f"{job}/results/deposit?field=h&f=asc")
    check(status == 200, "ESRI ASCII of an axis-aligned slope served")
    with rasterio.MemoryFile(asc, ext=".asc") as mem, mem.open() as ds:
        j, i = unique_peak(h)
        for i, j in [(i, j), (30, 2), (30, 13)]:
            e, n = map_point(*cell_centre(i, j), 90.0)
            value = next(ds.sample([(e, n)]))[0]
            check(value == h[j, i], f"ASCII value at E {e:.4f}, N {n:.4f} is h[{j}, {i}] = {h[j, i]!r}")
        k = math.cos(math.radians(SLOPE_DEG))
        check(abs(ds.transform.a - k * LENGTH / CELLS_X) < 1e-12, "ASCII cell east extent dx cos ζ")
    print("georeference check passed")


if __name__ == "__main__":
    sys.exit(main())
