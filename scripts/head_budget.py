#!/usr/bin/env python3
"""Centre-line head budget of a steady run: why the stagnation thickness exceeds (7.16).

On the obstacle's centre line (v = 0) the steady inviscid momentum balance is (7.15):

    d/dx (u^2 / 2 + g h cos(zeta)) = g cos(zeta) (tan(zeta) - mu),

so the head H = h + u^2 / (2 g cos(zeta)) changes by the integral of (tan(zeta) - mu) dx.
(7.16) drops the right-hand side and predicts h_stag = H just behind the shock (or of the
undisturbed subcritical flow). This script reads a steady snapshot of the solver, walks the
centre line from the start of the decelerating flow to the dead-zone tip, and compares the
simulated tip thickness with H at the start alone (7.16) and with the source term added,
using the friction law (2.5)-(2.7) evaluated on the simulated h and Froude number.

Usage: python3 scripts/head_budget.py RUN_DIR SLOPE_DEG [SNAPSHOT_INDEX]
(RUN_DIR as written by `chuteflow run`, e.g. runs/validation/subcritical_1200x360; the
snapshot defaults to the last one before drainage, index 3 on the validation schedule.)
Standard library only, like scripts/validation.py.
"""
import array
import ast
import json
import math
import sys
from pathlib import Path

G = 9.81
# Masonry sand, Table 1 of the paper (the validation cases' material).
ZETA1, ZETA2, ZETA3 = (math.radians(z) for z in (28.95, 44.09, 31.81))
BETA, BETA_STAR, GAMMA, FRICTION_LENGTH = 1.07, 0.06, 2.01, 0.35e-3
GRAIN = 0.35e-3
# The solver's static threshold (solver::diagnostics::STATIC_SPEED_M_S).
STATIC_SPEED = 1e-3


def mu_moving(h, froude):
    """mu(h, Fr) of moving material, (2.5)-(2.7) with kappa = 1."""
    mu1, mu2, mu3 = math.tan(ZETA1), math.tan(ZETA2), math.tan(ZETA3)
    fr_c = max(froude, BETA_STAR)
    mu_d = mu1 + (mu2 - mu1) / (1 + h * BETA / (FRICTION_LENGTH * (fr_c + GAMMA)))
    mu_s = mu3 + (mu2 - mu1) / (1 + h / FRICTION_LENGTH)
    w = min(froude / BETA_STAR, 1.0)
    return mu_s + w * (mu_d - mu_s)


def h_stop(zeta):
    """(2.10a)."""
    mu1, mu2 = math.tan(ZETA1), math.tan(ZETA2)
    return FRICTION_LENGTH * (mu2 - math.tan(zeta)) / (math.tan(zeta) - mu1)


def load_npy(path):
    """A little-endian float32 C-order .npy file as (rows, cols, flat array)."""
    data = Path(path).read_bytes()
    header_len = int.from_bytes(data[8:10], "little")
    header = ast.literal_eval(data[10:10 + header_len].decode("latin1"))
    assert header["descr"] == "<f4" and not header["fortran_order"], header
    values = array.array("f")
    values.frombytes(data[10 + header_len:])
    rows, cols = header["shape"]
    return rows, cols, values


def budget(run_dir, slope_deg, snapshot=3):
    """Head budget along the centre line of snapshot `snapshot` of a run (lengths in m)."""
    run_dir = Path(run_dir)
    scenario = json.loads((run_dir / "scenario.json").read_text())
    result = json.loads((run_dir / "result.json").read_text())
    zeta = math.radians(slope_deg)
    g_cos = G * math.cos(zeta)
    fields = {}
    for name in ("h", "u", "v", "static"):
        rows, cols, values = load_npy(run_dir / "snapshots" / f"{snapshot:04d}_{name}.npy")
        fields[name] = values
    length = scenario["domain"]["length_m"]
    dx = length / cols
    rect = scenario["obstacles"][0]
    j = rows // 2
    at = lambda i: j * cols + i
    h, u, v, static = fields["h"], fields["u"], fields["v"], fields["static"]
    face = next(i for i in range(cols) if (i + 0.5) * dx > rect["front_x_m"])
    dead_min = max(GRAIN, 2 * h_stop(zeta))
    is_static = lambda i: static[at(i)] == 1.0 or math.hypot(u[at(i)], v[at(i)]) < STATIC_SPEED
    tip = face - 1
    while tip > 0 and is_static(tip - 1) and h[at(tip - 1)] > dead_min:
        tip -= 1
    froude = lambda i: math.hypot(u[at(i)], v[at(i)]) / math.sqrt(g_cos * max(h[at(i)], 1e-12))
    head = lambda i: h[at(i)] + (u[at(i)] ** 2 + v[at(i)] ** 2) / (2 * g_cos)
    # Start: 30 cm ahead of the face in subcritical flow; in supercritical flow the first cell
    # behind the bow shock (Fr < 1), where (7.16) takes h1 and u1.
    start = max(0, face - int(round(0.3 / dx)))
    if froude(start) > 1:
        start = next(i for i in range(start, tip) if froude(i) < 1)
    source = sum((math.tan(zeta) - mu_moving(h[at(i)], froude(i))) * dx for i in range(start, tip))
    return {
        "start_x_m": (start + 0.5) * dx,
        "tip_x_m": (tip + 0.5) * dx,
        "head_start_m": head(start),
        "source_m": source,
        "with_source_m": head(start) + source,
        "tip_thickness_m": h[at(tip)],
        "theory_m": result["theory"]["stagnation_thickness_m"],
    }


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    snapshot = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    b = budget(sys.argv[1], float(sys.argv[2]), snapshot)
    for key, value in b.items():
        print(f"{key:18} {value * 1e3:9.3f} mm" if key.endswith("_m") and "x_" not in key
              else f"{key:18} {value:9.4f} m")


if __name__ == "__main__":
    main()
