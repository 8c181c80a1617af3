#!/usr/bin/env python3
"""Face fluxes against grid refinement (issue 13): the paper's two cases on the collapse
study's reduced planes (docs/collapse.md: they give the paper plane's values to 0.1 %), at
3.33, 1.67 and 0.83 mm cells, with each `numerics.flux`; the steady dead-zone length,
vacuum length and stagnation thickness per level, their distance from the 0.83 mm value,
and Roache's grid convergence index over the three levels.

  python3 scripts/flux_study.py run --out DIR [--binary target/release/chuteflow] [--threads 1]
          [--levels 3.33,1.67,0.83] [--fluxes kurganov_tadmor,central_upwind_contact]
  python3 scripts/flux_study.py report DIR [--img docs/img]

`run` skips runs whose result.json exists, so it can be resumed or run in parallel lanes
with disjoint --levels/--fluxes. `report` prints the markdown tables of docs/validation.md
("Face fluxes") and, with --img, draws the figures with scripts/flux_figures.py (numpy and
matplotlib needed for those only).
"""
import argparse
import json
import math
import subprocess
from functools import lru_cache
from pathlib import Path

from collapse_study import zip_member

ROOT = Path(__file__).resolve().parent.parent
COLLAPSE = ROOT / "examples" / "studies" / "collapse.json"
# The collapse study's members that are the paper's cases (block 8 cm wide).
CASES = {"supercritical": 10, "subcritical": 0}
CELLS_PER_M = {"3.33": 300, "1.67": 600, "0.83": 1200}
FLUXES = ["kurganov_tadmor", "central_upwind", "central_upwind_contact"]
QUANTITIES = [
    ("dead_zone_length_m", "dead zone (1 mm/s), cm", 100.0),
    ("exactly_static_dead_zone_length_m", "dead zone (exactly static), cm", 100.0),
    ("vacuum_length_m", "vacuum, cm", 100.0),
    ("stagnation_thickness_m", "stagnation thickness, mm", 1000.0),
]


def scenario(case, level, flux):
    doc = zip_member(json.loads(COLLAPSE.read_text()), CASES[case])
    dom = doc["domain"]
    dom["cells_x"] = round(dom["length_m"] * CELLS_PER_M[level])
    dom["cells_y"] = round(dom["width_m"] * CELLS_PER_M[level])
    doc["numerics"]["flux"] = flux
    doc["name"] = f"{case}, reduced plane, {level} mm cells, {flux}"
    return doc


def run_dir(out, case, level, flux):
    return Path(out) / f"{case}_{level}mm_{flux}"


def run(args):
    for level in args.levels.split(","):
        for flux in args.fluxes.split(","):
            for case in CASES:
                d = run_dir(args.out, case, level, flux)
                if (d / "result.json").exists():
                    continue
                d.mkdir(parents=True, exist_ok=True)
                (d / "scenario.json").write_text(json.dumps(scenario(case, level, flux), indent=1))
                with open(d / "log.txt", "w") as log:
                    subprocess.run([args.binary, "run", str(d / "scenario.json"), "--out", str(d),
                                    "--threads", str(args.threads)], check=True, stderr=log)
                print(d, flush=True)


@lru_cache(maxsize=None)
def steady(out, case, level, flux):
    """(steady, theory, run) groups of a run's result.json, or None if it has not run; read once."""
    p = run_dir(out, case, level, flux) / "result.json"
    if not p.exists():
        return None
    r = json.loads(p.read_text())
    return r["steady"], r["theory"], r["run"]


def gci(f1, f2, f3):
    """Roache's GCI on the fine grid from fine f1, medium f2, coarse f3 (refinement 2):
    (observed order p, Richardson-extrapolated value, GCI), or None when the differences are
    zero, change sign (oscillatory) or grow under refinement (divergent): no estimate."""
    e21, e32 = f1 - f2, f2 - f3
    if e21 == 0 or e32 == 0 or (e21 > 0) != (e32 > 0) or abs(e21) >= abs(e32):
        return None
    p = math.log(e32 / e21) / math.log(2.0)
    f_ext = f1 + e21 / (2.0 ** p - 1.0)
    return p, f_ext, 1.25 * abs(e21 / f1) / (2.0 ** p - 1.0)


def report(args):
    levels = list(CELLS_PER_M)
    for case in CASES:
        print(f"\n### {case}\n")
        print("| quantity | flux | " + " | ".join(f"{lv} mm" for lv in levels)
              + " | 3.33 mm vs own 0.83 mm | 3.33 mm vs KT 0.83 mm | p | extrapolated | GCI |")
        print("|---" * (len(levels) + 7) + "|")
        for key, label, scale in QUANTITIES:
            kt_fine = steady(args.dir, case, "0.83", "kurganov_tadmor")
            kt_fine = kt_fine and kt_fine[0][key]
            for flux in FLUXES:
                vals = [steady(args.dir, case, lv, flux) for lv in levels]
                if all(v is None for v in vals):
                    continue
                f = [v[0][key] if v else None for v in vals]
                cells = [f"{x * scale:.2f}" if x else "—" for x in f]
                own = f"{100 * (f[0] / f[2] - 1):+.1f} %" if f[0] and f[2] else "—"
                kt = f"{100 * (f[0] / kt_fine - 1):+.1f} %" if f[0] and kt_fine else "—"
                g = gci(f[2], f[1], f[0]) if all(f) else None
                tail = (f"{g[0]:.2f} | {g[1] * scale:.2f} | {100 * g[2]:.1f} %" if g
                        else "— | — | —")
                print(f"| {label} | {flux} | " + " | ".join(cells) + f" | {own} | {kt} | {tail} |")
        theory = next(v for v in (steady(args.dir, case, lv, "kurganov_tadmor") for lv in levels) if v)[1]
        print(f"\nTheory: (7.23) {theory['dead_zone_length_m'] * 100:.2f} cm, (8.8) "
              f"{theory['vacuum_length_m'] * 100:.2f} cm, (7.16) "
              f"{theory['stagnation_thickness_m'] * 1000:.2f} mm.")
        walls = {(lv, fl): steady(args.dir, case, lv, fl) for lv in levels for fl in FLUXES}
        cost = ", ".join(f"{fl} {lv} mm {w[2]['wall_time_s']:.0f} s"
                         for (lv, fl), w in walls.items() if w)
        print(f"Wall time (1 thread, other work running): {cost}.")
    if args.img:
        import flux_figures
        for case in CASES:
            runs = [(f"{'KT' if fl == 'kurganov_tadmor' else 'contact CU'} {lv} mm",
                     flux_figures.load(run_dir(args.dir, case, lv, fl)))
                    for fl, lv in [("kurganov_tadmor", "3.33"), ("central_upwind_contact", "3.33"),
                                   ("kurganov_tadmor", "0.83"), ("central_upwind_contact", "0.83")]
                    if steady(args.dir, case, lv, fl)]
            prefix = str(Path(args.img) / f"flux_{case}")
            flux_figures.thickness_figure(prefix, runs)
            flux_figures.centreline_figure(prefix, runs)
            print(f"wrote {prefix}_thickness.png, {prefix}_centreline.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--out", required=True)
    r.add_argument("--binary", default=str(ROOT / "target" / "release" / "chuteflow"))
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--levels", default=",".join(CELLS_PER_M))
    r.add_argument("--fluxes", default="kurganov_tadmor,central_upwind_contact")
    rp = sub.add_parser("report")
    rp.add_argument("dir")
    rp.add_argument("--img")
    args = ap.parse_args()
    {"run": run, "report": report}[args.cmd](args)


if __name__ == "__main__":
    main()
