#!/usr/bin/env python3
"""The service's default numerics against the issue 29 targets: the paper's supercritical and
subcritical cases on the paper plane (2 x 0.6 m, 3 x 8 cm block at x = 0.7 m), submitted with
a 600 x 180 base grid, against the contact flux's 0.83 mm values of docs/validation.md and
against the uniform 1200 x 360 Kurganov-Tadmor run; and the default's robustness: the same
runs in f64, with the CFL number moved by 1e-3 and with the precursor twice as thick.

  python3 scripts/default_study.py run --out DIR [--binary target/release/chuteflow]
          [--threads 2] [--only NAME,NAME]
  python3 scripts/default_study.py report DIR
  python3 scripts/default_study.py time-to-answer DIR

`run` skips runs whose result.json exists (resumable); `--only` runs the named variants
(`default`, `kt_refined`, `uniform_kt`, `uniform_kt_600`, `uniform_contact`,
`uniform_contact_600`, `f64`, `cfl_up`, `cfl_down`, `precursor`, and
`kt_f64`, `kt_cfl_up`, `kt_precursor`) of both cases. Interleave the timed pairs in one sitting: the machine's speed drifts.
"""
import argparse
import json
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The default being tested, written out so that a binary with other defaults runs the same.
DEFAULT = {"flux": "central_upwind_contact", "refinement": "obstacles"}
CASES = {
    # Steady before drainage; the deposit settles in the 3 s after it (docs/validation.md).
    "supercritical": {"example": "supercritical.json", "end_time_s": 14.0, "drain_start_s": 11.0},
    "subcritical": {"example": "subcritical.json", "end_time_s": 18.0, "drain_start_s": 15.0},
}
# The contact flux's 0.83 mm values (docs/validation.md, "Against refinement"): m.
TARGETS = {
    "supercritical": {"dead_zone_length_m": 0.0749, "vacuum_length_m": 0.2567,
                      "stagnation_thickness_m": 0.00938},
    "subcritical": {"dead_zone_length_m": 0.1397, "vacuum_length_m": 0.2408,
                    "stagnation_thickness_m": 0.00813},
}
VARIANTS = {
    "default": ({}, (600, 180), "f32"),
    "kt_refined": ({"flux": "kurganov_tadmor"}, (600, 180), "f32"),
    "uniform_kt": ({"flux": "kurganov_tadmor", "refinement": "none"}, (1200, 360), "f32"),
    # The time-to-answer table's other uniform grids: both fluxes at 3.33 and 1.67 mm.
    "uniform_kt_600": ({"flux": "kurganov_tadmor", "refinement": "none"}, (600, 180), "f32"),
    "uniform_contact_600": ({"refinement": "none"}, (600, 180), "f32"),
    "uniform_contact": ({"refinement": "none"}, (1200, 360), "f32"),
    "f64": ({}, (600, 180), "f64"),
    "cfl_up": ({"cfl": 0.251}, (600, 180), "f32"),
    "cfl_down": ({"cfl": 0.249}, (600, 180), "f32"),
    "precursor": ({"precursor_thickness_m": 2e-4}, (600, 180), "f32"),
    # The same perturbations of Kurganov-Tadmor on the refined grid: is a sensitivity the
    # flux's or the material's (the static pile is what the impact left)?
    "kt_f64": ({"flux": "kurganov_tadmor"}, (600, 180), "f64"),
    "kt_cfl_up": ({"flux": "kurganov_tadmor", "cfl": 0.251}, (600, 180), "f32"),
    "kt_precursor": ({"flux": "kurganov_tadmor", "precursor_thickness_m": 2e-4}, (600, 180),
                     "f32"),
}
# Reported readings: (group, key, label, scale to the unit shown, a length read in cells).
READINGS = [
    ("steady", "dead_zone_length_m", "dead zone (cm)", 100.0, True),
    ("steady", "exactly_static_dead_zone_length_m", "exactly static (cm)", 100.0, True),
    ("steady", "vacuum_length_m", "vacuum (cm)", 100.0, True),
    ("steady", "stagnation_thickness_m", "h_stag (mm)", 1000.0, False),
    ("steady", "bow_shock_standoff_m", "shock standoff (cm)", 100.0, True),
    ("loads", "force_x_n", "F_x (N)", 1.0, False),
    ("loads", "peak_force_x_n", "peak F_x (N)", 1.0, False),
    ("loads", "max_run_up_m", "run-up (mm)", 1000.0, False),
    ("deposit", "pile_length_m", "pile (cm)", 100.0, True),
    ("deposit", "vacuum_length_m", "deposit vacuum (cm)", 100.0, True),
    ("deposit", "max_thickness_m", "max deposit h (mm)", 1000.0, False),
]


def scenario(case, variant):
    spec = CASES[case]
    doc = json.loads((ROOT / "examples" / spec["example"]).read_text())
    changes, (nx, ny), _ = VARIANTS[variant]
    doc["name"] = f"{case}, {variant}"
    doc["domain"].update(cells_x=nx, cells_y=ny)
    doc["schedule"].update(end_time_s=spec["end_time_s"], drain_start_s=spec["drain_start_s"],
                           snapshot_interval_s=spec["end_time_s"])
    doc["numerics"].update(max_time_step_s=None, **DEFAULT)
    doc["numerics"].update(changes)
    return doc


