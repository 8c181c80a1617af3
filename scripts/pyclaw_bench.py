#!/usr/bin/env python3
"""Cell-steps per second of Clawpack/PyClaw on the paper grid, one core, beside `chuteflow bench`.

The comparison of docs/performance.md ("Against PyClaw"): PyClaw's 2-D shallow-water equations
(Roe solver with entropy fix, `riemann.shallow_roe_with_efix_2D`) on the paper's plane, 2 m x
0.6 m at 1200 x 360 cells, a 1 cm layer moving at 1.5 m/s with a bump of thickness, gravity
g cos(35 deg), extrapolating ends and periodic sides, fixed time step at CFL ~0.25. No friction,
no viscosity, no obstacle: PyClaw's solvers have none of these, so the comparison favours
PyClaw. Two solvers:

* `sharpclaw`: SharpClaw with TVD reconstruction (minmod, `lim_type = 1`) and SSP22 time stepping
  (TVD-RK2), the scheme family chuteflow uses;
* `classic`: the Lax-Wendroff-LeVeque classic solver with the MC limiter, dimensional splitting.

    python3 -m venv /tmp/claw && /tmp/claw/bin/pip install numpy clawpack
    /tmp/claw/bin/python scripts/pyclaw_bench.py --solver sharpclaw --steps 40 --repeat 3

Prints one JSON line per run: solver, cells, steps, wall time (s), cell-steps/s. Interleave with
`chuteflow bench --cells-x 1200 --cells-y 360 --threads 1` in the same sitting (the machine's
speed drifts).
"""
import argparse
import json
import math
import os
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
# PyClaw's logger writes pyclaw.log into the working directory on import: keep it out of the tree.
os.chdir(tempfile.mkdtemp(prefix="pyclaw-bench-"))

import numpy as np  # noqa: E402
from clawpack import pyclaw, riemann  # noqa: E402


def make(solver_kind, nx, ny, dt):
    rs = riemann.shallow_roe_with_efix_2D
    if solver_kind == "sharpclaw":
        solver = pyclaw.SharpClawSolver2D(rs)
        solver.lim_type = 1  # TVD reconstruction
        solver.limiters = pyclaw.limiters.tvd.minmod
        # TVD-RK2. PyClaw 5.14 steps with "SSP22" but its register allocation does not list
        # it; allocate as "SSP33" (one register, as SSP22 uses) and switch after `setup`.
        solver.time_integrator = "SSP33"
    else:
        solver = pyclaw.ClawSolver2D(rs)
        solver.limiters = pyclaw.limiters.tvd.MC
        solver.dimensional_split = True
    solver.bc_lower = [pyclaw.BC.extrap, pyclaw.BC.periodic]
    solver.bc_upper = [pyclaw.BC.extrap, pyclaw.BC.periodic]
    solver.dt_variable = False
    solver.dt_initial = dt
    solver.cfl_max = 1.0
    solver.cfl_desired = 0.9
    x = pyclaw.Dimension(0.0, 2.0, nx, name="x")
    y = pyclaw.Dimension(-0.3, 0.3, ny, name="y")
    domain = pyclaw.Domain([x, y])
    state = pyclaw.State(domain, 3)
    state.problem_data["grav"] = 9.81 * math.cos(math.radians(35.0))
    state.problem_data["dry_tolerance"] = 1e-6
    state.problem_data["sea_level"] = 0.0
    xc, yc = state.grid.p_centers
    h = 0.01 + 0.005 * np.exp(-((xc - 0.7) ** 2 + yc**2) / 0.01)
    state.q[0, ...] = h
    state.q[1, ...] = 1.5 * h
    state.q[2, ...] = 0.0
    return solver, state, domain


def run(solver_kind, nx, ny, steps):
    dx = 2.0 / nx
    c = 1.5 + math.sqrt(9.81 * 0.015)
    dt = 0.25 * dx / c
    solver, state, domain = make(solver_kind, nx, ny, dt)
    sol = pyclaw.Solution(state, domain)
    solver.setup(sol)
    if solver_kind == "sharpclaw":
        solver.time_integrator = "SSP22"
    solver.dt = dt
    solver.evolve_to_time(sol, dt)  # warm-up: one step
    n0 = solver.status["numsteps"]
    t0 = time.perf_counter()
    solver.evolve_to_time(sol, (steps + 1) * dt)
    wall = time.perf_counter() - t0
    steps = solver.status["numsteps"] - n0
    assert np.isfinite(sol.state.q).all(), "PyClaw's state went non-finite"
    return {
        "solver": solver_kind,
        "cells": nx * ny,
        "steps": steps,
        "wall_s": round(wall, 3),
        "cell_steps_per_s": nx * ny * steps / wall,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--solver", choices=["sharpclaw", "classic"], default="sharpclaw")
    ap.add_argument("--cells-x", type=int, default=1200)
    ap.add_argument("--cells-y", type=int, default=360)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    for _ in range(a.repeat):
        print(json.dumps(run(a.solver, a.cells_x, a.cells_y, a.steps)), flush=True)


if __name__ == "__main__":
    main()
