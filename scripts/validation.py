#!/usr/bin/env python3
"""Regenerates docs/validation.md: the paper's supercritical and subcritical cases at several
grid resolutions, simulated values beside the theory of sections 7-8 and the paper's numbers,
grid convergence of the dead-zone length, and pictures of the steady thickness and the deposit.

Usage: python3 scripts/validation.py [--resolutions 300x90,600x180,1200x360] [--threads 2] [--reuse]
                                    [--binary target/release/chuteflow]
The tables and pictures of the two cases are generated; everything from the line
`<!-- hand-written below -->` on (loads, time step, face fluxes, findings) is kept as it is.
Only the Python standard library is needed; the pictures are the solver's own PNG output
(obstacle grey, grain-free purple, as in figures 10 and 15 of the paper).
"""
import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

from head_budget import budget

ROOT = Path(__file__).resolve().parent.parent
RUNS = ROOT / "runs" / "validation"
DOCS = ROOT / "docs"

# The paper's cases (sections 5 and 6). The schedule is shortened: the flow is steady by
# t ~ 8 s (paper section 5), so drainage starts at 15 s instead of 45 s and the deposit is read
# at 25 s (stop_when_static ends the run earlier once everything is at rest).
CASES = {
    "supercritical": {"slope_deg": 35.0, "inflow": {"froude": 2.35}},
    "subcritical": {"slope_deg": 32.0, "inflow": {"froude": 0.77}},
}
DRAIN_START_S = 15.0
HAND_WRITTEN = "<!-- hand-written below -->"
END_S = 25.0
SNAPSHOT_S = 5.0

# Numbers the paper states in its text (section 2.1 and figure 21); others are only in figures.
PAPER = {
    "supercritical": {"h_stop_m": None},
    "subcritical": {"h_stop_m": 1.68e-3, "stagnation_thickness_m": 5.6e-3, "effective_width_m": 9.4e-2},
}


def scenario(case, nx, ny):
    s = {
        "name": f"{case} {nx}x{ny}",
        "material": {"preset": "masonry_sand"},
        "domain": {"length_m": 2.0, "width_m": 0.6, "cells_x": nx, "cells_y": ny},
        "obstacles": [{"type": "rectangle", "front_x_m": 0.7, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08}],
        "schedule": {"end_time_s": END_S, "drain_start_s": DRAIN_START_S, "drain_duration_s": 0.5,
                     "snapshot_interval_s": SNAPSHOT_S, "stop_when_static": True},
        "initial": {"type": "precursor"},
        "numerics": {"max_time_step_s": None},
    }
    s.update(CASES[case])
    return s


def run(binary, case, nx, ny, threads, reuse=False):
    out = RUNS / f"{case}_{nx}x{ny}"
    if reuse and (out / "result.json").exists():
        result = json.loads((out / "result.json").read_text())
        result["_out"] = out
        return result
    out.mkdir(parents=True, exist_ok=True)
    path = out / "scenario.json"
    path.write_text(json.dumps(scenario(case, nx, ny), indent=2))
    t0 = time.time()
    subprocess.run([str(binary), "run", str(path), "--out", str(out), "--threads", str(threads)], check=True)
    result = json.loads((out / "result.json").read_text())
    result["_wall_s"] = time.time() - t0
    result["_out"] = out
    return result


def mm(x):
    return "—" if x is None else f"{1e3 * x:.2f}"


def cm(x):
    return "—" if x is None else f"{1e2 * x:.1f}"


def pct(sim, ref):
    if sim is None or ref in (None, 0):
        return "—"
    return f"{100 * (sim / ref - 1):+.0f} %"


