//! What users come for, measured on the simulated fields: the static dead zone upstream of
//! the first rectangular obstacle (§7), the grain-free vacuum behind it (§8), stagnation and
//! corner thicknesses (figure 20c,e), the bow-shock standoff, and the final deposit.

use serde::{Deserialize, Serialize};

use super::Fields;
use super::geometry::{Grid, Obstacle};

/// The first rectangular obstacle of a scenario, which the diagnostics refer to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub front_x_m: f64,
    pub center_y_m: f64,
    pub length_m: f64,
    pub width_m: f64,
}

/// The first rectangle among the obstacles, if any.
pub fn first_rectangle(obstacles: &[Obstacle]) -> Option<Rect> {
    obstacles.iter().find_map(|o| match *o {
        Obstacle::Rectangle {
            front_x_m,
            center_y_m,
            length_m,
            width_m,
        } => Some(Rect {
            front_x_m,
            center_y_m,
            length_m,
            width_m,
        }),
        _ => None,
    })
}

/// What the diagnostics need besides the fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Context {
    pub grid: Grid,
    pub obstacle: Option<Rect>,
    /// Grain-free threshold: one grain diameter (m), as in the paper's figures.
    pub grain_diameter_m: f64,
    /// Inflow thickness h0 (m): the reference for "disturbed" flow.
    pub inflow_thickness_m: f64,
    pub precursor_thickness_m: f64,
    /// h_stop(ζ) (m): material thinner than 2 h_stop is a deposit layer, not a dead zone.
    pub h_stop_m: f64,
    /// Thickness behind the normal shock (7.14a) for supercritical inflow, else None.
    pub shock_thickness_m: Option<f64>,
}

/// Diagnostics of the flowing state (`steady` group and the time series).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FlowDiagnostics {
    pub dead_zone_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    pub stagnation_thickness_m: Option<f64>,
    pub corner_thickness_m: Option<f64>,
    pub bow_shock_standoff_m: Option<f64>,
    pub max_thickness_m: f64,
    /// Volume of static material (m³).
    pub static_volume_m3: f64,
}

/// Diagnostics of the final deposit (`deposit` group).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DepositDiagnostics {
    pub time_s: f64,
    pub pile_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    pub max_thickness_m: f64,
    pub far_field_thickness_m: Option<f64>,
    pub volume_m3: f64,
}

/// Material moving slower than this (m/s) counts as static in the diagnostics; exactly
/// static cells (zero momentum) are included. 1 mm/s is far below any flow speed here
/// (u0 ≈ 0.15–0.35 m/s) and above the residual creep of the dead zone.
pub const STATIC_SPEED_M_S: f64 = 1e-3;

/// The centre-line row and the obstacle's columns on the grid.
struct Layout {
    row: usize,
    /// First solid column (front face) and first column behind the rear face.
    front_col: usize,
    rear_col: usize,
    /// Rows just outside the obstacle's sides (below and above).
    side_rows: (Option<usize>, Option<usize>),
}

fn layout(ctx: &Context, fields: &Fields) -> Option<Layout> {
    let r = ctx.obstacle?;
    let g = &ctx.grid;
    let row = g.row_at(r.center_y_m);
    let nx = fields.cells_x;
    let solid_row = &fields.solid[row * nx..(row + 1) * nx];
    let start = g.column_at(r.front_x_m).saturating_sub(2);
    let front_col = (start..nx).find(|&i| solid_row[i])?;
    let rear_col = (front_col..nx).find(|&i| !solid_row[i]).unwrap_or(nx);
    let col = front_col;
    let below = (0..row).rev().find(|&j| !fields.solid[j * nx + col]);
    let above = (row + 1..fields.cells_y).find(|&j| !fields.solid[j * nx + col]);
    Some(Layout {
        row,
        front_col,
        rear_col,
        side_rows: (below, above),
    })
}

fn speed(fields: &Fields, k: usize) -> f64 {
    (fields.u[k] as f64).hypot(fields.v[k] as f64)
}

fn is_static(fields: &Fields, k: usize) -> bool {
    fields.static_mask[k] == 1.0 || speed(fields, k) < STATIC_SPEED_M_S
}

