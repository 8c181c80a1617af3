#!/usr/bin/env python3
"""Figures of a run's peak fields (issue 12) from `chuteflow run` output:

    python3 scripts/peak_figures.py OUT_DIR SCENARIO.json PREFIX

writes PREFIX_peak_h.png, PREFIX_peak_pressure.png: axes in metres (x downslope, y across),
colour bar with units, obstacle outlines, grain-free cells (never a grain diameter) in grey.
Needs numpy and matplotlib (a venv; not needed by the service or the tests).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402


def outline(ax, o):
    style = dict(fill=True, facecolor="0.35", edgecolor="k", linewidth=0.8)
    if o["type"] == "rectangle":
        y0 = o["center_y_m"] - o["width_m"] / 2
        ax.add_patch(Rectangle((o["front_x_m"], y0), o["length_m"], o["width_m"], **style))
    elif o["type"] == "circle":
        ax.add_patch(Circle((o["center_x_m"], o["center_y_m"]), o["radius_m"], **style))
    else:
        ax.add_patch(Polygon(o["vertices_m"], closed=True, **style))


def figure(values, scenario, title, label, path, grain):
    d = scenario["domain"]
    L, W = d["length_m"], d["width_m"]
    masked = np.ma.masked_where(values <= 0, values)
    fig, ax = plt.subplots(figsize=(9, 9 * W / L + 1.2), dpi=120)
    ax.set_facecolor("0.85")
    im = ax.imshow(masked, origin="lower", extent=(0, L, -W / 2, W / 2), cmap="viridis",
                   interpolation="nearest")
    for o in scenario.get("obstacles", []):
        outline(ax, o)
    ax.set_xlabel("x downslope (m)")
    ax.set_ylabel("y across (m)")
    ax.set_title(title)
    fig.colorbar(im, ax=ax, label=label, shrink=0.9)
    fig.tight_layout()
    fig.savefig(path)
    print(path)


def main():
    out, scenario_path, prefix = sys.argv[1:4]
    scenario = json.load(open(scenario_path))
    grain = 0.35e-3
    h = np.load(f"{out}/peak_h.npy")
    p = np.load(f"{out}/peak_pressure.npy")
    name = scenario.get("name", "").split(" (")[0]
    figure(np.where(h >= grain, h * 1e3, 0), scenario, f"peak flow thickness — {name}",
           "peak thickness h (mm); grey: never a grain diameter", f"{prefix}_peak_h.png", grain)
    figure(p, scenario, f"peak dynamic pressure ρ|u|² — {name}", "peak pressure (Pa)",
           f"{prefix}_peak_pressure.png", grain)


if __name__ == "__main__":
    main()