def figures(case, out, nx, ny):
    """The fine run's steady and deposit thickness around the block (scripts/flux_figures.py:
    axes in metres, colour bar, contours, static outline, block grey), or without numpy and
    matplotlib the solver's bare one-pixel-per-cell PNGs."""
    lines = []
    try:
        import flux_figures
    except ImportError:
        flux_figures = None
    for name in ("steady", "deposit"):
        dst = DOCS / "img" / f"{case}_{name}_h.png"
        if flux_figures:
            run = (f"{nx} × {ny} cells", flux_figures.load(out, deposit=name == "deposit"))
            what = "Steady thickness" if name == "steady" else "Deposit thickness"
            flux_figures.thickness_figure(str(dst).removesuffix("_h.png"), [run], what)
            Path(str(dst).removesuffix("_h.png") + "_thickness.png").replace(dst)
        else:
            src = out / ("deposit_h.png" if name == "deposit" else f"snapshots/{int(DRAIN_START_S / SNAPSHOT_S):04}_h.png")
            shutil.copy(src, dst)
        lines += ["", f"![{case} {name} thickness](img/{dst.name})"]
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--resolutions", default="300x90,600x180,1200x360")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--binary", help="use this chuteflow binary instead of building one")
    ap.add_argument("--reuse", action="store_true",
                    help="rebuild the report from existing runs/validation results instead of rerunning")
    args = ap.parse_args()
    res = [tuple(int(v) for v in r.split("x")) for r in args.resolutions.split(",")]
    if not args.reuse and not args.binary:
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    binary = Path(args.binary) if args.binary else ROOT / "target" / "release" / "chuteflow"
    results = {case: [run(binary, case, nx, ny, args.threads, args.reuse) for nx, ny in res] for case in CASES}

    (DOCS / "img").mkdir(parents=True, exist_ok=True)
    lines = ["# Validation report", "",
             "Generated by `python3 scripts/validation.py --resolutions " + args.resolutions + "`.",
             "The paper's supercritical (35°, Fr 2.35) and subcritical (32°, Fr 0.77) cases on the "
             "paper's 2 m × 0.6 m plane with the 3 × 8 cm block (front face at x = 0.7 m), masonry "
             "sand, precursor start, CFL 0.25 with CFL-limited steps (`max_time_step_s: null`), the "
             "paper's Kurganov–Tadmor face flux (the default; the contact-preserving central-upwind "
             "flux beside it in \"Face fluxes\" below). "
             f"Drainage starts at {DRAIN_START_S:.0f} s (the paper: 45 s; the flow is steady after "
             "about 8 s) and the run ends when everything is static or at "
             f"{END_S:.0f} s. Steady values are read just before drainage.", "",
             "Companion studies (issue 13): [docs/collapse.md](collapse.md) reproduces figure 20(b)'s "
             "dead-zone collapse and figure 22's vacuum scaling over 21 cases at 3.33 and 1.67 mm (three at "
             "0.83 mm, all with the Kurganov–Tadmor flux): L/(7.23) = 0.94 ± 0.13 at 1.67 mm (0.80 ± 0.12 at "
             "3.33 mm), vacuum/(8.8) = 0.94 ± 0.10 for Fr > 1 and 1.59 ± 0.19 at Fr 0.77. "
             "[docs/deposit.md](deposit.md) explains the deposit: the deposition wave leaves h0/(1 + Fr0), "
             "not h_stop. \"Face fluxes\" below compares the fluxes at 3.33, 1.67 and 0.83 mm, with the "
             "grid convergence index.", ""]
    for case, rs in results.items():
        fine = rs[-1]
        th, st, dep, mb = fine["theory"], fine["steady"] or {}, fine["deposit"], fine["mass_balance"]
        paper = PAPER[case]
        nx, ny = res[-1]
        lines += [f"## {case.capitalize()} case ({nx} × {ny} cells, the finest run here)", "",
                  "| quantity | simulated | theory | paper | sim vs theory |", "|---|---|---|---|---|",
                  f"| dead-zone length (cm), (7.23) | {cm(st.get('dead_zone_length_m'))} | {cm(th['dead_zone_length_m'])} | — | {pct(st.get('dead_zone_length_m'), th['dead_zone_length_m'])} |",
                  f"| vacuum length, steady (cm), (8.8) | {cm(st.get('vacuum_length_m'))} | {cm(th['vacuum_length_m'])} | — | {pct(st.get('vacuum_length_m'), th['vacuum_length_m'])} |",
                  f"| vacuum length, deposit (cm) | {cm(dep.get('vacuum_length_m'))} | — | — | — |",
                  f"| stagnation thickness (mm), (7.16) | {mm(st.get('stagnation_thickness_m'))} | {mm(th['stagnation_thickness_m'])} | {mm(paper.get('stagnation_thickness_m'))} | {pct(st.get('stagnation_thickness_m'), th['stagnation_thickness_m'])} |",
                  f"| corner thickness (mm), ≈ h_stag | {mm(st.get('corner_thickness_m'))} | {mm(th['stagnation_thickness_m'])} | — | {pct(st.get('corner_thickness_m'), th['stagnation_thickness_m'])} |",
                  f"| bow-shock standoff (cm) | {cm(st.get('bow_shock_standoff_m'))} | — | — | — |",
                  f"| shock thickness h1 (mm), (7.14) | — | {mm(th.get('shock_thickness_m'))} | — | — |",
                  f"| far-field deposit (mm) vs h_stop | {mm(dep.get('far_field_thickness_m'))} | {mm(th['h_stop_m'])} | {mm(paper.get('h_stop_m'))} | {pct(dep.get('far_field_thickness_m'), th['h_stop_m'])} |",
                  f"| deposit pile length (cm) | {cm(dep.get('pile_length_m'))} | — | — | — |",
                  f"| mass-balance relative error | {mb['relative_error']:.2e} | 0 | — | — |",
                  "", f"Run: {fine['run']['steps']} steps, {fine['run']['wall_time_s']:.0f} s wall time, "
                  f"{fine['run']['cell_steps_per_s'] / 1e6:.0f} M cell-steps/s on {fine['run']['threads']} threads; "
                  f"ended at t = {fine['run']['simulated_time_s']:.1f} s.", "",
                  "Grid convergence:", "", "| cells | dx (mm) | dead zone (cm) | vacuum (cm) | h_stag (mm) | far-field deposit (mm) | mass error |",
                  "|---|---|---|---|---|---|---|"]
        for (nx_, ny_), r in zip(res, rs):
            s = r["steady"] or {}
            lines.append(f"| {nx_} × {ny_} | {2000 / nx_:.2f} | {cm(s.get('dead_zone_length_m'))} | {cm(s.get('vacuum_length_m'))} | "
                         f"{mm(s.get('stagnation_thickness_m'))} | {mm(r['deposit'].get('far_field_thickness_m'))} | {r['mass_balance']['relative_error']:.1e} |")
        steady_index = int(DRAIN_START_S / SNAPSHOT_S)
        slope = CASES[case]["slope_deg"]
        lines += ["", "Centre-line head budget (7.15) of the steady state (`scripts/head_budget.py`): "
                  "head h + u²/(2g cos ζ) where the deceleration starts (behind the bow shock, or 30 cm "
                  "ahead of the face), plus ∫(tan ζ − μ(h, Fr)) dx from there to the dead-zone tip with "
                  "the friction law on the simulated h and Fr, against the simulated tip thickness. "
                  "(7.16) keeps only the first term.", "",
                  "| cells | head at start (mm) | + source (mm) | (7.15) at tip (mm) | simulated tip (mm) | (7.15) vs sim | (7.16) vs sim |",
                  "|---|---|---|---|---|---|---|"]
        for (nx_, ny_), r in zip(res, rs):
            b = budget(r["_out"], slope, steady_index)
            lines.append(f"| {nx_} × {ny_} | {mm(b['head_start_m'])} | {mm(b['source_m'])} | {mm(b['with_source_m'])} | "
                         f"{mm(b['tip_thickness_m'])} | {pct(b['with_source_m'], b['tip_thickness_m'])} | "
                         f"{pct(b['theory_m'], b['tip_thickness_m'])} |")
        lines += figures(case, fine["_out"], nx, ny)
        lines.append("")
    # The rest is written by hand from the numbers above; keep it across regenerations.
    report = DOCS / "validation.md"
    old = report.read_text() if report.exists() else ""
    if HAND_WRITTEN in old:
        lines += [old[old.index(HAND_WRITTEN):].rstrip()]
    report.write_text("\n".join(lines) + "\n")
    print("wrote", DOCS / "validation.md")


if __name__ == "__main__":
    sys.exit(main())
