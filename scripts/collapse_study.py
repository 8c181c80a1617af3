#!/usr/bin/env python3
"""The dead-zone collapse (paper figure 20(b), eq. 7.23) and vacuum-length scaling (figure 22,
eq. 8.8) over slope, Froude number and obstacle width: writes the study, runs nothing itself,
and draws the figures of docs/collapse.md from the `chuteflow study` output directories.

  python3 scripts/collapse_study.py gen --per-m 600 --out examples/studies/collapse.json
  python3 scripts/collapse_study.py gen --per-m 300 --out /work/runs/collapse/collapse_3mm.json
  python3 scripts/collapse_study.py gen --per-m 1200 --only 4,9 --out /work/runs/collapse/collapse_08mm.json
  chuteflow study STUDY.json --out DIR --threads 1           # one directory per grid
  python3 scripts/collapse_study.py report DIR_3mm DIR_1.7mm [DIR_0.8mm[+DIR2_0.8mm]] --main 1 --img docs/img

`gen` needs the theory values of each case (h0, u0, (7.23), (8.8)) to size its domain and run
time; they are read from a dry pass (`--theory DIR`: the output of the same cases run for 0.01 s
on a 40 x 12 grid, written with `gen --dry`), so the sizing uses the solver's own theory.

Domain and time per case (all lengths in m; w the block width, L (7.23), x_v (8.8)):
  block front  x_f = 0.2 + 2 L + 5 h_stag  (rounded up to 0.05): room for the dead zone and the
               bow shock ahead of it;
  length       x_f + 0.03 + 0.2 + 2 x_v  (rounded up to 0.05): the simulated vacuum is up to
               1.8 x (8.8) at low Fr;
  width        w + 0.4: 0.2 m of free plane either side of the block;
  end time     1.6 (x_f + 0.03 + 2 x_v) / u0 + 6 s: the front travels at about 0.8 u0 and the
               vacuum closes and settles a few seconds after the front has passed its tip
               (checked with `chuteflow run` time series, docs/collapse.md).
Inflow on throughout (no drainage): the steady values are read at the end time.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

# (slope deg, Froude number, block width m). Block 1: slope x Fr at w = 8 cm; block 2: width.
CASES = [
    (32.0, 0.77, 0.08), (32.0, 1.5, 0.08), (32.0, 2.35, 0.08), (32.0, 3.5, 0.08),
    (33.5, 0.77, 0.08), (33.5, 1.5, 0.08), (33.5, 2.35, 0.08), (33.5, 3.5, 0.08),
    (35.0, 0.77, 0.08), (35.0, 1.5, 0.08), (35.0, 2.35, 0.08), (35.0, 3.5, 0.08),
    (37.0, 1.5, 0.08), (37.0, 2.35, 0.08), (37.0, 3.5, 0.08),
    (32.0, 0.77, 0.05), (32.0, 0.77, 0.11), (32.0, 2.35, 0.05), (32.0, 2.35, 0.11),
    (35.0, 2.35, 0.05), (35.0, 2.35, 0.11),
]

BASE = {
    "material": {"preset": "masonry_sand"},
    "schedule": {"end_time_s": 10.0, "drain_start_s": None, "snapshot_interval_s": 1.0,
                 "stop_when_static": False},
    "initial": {"type": "precursor"},
    "numerics": {"cfl": 0.25, "max_time_step_s": None, "precursor_thickness_m": 1e-4,
                 "limiter_theta": 1.5},
}


def up(x, step=0.05):
    return round(math.ceil(x / step - 1e-9) * step, 4)


def base(front=0.7, w=0.08, domain=None):
    b = json.loads(json.dumps(BASE))
    b["slope_deg"] = 35.0
    b["inflow"] = {"froude": 2.35}
    b["domain"] = domain or {"length_m": 2.0, "width_m": 0.6, "cells_x": 40, "cells_y": 12}
    b["obstacles"] = [{"type": "rectangle", "front_x_m": front, "center_y_m": 0.0,
                       "length_m": 0.03, "width_m": w}]
    return b


def dry_study(cases):
    b = base()
    b["schedule"].update({"end_time_s": 0.01, "snapshot_interval_s": 0.01})
    return {"name": "collapse: theory dry pass", "base": b, "combine": "zip", "vary": [
        {"pointer": "/slope_deg", "values": [c[0] for c in cases]},
        {"pointer": "/inflow/froude", "values": [c[1] for c in cases]},
        {"pointer": "/obstacles/0/width_m", "values": [c[2] for c in cases]}]}


def sizing(theory, inflow, w):
    L, xv, hs, u0 = (theory["dead_zone_length_m"], theory["vacuum_length_m"],
                     theory["stagnation_thickness_m"], inflow["velocity_m_s"])
    front = up(0.2 + 2 * L + 5 * hs)
    length = up(front + 0.03 + 0.2 + 2.0 * xv)
    width = round(w + 0.4, 4)
    end = math.ceil(1.6 * (front + 0.03 + 2.0 * xv) / u0 + 6.0)
    return front, length, width, float(end)


def study(cases, theories, per_m, name):
    dx = 1.0 / per_m
    fronts, domains, ends = [], [], []
    for (_, _, w), (th, inf) in zip(cases, theories):
        front, length, width, end = sizing(th, inf, w)
        nx, ny = round(length / dx), round(width / dx)
        fronts.append(front)
        domains.append({"length_m": length, "width_m": width, "cells_x": nx, "cells_y": ny})
        ends.append(end)
    b = base(domain=domains[0])
    return {"name": name, "base": b, "combine": "zip", "vary": [
        {"pointer": "/slope_deg", "values": [c[0] for c in cases]},
        {"pointer": "/inflow/froude", "values": [c[1] for c in cases]},
        {"pointer": "/obstacles/0/width_m", "values": [c[2] for c in cases]},
        {"pointer": "/obstacles/0/front_x_m", "values": fronts},
        {"pointer": "/domain", "values": domains},
        {"pointer": "/schedule/end_time_s", "values": ends}]}


def gen(args):
    idx = [int(i) for i in args.only.split(",")] if args.only else list(range(len(CASES)))
    cases = [CASES[i] for i in idx]
    if args.dry:
        Path(args.out).write_text(json.dumps(dry_study(cases), indent=2) + "\n")
        return
    members = sorted(Path(args.theory, "members").iterdir())
    res = [json.loads((m / "result.json").read_text()) for m in members]
    theories = [(res[i]["theory"], res[i]["inflow"]) for i in idx]
    dx = 1e3 / args.per_m
    name = (f"dead-zone collapse (7.23) and vacuum length (8.8): {len(cases)} cases of slope, Fr "
            f"and block width, {dx:.2f} mm cells")
    s = study(cases, theories, args.per_m, name)
    text = json.dumps(s, indent=2)
    # keep the short lists on one line each
    Path(args.out).write_text(compact(s) + "\n")
    cost = 0.0
    for d, e, (th, inf) in zip(s["vary"][4]["values"], s["vary"][5]["values"], theories):
        hmax = max(th["stagnation_thickness_m"], th["inflow_thickness_m"])
        speed = inf["velocity_m_s"] + math.sqrt(9.81 * hmax)
        cost += d["cells_x"] * d["cells_y"] * e / (0.25 * dx / 1e3 / speed)
    print(f"wrote {args.out}: {len(cases)} members, ~{cost:.3g} cell-steps "
          f"(~{cost / 4e7 / 60:.1f} min at 40 M cell-steps/s)")
    del text


def compact(s):
    lines = ["{", f'  "name": {json.dumps(s["name"], ensure_ascii=False)},',
             f'  "base": {json.dumps(s["base"])},', f'  "combine": "zip",', '  "vary": [']
    for k, v in enumerate(s["vary"]):
        if v["pointer"] == "/domain":
            vals = ",\n      ".join(json.dumps(x) for x in v["values"])
            body = f'{{"pointer": "/domain", "values": [\n      {vals}]}}'
        else:
            body = json.dumps(v)
        lines.append("    " + body + ("," if k < len(s["vary"]) - 1 else ""))
    lines += ["  ]", "}"]
    return "\n".join(lines)


def zip_member(study, k):
    """Member k of the zip study `study` (parsed JSON): its base with every varied pointer
    set to its k-th value."""
    sc = json.loads(json.dumps(study["base"]))
    for v in study["vary"]:
        parts = v["pointer"].strip("/").split("/")
        node = sc
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        last = parts[-1]
        val = v["values"][k]
        if isinstance(node, list):
            node[int(last)] = val
        else:
            node[last] = val
    return sc


def member(args):
    """Member k of a zip study as a scenario for `chuteflow run` (which also writes the time
    series the steadiness check needs), optionally with a different end time or domain."""
    sc = zip_member(json.loads(Path(args.study).read_text()), args.k)
    if args.end:
        sc["schedule"]["end_time_s"] = args.end
    if args.full_domain:
        # the paper's plane: 2 m x 0.6 m, block front at 0.7 m, same cell size
        dx = sc["domain"]["length_m"] / sc["domain"]["cells_x"]
        sc["domain"] = {"length_m": 2.0, "width_m": 0.6, "cells_x": round(2.0 / dx), "cells_y": round(0.6 / dx)}
        sc["obstacles"][0]["front_x_m"] = 0.7
    sc["name"] = f"collapse member {args.k}" + (" (paper domain)" if args.full_domain else "")
    Path(args.out).write_text(json.dumps(sc, indent=2) + "\n")


# ---------------------------------------------------------------- report


def load(spec):
    """Rows of one or more study output directories (joined with '+': one grid, two studies)."""
    return [r for d in spec.split("+") for r in load_one(d)]


def load_one(d):
    d = Path(d)
    rows = list(csv.DictReader(open(d / "results.csv")))
    out = []
    for r in rows:
        res = json.loads((d / "members" / f"{int(r['index']):04}" / "result.json").read_text())
        st, th = res["steady"] or {}, res["theory"]
        out.append({
            "slope": float(r["/slope_deg"]), "fr": float(r["/inflow/froude"]),
            "w": float(r["/obstacles/0/width_m"]), "front": float(r["/obstacles/0/front_x_m"]),
            "dom": json.loads(r["/domain"]) if r["/domain"].startswith("{") else None,
            "end": float(r["/schedule/end_time_s"]),
            "h0": res["inflow"]["thickness_m"], "u0": res["inflow"]["velocity_m_s"],
            "L": st.get("dead_zone_length_m"), "Ls": st.get("exactly_static_dead_zone_length_m"),
            "Lth": th["dead_zone_length_m"], "xv": st.get("vacuum_length_m"),
            "closed": st.get("vacuum_closed"), "xvth": th["vacuum_length_m"],
            "hs": st.get("stagnation_thickness_m"), "hsth": th["stagnation_thickness_m"],
            "shock": st.get("bow_shock_standoff_m"), "wall": res["run"]["wall_time_s"],
            "steps": res["run"]["steps"], "cells": res["run"]["cells"],
            "mass": res["mass_balance"]["relative_error"],
            # share of (7.23) that lies downstream of the origin: X_max / (X_max - X_min)
            "xshare": th["dead_zone_x_max_m"] / (th["dead_zone_x_max_m"] - th["dead_zone_x_min_m"]),
        })
    return out


def stats(x):
    x = [v for v in x if v is not None]
    n = len(x)
    if n == 0:
        return 0, float("nan"), float("nan"), float("nan"), float("nan")
    m = sum(x) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1)) if n > 1 else 0.0
    return n, m, sd, min(x), max(x)


def key(r):
    return (r["slope"], r["fr"], r["w"])


def report(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    sets = [load(d) for d in args.dirs]
    labels = args.labels.split(",") if args.labels else [Path(d).name for d in args.dirs]
    img = Path(args.img)
    img.mkdir(parents=True, exist_ok=True)
    main = sets[args.main]
    slopes = sorted({r["slope"] for r in main})
    cmap = plt.get_cmap("viridis")
    scol = {s: cmap(i / max(1, len(slopes) - 1) * 0.9) for i, s in enumerate(slopes)}
    marker = {0.05: "v", 0.08: "o", 0.11: "s"}
    frs = sorted({r["fr"] for r in main})
    fnorm = matplotlib.colors.Normalize(min(frs), max(frs))

    # -- markdown tables
    out = []
    out.append("| # | ζ (°) | Fr | w (cm) | h0 (mm) | u0 (m/s) | domain L × W (m), cells | block front (m) | end (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    for i, r in enumerate(main):
        d = r["dom"]
        out.append(f"| {i} | {r['slope']:g} | {r['fr']:g} | {100 * r['w']:g} | {1e3 * r['h0']:.2f} | "
                   f"{r['u0']:.3f} | {d['length_m']:g} × {d['width_m']:g}, {d['cells_x']} × {d['cells_y']} | "
                   f"{r['front']:g} | {r['end']:g} |")
    out.append("")
    head = "| # | ζ | Fr | w (cm) | (7.23) (cm) | " + " | ".join(f"L {l} (cm) | ratio" for l in labels) + \
        f" | L static {labels[args.main]} (cm) | (8.8) (cm) | " + " | ".join(f"x_v {l} (cm) | ratio" for l in labels) + " |"
    out.append(head)
    out.append("|" + "---|" * (head.count("|") - 1))
    index = [{key(r): r for r in s} for s in sets]
    for i, r in enumerate(main):
        cells = [f"{i}", f"{r['slope']:g}", f"{r['fr']:g}", f"{100 * r['w']:g}", f"{100 * r['Lth']:.1f}"]
        for ix in index:
            q = ix.get(key(r))
            if q and q["L"] is not None:
                cells += [f"{100 * q['L']:.1f}", f"{q['L'] / q['Lth']:.2f}"]
            else:
                cells += ["—", "—"]
        cells += [f"{100 * r['Ls']:.1f}" if r["Ls"] is not None else "—", f"{100 * r['xvth']:.1f}"]
        for ix in index:
            q = ix.get(key(r))
            if q and q["xv"] is not None:
                cells += [f"{100 * q['xv']:.1f}" + ("" if q["closed"] else " (open)"), f"{q['xv'] / q['xvth']:.2f}"]
            else:
                cells += ["—", "—"]
        out.append("| " + " | ".join(cells) + " |")
    out.append("")
    out.append("| grid | n | L/(7.23) mean | sd | min | max | x_v/(8.8) mean | sd | min | max | x_v/(8.8) Fr<1 | Fr>1 | wall (s) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for l, s in zip(labels, sets):
        a = stats([r["L"] / r["Lth"] for r in s if r["L"] is not None])
        b = stats([r["xv"] / r["xvth"] for r in s if r["xv"] is not None])
        lo = stats([r["xv"] / r["xvth"] for r in s if r["xv"] is not None and r["fr"] < 1])
        hi = stats([r["xv"] / r["xvth"] for r in s if r["xv"] is not None and r["fr"] > 1])
        out.append(f"| {l} | {a[0]} | {a[1]:.3f} | {a[2]:.3f} | {a[3]:.2f} | {a[4]:.2f} | {b[1]:.3f} | "
                   f"{b[2]:.3f} | {b[3]:.2f} | {b[4]:.2f} | {lo[1]:.2f} | {hi[1]:.2f} | "
                   f"{sum(r['wall'] for r in s):.0f} |")
    # same-case comparison with the main set
    for l, s in zip(labels, sets):
        common = [(index[args.main][key(r)], r) for r in s if key(r) in index[args.main]]
        if s is main or not common:
            continue
        a = stats([q["L"] / q["Lth"] for q, _ in common])
        b = stats([r["L"] / r["Lth"] for _, r in common])
        c = stats([q["xv"] / q["xvth"] for q, _ in common])
        e = stats([r["xv"] / r["xvth"] for _, r in common])
        out.append("")
        out.append(f"Cases common to {labels[args.main]} and {l} ({len(common)}): L/(7.23) {a[1]:.3f} → "
                   f"{b[1]:.3f}, x_v/(8.8) {c[1]:.3f} → {e[1]:.3f}")
    # checks
    out.append("")
    for l, s in zip(labels, sets):
        worst = max(abs(r["mass"]) for r in s)
        room = min(r["front"] - (r["shock"] or 0) for r in s)
        tail = min((r["dom"]["length_m"] - r["front"] - 0.03 - (r["xv"] or 0)) for r in s if r["dom"])
        out.append(f"{l}: largest |mass error| {worst:.1e}; least room upstream of the bow shock "
                   f"{room:.2f} m; least plane beyond the vacuum tip {tail:.2f} m; open vacua "
                   f"{sum(1 for r in s if not r['closed'])}")
    Path(args.table).write_text("\n".join(out) + "\n")
    print("\n".join(out))

    # -- figure 20(b): dead-zone collapse
    fig, axes = plt.subplots(1, len(sets), figsize=(max(7.0, 5.4 * len(sets)), 6.0), squeeze=False)
    lim = 1.15 * max(max(r["Lth"] for r in main), max(max(r["L"] or 0 for r in s) for s in sets))
    for ax, l, s in zip(axes[0], labels, sets):
        ax.plot([0, 100 * lim], [0, 100 * lim], "k-", lw=1, label="(7.23): L = L_theory")
        for r in s:
            if r["L"] is None:
                continue
            sub = r["fr"] < 1
            ax.scatter(100 * r["Lth"], 100 * r["L"], marker=marker.get(r["w"], "o"), s=50, zorder=3,
                       facecolors="none" if sub else scol[r["slope"]],
                       edgecolors=scol[r["slope"]] if sub else "k", linewidths=1.6 if sub else 0.5)
        rat = stats([r["L"] / r["Lth"] for r in s if r["L"] is not None])
        ax.set_title(f"{l}: L / (7.23) = {rat[1]:.2f} ± {rat[2]:.2f} (n = {rat[0]})", fontsize=10)
        ax.set_xlim(0, 100 * lim)
        ax.set_ylim(0, 100 * lim)
        ax.set_aspect("equal")
        ax.set_xlabel("dead-zone length, theory (7.23) (cm)")
        ax.set_ylabel("dead-zone length, simulated (cm)")
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], color="k", lw=1, label="theory (7.23), y = x")]
    handles += [Line2D([], [], ls="", marker="o", color=scol[z], markeredgecolor="k", label=f"ζ = {z:g}°") for z in slopes]
    handles += [Line2D([], [], ls="", marker=m, color="grey", markeredgecolor="k", label=f"w = {100 * w:g} cm") for w, m in marker.items()]
    handles += [Line2D([], [], ls="", marker="o", color="w", markeredgecolor="k", label="Fr < 1: open, edge in the slope colour")]
    axes[0][-1].legend(handles=handles, fontsize=8, loc="lower right")
    fig.suptitle("Dead-zone length: simulated against theory (7.23) (paper fig. 20(b))")
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(img / "collapse_dead_zone.png", dpi=110, bbox_inches="tight")
    plt.close(fig)

    # -- figure 22: vacuum length against (8.8) and against the paper's empirical scaling
    good = [r for r in main if r["xv"] is not None]
    # the paper's inset: keep w^2/h0, put Fr^(-1/4) in place of mu; one constant c fitted
    # (least squares on the logarithm): x_v = c w^2 / h0 Fr^(-1/4)
    emp = lambda r: r["w"] ** 2 / r["h0"] * r["fr"] ** -0.25
    c = math.exp(sum(math.log(r["xv"] / emp(r)) for r in good) / len(good))
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.0))
    mk = lambda r: marker.get(r["w"], "o")
    for ax, xf, xl, ttl in [
            (axes[0], lambda r: r["xvth"], "vacuum length, theory (8.8) μ w² / (4 η0² h0) (cm)",
             "x_v / (8.8) = {m:.2f} ± {s:.2f}, log sd {ls:.2f}"),
            (axes[1], lambda r: c * emp(r), f"empirical scaling {c:.3f} w² / h0 · Fr^(-1/4) (cm)",
             "x_v / fit = {m:.2f} ± {s:.2f}, log sd {ls:.2f}")]:
        lim = 1.1 * max(max(r["xv"] for r in good), max(xf(r) for r in good))
        ax.plot([0, 100 * lim], [0, 100 * lim], "k-", lw=1)
        for r in good:
            sc = ax.scatter(100 * xf(r), 100 * r["xv"], c=[r["fr"]], cmap="plasma", norm=fnorm, marker=mk(r),
                            edgecolor="k", linewidth=0.5, s=55, zorder=3)
        q = [r["xv"] / xf(r) for r in good]
        st = stats(q)
        ls = stats([math.log(v) for v in q])[2]
        ax.set_xlim(0, 100 * lim)
        ax.set_ylim(0, 100 * lim)
        ax.set_aspect("equal")
        ax.set_xlabel(xl)
        ax.set_ylabel("vacuum length, simulated (cm)")
        ax.set_title(ttl.format(m=st[1], s=st[2], ls=ls), fontsize=10)
        ax.grid(alpha=0.3)
        fig.colorbar(sc, ax=ax, label="inflow Froude number Fr (–)", shrink=0.85)
        ax.legend(handles=[Line2D([], [], color="k", lw=1, label="y = x")] +
                  [Line2D([], [], ls="", marker=m, color="grey", markeredgecolor="k", label=f"w = {100 * w:g} cm")
                   for w, m in marker.items()], fontsize=8, loc="upper left")
    ax = axes[2]
    for r in good:
        ax.scatter(r["fr"], r["xv"] / r["xvth"], color=scol[r["slope"]], marker=mk(r),
                   edgecolor="k", linewidth=0.5, s=55, zorder=3)
    ax.axhline(1, color="k", lw=1)
    ax.set_xlabel("inflow Froude number Fr (–)")
    ax.set_ylabel("simulated / (8.8) (–)")
    ax.set_title("ratio to (8.8) against Fr", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(handles=[Line2D([], [], color="k", lw=1, label="theory (8.8)")] +
              [Line2D([], [], ls="", marker="o", color=scol[z], markeredgecolor="k", label=f"ζ = {z:g}°") for z in slopes] +
              [Line2D([], [], ls="", marker=m, color="grey", markeredgecolor="k", label=f"w = {100 * w:g} cm")
               for w, m in marker.items()], fontsize=8)
    fig.suptitle(f"Vacuum length against theory (8.8) and the empirical Fr^(-1/4) scaling (paper fig. 22), {labels[args.main]}")
    fig.tight_layout()
    fig.savefig(img / "collapse_vacuum.png", dpi=100)
    plt.close(fig)
    print(f"empirical fit: x_v = {c:.4f} w^2/h0 Fr^-1/4; log sd vs (8.8) "
          f"{stats([math.log(r['xv'] / r['xvth']) for r in good])[2]:.3f}, vs fit "
          f"{stats([math.log(r['xv'] / (c * emp(r))) for r in good])[2]:.3f}")

    # -- vacuum against Fr (figure 22 by Fr), simulated and theory, per slope at w = 8 cm
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for z in slopes:
        rs = sorted([r for r in main if r["slope"] == z and r["w"] == 0.08], key=lambda r: r["fr"])
        ax.plot([r["fr"] for r in rs], [100 * r["xvth"] for r in rs], color=scol[z], lw=1, ls="--")
        ax.plot([r["fr"] for r in rs], [100 * (r["xv"] or float("nan")) for r in rs], color=scol[z],
                marker="o", markeredgecolor="k", lw=1.2, label=f"ζ = {z:g}°")
    ax.set_xlabel("inflow Froude number Fr (–)")
    ax.set_ylabel("vacuum length x_v (cm)")
    ax.set_title(f"Vacuum length against Fr, w = 8 cm ({labels[args.main]})\nsolid: simulated, dashed: theory (8.8)",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(img / "collapse_vacuum_froude.png", dpi=110)
    plt.close(fig)

    # -- the dead-zone ratio against the share of (7.23) that X_max (7.22) makes up
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    for k, (l, st) in enumerate(zip(labels, sets)):
        xs = [r["xshare"] for r in st if r["L"] is not None]
        ys = [r["L"] / r["Lth"] for r in st if r["L"] is not None]
        ax.plot(xs, ys, ls="", marker="os^"[k % 3], markeredgecolor="k", ms=7 - k, label=f"{l} cells")
    ax.axhline(1, color="k", lw=1, label="theory (7.23)")
    ax.set_xlabel("X_max / (X_max − X_min) of (7.21)–(7.22) (–)")
    ax.set_ylabel("dead-zone length, simulated / (7.23) (–)")
    ax.set_title("Dead-zone ratio against the share of (7.23) from X_max (7.22)\n"
                 "(large when h_stag is thick: high Fr, low slope, narrow block)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(img / "collapse_dead_zone_xmax.png", dpi=110)
    plt.close(fig)

    # -- grid shift: ratio per case on each grid
    if len(sets) > 1:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
        for ax, q, qt, name in [(axes[0], "L", "Lth", "dead-zone length / (7.23)"),
                                (axes[1], "xv", "xvth", "vacuum length / (8.8)")]:
            for k, (l, s) in enumerate(zip(labels, sets)):
                ix = {key(r): r for r in s}
                xs, ys = [], []
                for i, r in enumerate(main):
                    p = ix.get(key(r))
                    if p and p[q] is not None:
                        xs.append(i)
                        ys.append(p[q] / p[qt])
                ax.plot(xs, ys, ls="", marker="os^"[k % 3], label=l, markeredgecolor="k", ms=7 - k)
            ax.axhline(1, color="k", lw=1, label="theory")
            ax.set_xticks(range(len(main)))
            ax.set_xticklabels([f"{r['slope']:g}/{r['fr']:g}/{100 * r['w']:g}" for r in main], rotation=90, fontsize=7)
            ax.set_xlabel("case: ζ (°) / Fr / w (cm)")
            ax.set_ylabel(f"{name} (–)")
            ax.set_title(f"{name}, by grid", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(img / "collapse_grid.png", dpi=110)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("gen")
    g.add_argument("--per-m", type=int, default=600, help="cells per metre: 300, 600, 1200 for 3.33, 1.67, 0.83 mm")
    g.add_argument("--only", default="")
    g.add_argument("--dry", action="store_true")
    g.add_argument("--theory", default="/work/runs/collapse/dry_cases")
    g.add_argument("--out", required=True)
    m = sub.add_parser("member")
    m.add_argument("study")
    m.add_argument("k", type=int)
    m.add_argument("--end", type=float, default=0.0)
    m.add_argument("--full-domain", action="store_true")
    m.add_argument("--out", required=True)
    r = sub.add_parser("report")
    r.add_argument("dirs", nargs="+")
    r.add_argument("--labels", default="")
    r.add_argument("--main", type=int, default=-1)
    r.add_argument("--img", default="docs/img")
    r.add_argument("--table", default="/work/runs/collapse/tables.md")
    args = ap.parse_args()
    {"gen": gen, "member": member, "report": report}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