/// Flow diagnostics of the current state (§§7–8, figure 20).
pub fn flow(fields: &Fields, ctx: &Context) -> FlowDiagnostics {
    let g = &ctx.grid;
    let mut d = FlowDiagnostics {
        max_thickness_m: fields.h.iter().fold(0.0f64, |m, h| m.max(*h as f64)),
        static_volume_m3: (0..fields.h.len())
            .filter(|&k| !fields.solid[k] && is_static(fields, k))
            .map(|k| fields.h[k] as f64)
            .sum::<f64>()
            * g.dx
            * g.dy,
        ..FlowDiagnostics::default()
    };
    let Some(l) = layout(ctx, fields) else {
        return d;
    };
    let nx = fields.cells_x;
    let at = |i: usize| l.row * nx + i;
    // Dead zone: static cells walking upstream from the front face, thicker than a grain and
    // than twice h_stop (so that, after drainage, the h_stop deposit layer does not count).
    let dead_zone_min = ctx.grain_diameter_m.max(2.0 * ctx.h_stop_m);
    let dead = (0..l.front_col)
        .rev()
        .take_while(|&i| is_static(fields, at(i)) && fields.h[at(i)] as f64 > dead_zone_min)
        .last();
    let front_x = l.front_col as f64 * g.dx;
    if let Some(tip) = dead {
        // Sub-cell tip: where the centre-line speed crosses the static threshold, linearly
        // between the moving cell upstream and the first static cell.
        let x_tip = match tip.checked_sub(1) {
            Some(up) => {
                let (s_up, s_tip) = (speed(fields, at(up)), speed(fields, at(tip)));
                let frac = ((s_up - STATIC_SPEED_M_S) / (s_up - s_tip).max(1e-300)).clamp(0.0, 1.0);
                g.x_center(up) + frac * g.dx
            }
            None => 0.0,
        };
        d.dead_zone_length_m = Some(front_x - x_tip);
        d.stagnation_thickness_m = Some(fields.h[at(tip)] as f64);
    } else if l.front_col > 0 && fields.h[at(l.front_col - 1)] as f64 > ctx.grain_diameter_m {
        // Flow reaches the face: the stagnation point is on the face itself.
        d.dead_zone_length_m = Some(0.0);
        d.stagnation_thickness_m = Some(fields.h[at(l.front_col - 1)] as f64);
    }
    // Corner run-up: just outside each upstream corner, in the front face's column.
    let corners: Vec<f64> = [l.side_rows.0, l.side_rows.1]
        .into_iter()
        .flatten()
        .map(|j| fields.h[j * nx + l.front_col] as f64)
        .collect();
    if !corners.is_empty() && corners.iter().any(|h| *h > ctx.grain_diameter_m) {
        d.corner_thickness_m = Some(corners.iter().sum::<f64>() / corners.len() as f64);
    }
    // Bow shock: upstream of the dead zone, where h first rises past the mid-jump thickness.
    if let (Some(h1), Some(_)) = (ctx.shock_thickness_m, d.dead_zone_length_m) {
        let threshold = 0.5 * (ctx.inflow_thickness_m + h1);
        let from = dead.unwrap_or(l.front_col);
        let upstream = (0..from)
            .rev()
            .find(|&i| (fields.h[at(i)] as f64) < threshold);
        if let Some(i) = upstream {
            // Linear interpolation between cells i and i + 1 (centres).
            let (ha, hb) = (fields.h[at(i)] as f64, fields.h[at(i + 1)] as f64);
            let frac = if hb > ha {
                (threshold - ha) / (hb - ha)
            } else {
                0.0
            };
            let x = (i as f64 + 0.5 + frac) * g.dx;
            d.bow_shock_standoff_m = Some(front_x - x);
        }
    }
    d.vacuum_length_m = vacuum_length(fields, ctx, &l);
    d
}

/// Grain-free (h below one grain diameter) length on the centre line behind the rear face.
fn vacuum_length(fields: &Fields, ctx: &Context, l: &Layout) -> Option<f64> {
    let nx = fields.cells_x;
    if l.rear_col >= nx {
        return None;
    }
    let row = &fields.h[l.row * nx..(l.row + 1) * nx];
    let end = (l.rear_col..nx)
        .find(|&i| row[i] as f64 >= ctx.grain_diameter_m)
        .unwrap_or(nx);
    Some((end - l.rear_col) as f64 * ctx.grid.dx)
}

/// Median of the deposit thickness far from the obstacle, the inflow and the outflow:
/// x in [0.25 L, 0.9 L] and, with an obstacle, |y − y_c| ≥ W/4.
fn far_field_thickness(fields: &Fields, ctx: &Context) -> Option<f64> {
    let g = &ctx.grid;
    let (nx, ny) = (fields.cells_x, fields.cells_y);
    let mut values: Vec<f64> = Vec::new();
    for j in 0..ny {
        if let Some(r) = ctx.obstacle
            && (g.y_center(j) - r.center_y_m).abs() < 0.25 * g.width_m
        {
            continue;
        }
        for i in nx / 4..(nx * 9) / 10 {
            let k = j * nx + i;
            if !fields.solid[k] {
                values.push(fields.h[k] as f64);
            }
        }
    }
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    values.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    Some(values[mid])
}

/// Diagnostics of the final deposit.
pub fn deposit(fields: &Fields, ctx: &Context, time_s: f64) -> DepositDiagnostics {
    let g = &ctx.grid;
    let far = far_field_thickness(fields, ctx);
    let mut d = DepositDiagnostics {
        time_s,
        max_thickness_m: fields.h.iter().fold(0.0f64, |m, h| m.max(*h as f64)),
        far_field_thickness_m: far,
        volume_m3: fields.h.iter().map(|h| *h as f64).sum::<f64>() * g.dx * g.dy,
        ..DepositDiagnostics::default()
    };
    if let Some(l) = layout(ctx, fields) {
        let nx = fields.cells_x;
        // The pile: thicker than the far-field deposit by more than a grain diameter.
        let threshold = far.unwrap_or(0.0) + ctx.grain_diameter_m;
        let row = &fields.h[l.row * nx..(l.row + 1) * nx];
        let tip = (0..l.front_col)
            .rev()
            .take_while(|&i| row[i] as f64 > threshold)
            .last();
        d.pile_length_m = Some(tip.map_or(0.0, |t| (l.front_col - t) as f64 * g.dx));
        d.vacuum_length_m = vacuum_length(fields, ctx, &l);
    }
    d
}
