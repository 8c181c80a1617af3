//! The cell update of one Euler stage with gravity and the friction projection (numerics
//! notes §2.2–§2.3, eqs 2.1–2.8), and the SSP-RK2 step built from two stages (§0).

use chuteflow::solver::config::EndBoundary;

use super::faces::{Normal, face_flux};
use super::{Cell, Field, Scheme};

/// What a stage adds up: the mass fluxes through the faces at x = 0 and x = L summed over
/// the rows (m²/s), and the thickness the positivity clamp added, summed over the cells (m).
#[derive(Debug, Clone, Copy, Default)]
struct StageSums {
    inflow: f64,
    outflow: f64,
    clamp: f64,
}

/// One SSP-RK2 step: the new field, its dt and the volumes (m³) that passed the open ends
/// and that the clamp added.
#[derive(Debug, Clone)]
pub struct Step {
    pub field: Field,
    pub dt: f64,
    pub inflow_m3: f64,
    pub outflow_m3: f64,
    pub clamp_m3: f64,
}

/// The friction projection of a cell's momentum `m` (numerics notes §2.2–§2.3): the
/// friction impulse τ = dt g cos ζ h_new μ stops the momentum if |m| ≤ τ, else takes τ off
/// its magnitude. μ is μ_S,max(h_new) (2.8) for a cell at rest at the stage start, else
/// μ(h, Fr) (2.5)–(2.7) at the stage start, Fr = |u| / √(g h cos ζ). A cell thinner than
/// h_dry keeps no momentum.
fn friction(s: &Scheme, start: Cell, h_new: f64, m: (f64, f64), dt: f64) -> (f64, f64) {
    if h_new < s.h_dry {
        return (0.0, 0.0);
    }
    if !s.friction {
        return m;
    }
    let mu = if start.hu == 0.0 && start.hv == 0.0 {
        s.material.mu_static_max(h_new)
    } else {
        let speed = s
            .velocity(start.h, start.hu)
            .hypot(s.velocity(start.h, start.hv));
        let froude = if start.h > 0.0 {
            speed / (s.g_cos * start.h).sqrt()
        } else {
            0.0
        };
        s.material.mu_moving(start.h, froude)
    };
    let tau = dt * s.g_cos * h_new * mu;
    let size = m.0.hypot(m.1);
    if size <= tau {
        (0.0, 0.0)
    } else {
        let keep = 1.0 - tau / size;
        (m.0 * keep, m.1 * keep)
    }
}

/// One forward-Euler stage E(U) = P_dt(U + dt L(U)) from the field at time t: each cell's
/// flux differences (2.1)–(2.2), gravity g h sin ζ along x with the cell's own h (2.3), the
/// positivity clamp h ≥ 0, then the friction projection. Solid cells stay empty.
fn euler_stage(s: &Scheme, field: &Field, t: f64, dt: f64) -> (Field, StageSums) {
    let (nx, ny) = (s.nx as isize, s.ny as isize);
    // Every face once: x-faces 0 ..= nx of each row, y-faces 0 ..= ny of each column.
    let x_faces: Vec<Vec<[f64; 3]>> = (0..ny)
        .map(|j| {
            (0..=nx)
                .map(|i| face_flux(s, field, t, i, j, Normal::X))
                .collect()
        })
        .collect();
    let y_faces: Vec<Vec<[f64; 3]>> = (0..=ny)
        .map(|j| {
            (0..nx)
                .map(|i| face_flux(s, field, t, i, j, Normal::Y))
                .collect()
        })
        .collect();
    let mut sums = StageSums::default();
    for row in &x_faces {
        sums.inflow += row[0][0];
        sums.outflow += row[nx as usize][0];
    }
    let mut next = vec![Cell::default(); field.len()];
    for j in 0..s.ny {
        for i in 0..s.nx {
            let k = j * s.nx + i;
            if s.solid[k] {
                continue;
            }
            let (west, east) = (x_faces[j][i], x_faces[j][i + 1]);
            let (south, north) = (y_faces[j][i], y_faces[j + 1][i]);
            // −∇·(flux) of variable q.
            let inflow = |q: usize| -(east[q] - west[q]) / s.dx - (north[q] - south[q]) / s.dy;
            let c = field[k];
            let h_raw = c.h + dt * inflow(0);
            let h_new = h_raw.max(0.0);
            sums.clamp += h_new - h_raw;
            let m = (
                c.hu + dt * inflow(1) + dt * s.g_sin * c.h,
                c.hv + dt * inflow(2),
            );
            let (hu, hv) = friction(s, c, h_new, m, dt);
            next[k] = Cell { h: h_new, hu, hv };
        }
    }
    (next, sums)
}

/// One SSP-RK2 (Heun) step from the field at time t (numerics notes §0): U¹ = E(Uⁿ) with
/// the ghosts at t, U² = E(U¹) with the ghosts at t + dt, Uⁿ⁺¹ = ½ (Uⁿ + U²). The open
/// ends' fluxes and the clamp of the two stages count half each.
pub fn step(s: &Scheme, field: &Field, t: f64) -> Step {
    let dt = s.time_step(field, t);
    let (u1, first) = euler_stage(s, field, t, dt);
    let (u2, second) = euler_stage(s, &u1, t + dt, dt);
    let field = field
        .iter()
        .zip(&u2)
        .map(|(a, b)| Cell {
            h: 0.5 * (a.h + b.h),
            hu: 0.5 * (a.hu + b.hu),
            hv: 0.5 * (a.hv + b.hv),
        })
        .collect();
    let open = if s.ends == EndBoundary::Open {
        1.0
    } else {
        0.0
    };
    let half = 0.5 * dt * s.dy * open;
    Step {
        field,
        dt,
        inflow_m3: half * (first.inflow + second.inflow),
        outflow_m3: half * (first.outflow + second.outflow),
        clamp_m3: 0.5 * s.dx * s.dy * (first.clamp + second.clamp),
    }
}
