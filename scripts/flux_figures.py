#!/usr/bin/env python3
"""Figures comparing face fluxes (`numerics.flux`) on one case, from `chuteflow run` output:

    python3 scripts/flux_figures.py PREFIX LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR holds `scenario.json`, `result.json` and `snapshots/`; its steady state is drawn:
the snapshot at the start of drainage, or the last one if the inflow is never drained. Writes

* PREFIX_thickness.png: the thickness around the block, one panel per run, axes in metres,
  one colour bar (mm), thickness contours every 1 mm, the exactly static region outlined in
  white, the block grey, grain-free cells (h below one grain diameter) light purple;
* PREFIX_centreline.png: h, |u| and Fr along the centre line ahead of the block, with the
  (7.16) stagnation level and (7.23)'s dead-zone tip.

Needs numpy and matplotlib (a venv; not needed by the service or the tests).
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

GRAIN_DIAMETER_M = 3.5e-4  # masonry sand (paper table 1)
GRAVITY = 9.81


def load(run_dir, deposit=False):
    """(scenario, result, fields) of a run: its steady state, or with `deposit` its final
    deposit (the `deposit_*.npy` fields)."""
    d = Path(run_dir)
    scenario = json.loads((d / "scenario.json").read_text())
    result = json.loads((d / "result.json").read_text())
    if deposit:
        fields = {k: np.load(d / f"deposit_{k}.npy") for k in ("h", "u", "v", "static")}
        return scenario, result, fields
    snaps = sorted((d / "snapshots").glob("*_h.npy"))
    schedule = scenario["schedule"]
    steady = snaps[-1]
    if schedule.get("drain_start_s") is not None:
        steady = snaps[int(schedule["drain_start_s"] // schedule["snapshot_interval_s"])]
    fields = {k: np.load(str(steady).replace("_h.npy", f"_{k}.npy")) for k in ("h", "u", "v", "static")}
    return scenario, result, fields


def extent(scenario):
    dom = scenario["domain"]
    return [0.0, dom["length_m"], -dom["width_m"] / 2, dom["width_m"] / 2]


def block(scenario):
    return next(o for o in scenario["obstacles"] if o["type"] == "rectangle")


def thickness_figure(prefix, runs, what="Steady thickness"):
    fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs) + 1.2, 4.4), squeeze=False)
    vmax = max(f["h"].max() for _, (_, _, f) in runs) * 1e3
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_under("#c9b3ef")
    for ax, (label, (scenario, result, f)) in zip(axes[0], runs):
        ob = block(scenario)
        x0, x1, y0, y1 = extent(scenario)
        ny, nx = f["h"].shape
        x = (np.arange(nx) + 0.5) * (x1 - x0) / nx
        y = y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny
        h_mm = np.ma.masked_where(f["h"] <= 0, f["h"] * 1e3)
        im = ax.imshow(h_mm, origin="lower", extent=[x0, x1, y0, y1], cmap=cmap,
                       vmin=GRAIN_DIAMETER_M * 1e3, vmax=vmax, interpolation="nearest")
        ax.contour(x, y, f["h"] * 1e3, levels=np.arange(1, vmax, 1.0), colors="k", linewidths=0.3)
        ax.contour(x, y, f["static"], levels=[0.5], colors="w", linewidths=1.0)
        ax.add_patch(Rectangle((ob["front_x_m"], ob["center_y_m"] - ob["width_m"] / 2),
                               ob["length_m"], ob["width_m"], facecolor="0.55", edgecolor="k"))
        ax.set_xlim(ob["front_x_m"] - 0.2, ob["front_x_m"] + 0.3)
        ax.set_ylim(-0.15, 0.15)
        ax.set_aspect("equal")
        ax.set_xlabel("x downslope (m)")
        steady = result["steady"]
        dz = steady["dead_zone_length_m"]
        vac = steady["vacuum_length_m"]
        ax.set_title(f"{label}\nL_dz {dz * 100:.2f} cm, vacuum {vac * 100:.1f} cm"
                     if dz and vac and what.startswith("Steady") else label, fontsize=9)
    axes[0][0].set_ylabel("y across (m)")
    bar = fig.colorbar(im, ax=axes[0].tolist(), extend="min", shrink=0.85)
    bar.set_label("thickness h (mm); light purple: grain-free (h < d)")
    s0 = runs[0][1][0]
    fig.suptitle(f"{what}, ζ = {s0['slope_deg']}°, Fr = {s0['inflow']['froude']}: "
                 "contours every 1 mm, static region outlined white, block grey", fontsize=10)
    fig.savefig(f"{prefix}_thickness.png", dpi=130, bbox_inches="tight")
    plt.close(fig)


def centreline_figure(prefix, runs):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for label, (scenario, result, f) in runs:
        ob = block(scenario)
        x0, x1, _, _ = extent(scenario)
        ny, nx = f["h"].shape
        x = (np.arange(nx) + 0.5) * (x1 - x0) / nx - ob["front_x_m"]
        j = ny // 2
        h, u, v = f["h"][j], f["u"][j], f["v"][j]
        speed = np.hypot(u, v)
        g_cos = GRAVITY * np.cos(np.radians(scenario["slope_deg"]))
        fr = speed / np.sqrt(g_cos * np.maximum(h, 1e-9))
        ahead = x < 0
        axes[0].plot(x[ahead], h[ahead] * 1e3, label=label, lw=1.2)
        axes[1].plot(x[ahead], speed[ahead], lw=1.2)
        axes[2].plot(x[ahead], fr[ahead], lw=1.2)
    theory = runs[0][1][1]["theory"]
    axes[0].axhline(theory["stagnation_thickness_m"] * 1e3, color="k", ls="--", lw=0.8,
                    label="(7.16) stagnation thickness")
    for ax in axes:
        ax.axvline(-theory["dead_zone_length_m"], color="0.4", ls=":", lw=1.0)
    axes[0].plot([], [], color="0.4", ls=":", label="(7.23) dead-zone tip")
    axes[2].axhline(1.0, color="k", lw=0.5)
    axes[0].set_ylabel("h (mm)")
    axes[1].set_ylabel("|u| (m/s)")
    axes[2].set_ylabel("Fr")
    axes[2].set_xlabel("x − x_face (m), centre line ahead of the block")
    axes[2].set_xlim(-max(0.15, 2.2 * theory["dead_zone_length_m"]), 0.0)
    axes[0].legend(fontsize=8)
    s0 = runs[0][1][0]
    fig.suptitle(f"Centre line, ζ = {s0['slope_deg']}°, Fr = {s0['inflow']['froude']}", fontsize=10)
    fig.savefig(f"{prefix}_centreline.png", dpi=130, bbox_inches="tight")
    plt.close(fig)


def main():
    prefix = sys.argv[1]
    runs = [(a.split("=", 1)[0], load(a.split("=", 1)[1])) for a in sys.argv[2:]]
    thickness_figure(prefix, runs)
    centreline_figure(prefix, runs)


if __name__ == "__main__":
    main()