def run(args):
    names = args.only.split(",") if args.only else list(VARIANTS)
    for variant in names:
        for case in CASES:
            d = Path(args.out) / f"{case}_{variant}"
            if (d / "result.json").exists():
                continue
            d.mkdir(parents=True, exist_ok=True)
            (d / "scenario.json").write_text(json.dumps(scenario(case, variant), indent=1))
            precision = VARIANTS[variant][2]
            with open(d / "log.txt", "w") as log:
                subprocess.run([args.binary, "run", str(d / "scenario.json"), "--out", str(d),
                                "--threads", str(args.threads), "--precision", precision],
                               check=True, stderr=log)
            print(d, flush=True)


def reading(result, group, key):
    """A reading of the first obstacle: the `steady`/`deposit` groups hold the first
    obstacle's values at their top level; `loads` is per obstacle."""
    g = result.get(group)
    if group == "loads":
        g = g[0] if g else None
    return g.get(key) if g else None


def report(args):
    for case in CASES:
        results = {}
        for v in VARIANTS:
            p = Path(args.dir) / f"{case}_{v}" / "result.json"
            if p.exists() and "run" in (r := json.loads(p.read_text())):
                results[v] = r
        if not results:
            continue
        print(f"\n### {case}\n")
        print("Each perturbation against its unperturbed run (`kt_*` against `kt_refined`); "
              "`kt_refined` against `default`.\n")
        print("| reading | " + " | ".join(results) + " |")
        print("|---" * (len(results) + 1) + "|")
        base = results.get("default")
        for group, key, label, scale, cells in READINGS:
            row = []
            for v, r in results.items():
                x = reading(r, group, key)
                if x is None:
                    row.append("—")
                    continue
                text = f"{x * scale:.4g}"
                ref = "kt_refined" if v.startswith("kt_") and v != "kt_refined" else "default"
                b = ref in results and reading(results[ref], group, key)
                if v != ref and b:
                    dx = 2.0 / 1200  # the finest cell of the default (600 x 180, refined by 2)
                    text += (f" ({(x - b) / dx:+.1f} cells)" if cells
                             else f" ({100 * (x / b - 1):+.2f} %)")
                row.append(text)
            print(f"| {label} | " + " | ".join(row) + " |")
        walls = [f"{v} {r['run']['wall_time_s']:.0f} s ({r['run']['steps']} steps)"
                 for v, r in results.items()]
        print("\nWall time: " + ", ".join(walls) + ".")
        if base:
            t = TARGETS[case]
            errs = [f"{k} {100 * (reading(base, 'steady', k) / t[k] - 1):+.1f} %" for k in t
                    if reading(base, "steady", k)]
            print("Default against the contact flux's 0.83 mm values: " + ", ".join(errs) + ".")
        if base and "uniform_kt" in results:
            ratio = base["run"]["wall_time_s"] / results["uniform_kt"]["run"]["wall_time_s"]
            print(f"Default's wall time / uniform 1200 x 360 KT: {ratio:.2f}.")


# The time-to-answer table: each grid and flux, its work, its wall time and its errors
# against the 0.83 mm values (TARGETS, and the steady force of docs/validation.md).
TIME_TO_ANSWER = ["uniform_kt_600", "uniform_contact_600", "kt_refined", "default",
                  "uniform_kt", "uniform_contact"]
FORCE_TARGETS = {"supercritical": 0.1217, "subcritical": 0.0594}


def time_to_answer(args):
    for case in CASES:
        rows = []
        for v in TIME_TO_ANSWER:
            p = Path(args.dir) / f"{case}_{v}" / "result.json"
            if not p.exists():
                continue
            r = json.loads(p.read_text())
            sc = json.loads((p.parent / "scenario.json").read_text())
            n = sc["numerics"]
            grid = f"{sc['domain']['cells_x']} x {sc['domain']['cells_y']}"
            refined = n["refinement"] != "none"
            run_ = r["run"]
            pairs = [(reading(r, "steady", k), t) for k, t in TARGETS[case].items()]
            pairs.append((reading(r, "loads", "force_x_n"), FORCE_TARGETS[case]))
            errors = [100 * (x / t - 1) if x else None for x, t in pairs]
            errs = [f"{e:+.1f} %" if e is not None else "—" for e in errors]
            worst = max((abs(e) for e in errors if e is not None), default=0.0)
            flux = "contact" if n["flux"] == "central_upwind_contact" else "Kurganov–Tadmor"
            rows.append([f"{grid}{' refined' if refined else ''}", flux,
                         f"{run_['cell_updates']:.3g}" if "cell_updates" in run_ else "—",
                         f"{run_['wall_time_s']:.1f}", *errs, f"{worst:.1f} %"])
        if not rows:
            continue
        print(f"\n### {case}: time to answer\n")
        print("| grid | flux | cell updates | wall time (s) | dead zone | vacuum | h_stag | "
              "steady F_x | worst |")
        print("|---" * 9 + "|")
        for row in rows:
            print("| " + " | ".join(row) + " |")


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--out", required=True)
    r.add_argument("--binary", default=str(ROOT / "target" / "release" / "chuteflow"))
    r.add_argument("--threads", default=2, type=int)
    r.add_argument("--only")
    for name in ("report", "time-to-answer"):
        sub.add_parser(name).add_argument("dir")
    args = ap.parse_args()
    {"run": run, "report": report, "time-to-answer": time_to_answer}[args.cmd](args)


if __name__ == "__main__":
    main()
