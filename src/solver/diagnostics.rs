//! What users come for, measured on the simulated fields: for every obstacle, the static
//! dead zone upstream of it (§7), the grain-free vacuum behind it (§8), stagnation and
//! corner thicknesses (figure 20c,e), the bow-shock standoff, and the final deposit. Each
//! obstacle is read on its centre line ([`ObstacleFrame`]); for the paper's block these are
//! the paper's definitions.

mod frame;

pub use frame::ObstacleFrame;

use serde::{Deserialize, Serialize};

use super::Fields;
use super::geometry::{Grid, Obstacle};

/// The first rectangular obstacle of a scenario, whose width the theory of §7 takes.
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
#[derive(Debug, Clone, PartialEq)]
pub struct Context {
    pub grid: Grid,
    /// One frame per obstacle, in scenario order (`None`: it covers no cell).
    pub frames: Vec<Option<ObstacleFrame>>,
    /// Grain-free threshold: one grain diameter (m), as in the paper's figures.
    pub grain_diameter_m: f64,
    /// Inflow thickness h0 (m): the reference for "disturbed" flow.
    pub inflow_thickness_m: f64,
    pub precursor_thickness_m: f64,
    /// h_stop(ζ) (m): material thinner than 2 h_stop is a deposit layer, not a dead zone.
    pub h_stop_m: f64,
    /// Thickness behind the normal shock (7.14a) for supercritical inflow, else None.
    pub shock_thickness_m: Option<f64>,
    /// Whether the run drains (the deposit's pile is defined only then).
    pub drains: bool,
}

/// The flow diagnostics of one obstacle (§§7–8, figure 20); all `None` until the flow has
/// reached it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ObstacleFlow {
    pub index: usize,
    /// From the front face to where the centre-line speed crosses [`STATIC_SPEED_M_S`].
    pub dead_zone_length_m: Option<f64>,
    /// The dead zone's exactly static part (zero momentum) from the face, to the cell (m).
    /// Shorter than `dead_zone_length_m` by the band creeping slower than 1 mm/s at the tip,
    /// which is the scheme's, not the model's (`docs/validation.md`, Findings).
    #[serde(default)]
    pub exactly_static_dead_zone_length_m: Option<f64>,
    /// `None` also when the vacuum does not close before the outflow (`vacuum_closed`).
    pub vacuum_length_m: Option<f64>,
    pub vacuum_closed: Option<bool>,
    pub stagnation_thickness_m: Option<f64>,
    pub corner_thickness_m: Option<f64>,
    pub bow_shock_standoff_m: Option<f64>,
}

/// Diagnostics of the flowing state (`steady` group and the time series): the first
/// obstacle's at the top level (as before several obstacles were measured), every
/// obstacle's in `obstacles`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FlowDiagnostics {
    pub dead_zone_length_m: Option<f64>,
    #[serde(default)]
    pub exactly_static_dead_zone_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    #[serde(default)]
    pub vacuum_closed: Option<bool>,
    pub stagnation_thickness_m: Option<f64>,
    pub corner_thickness_m: Option<f64>,
    pub bow_shock_standoff_m: Option<f64>,
    pub max_thickness_m: f64,
    /// Volume of static material (m³).
    pub static_volume_m3: f64,
    #[serde(default)]
    pub obstacles: Vec<ObstacleFlow>,
}

/// The deposit diagnostics of one obstacle; `None` until the flow has reached it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ObstacleDeposit {
    pub index: usize,
    /// `None` without drainage (there is no deposit pile while the flow is fed).
    pub pile_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    pub vacuum_closed: Option<bool>,
}

/// Diagnostics of the final deposit (`deposit` group): the first obstacle's at the top
/// level, every obstacle's in `obstacles`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DepositDiagnostics {
    pub time_s: f64,
    pub pile_length_m: Option<f64>,
    pub vacuum_length_m: Option<f64>,
    #[serde(default)]
    pub vacuum_closed: Option<bool>,
    pub max_thickness_m: f64,
    pub far_field_thickness_m: Option<f64>,
    pub volume_m3: f64,
    #[serde(default)]
    pub obstacles: Vec<ObstacleDeposit>,
}

/// Material moving slower than this (m/s) counts as static in the diagnostics; exactly
/// static cells (zero momentum) are included. 1 mm/s is far below any flow speed here
/// (u0 ≈ 0.15–0.35 m/s) and above the residual creep of the dead zone.
pub const STATIC_SPEED_M_S: f64 = 1e-3;

fn speed(fields: &Fields, k: usize) -> f64 {
    (fields.u[k] as f64).hypot(fields.v[k] as f64)
}

fn is_static(fields: &Fields, k: usize) -> bool {
    fields.static_mask[k] == 1.0 || speed(fields, k) < STATIC_SPEED_M_S
}

/// The frames of the obstacles the flow has reached (a cell beside them holds a grain
/// diameter), with their indices.
fn reached<'a>(
    fields: &'a Fields,
    ctx: &'a Context,
) -> impl Iterator<Item = (usize, &'a ObstacleFrame)> + 'a {
    ctx.frames.iter().enumerate().filter_map(|(index, f)| {
        let f = f.as_ref()?;
        let wet = f
            .touching
            .iter()
            .any(|&c| fields.h[c] as f64 >= ctx.grain_diameter_m);
        wet.then_some((index, f))
    })
}

/// Flow diagnostics of the current state (§§7–8, figure 20).
pub fn flow(fields: &Fields, ctx: &Context) -> FlowDiagnostics {
    let g = &ctx.grid;
    let mut obstacles: Vec<ObstacleFlow> = (0..ctx.frames.len())
        .map(|index| ObstacleFlow {
            index,
            ..ObstacleFlow::default()
        })
        .collect();
    for (index, frame) in reached(fields, ctx) {
        obstacle_flow(fields, ctx, frame, &mut obstacles[index]);
    }
    let first = obstacles.first().copied().unwrap_or_default();
    FlowDiagnostics {
        dead_zone_length_m: first.dead_zone_length_m,
        exactly_static_dead_zone_length_m: first.exactly_static_dead_zone_length_m,
        vacuum_length_m: first.vacuum_length_m,
        vacuum_closed: first.vacuum_closed,
        stagnation_thickness_m: first.stagnation_thickness_m,
        corner_thickness_m: first.corner_thickness_m,
        bow_shock_standoff_m: first.bow_shock_standoff_m,
        max_thickness_m: fields.h.iter().fold(0.0f64, |m, h| m.max(*h as f64)),
        static_volume_m3: (0..fields.h.len())
            .filter(|&k| !fields.solid[k] && is_static(fields, k))
            .map(|k| fields.h[k] as f64)
            .sum::<f64>()
            * g.dx
            * g.dy,
        obstacles,
    }
}

/// The diagnostics of one reached obstacle, on its centre line.
fn obstacle_flow(fields: &Fields, ctx: &Context, l: &ObstacleFrame, d: &mut ObstacleFlow) {
    let g = &ctx.grid;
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
    if d.dead_zone_length_m.is_some() {
        let exact = (0..l.front_col)
            .rev()
            .take_while(|&i| {
                fields.static_mask[at(i)] == 1.0 && fields.h[at(i)] as f64 > dead_zone_min
            })
            .count();
        d.exactly_static_dead_zone_length_m = Some(exact as f64 * g.dx);
    }
    // Corner thickness: the block's corner cells, averaged over both sides.
    let corners: Vec<f64> = l.corners.iter().map(|&c| fields.h[c] as f64).collect();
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
    (d.vacuum_length_m, d.vacuum_closed) = vacuum(fields, ctx, l);
}

/// Grain-free (h below one grain diameter) length on the centre line behind the rear face,
/// and whether it closes before the outflow: `(None, Some(false))` if not, `(None, None)`
/// for an obstacle reaching the outflow.
fn vacuum(fields: &Fields, ctx: &Context, l: &ObstacleFrame) -> (Option<f64>, Option<bool>) {
    let nx = fields.cells_x;
    if l.rear_col >= nx {
        return (None, None);
    }
    let row = &fields.h[l.row * nx..(l.row + 1) * nx];
    match (l.rear_col..nx).find(|&i| row[i] as f64 >= ctx.grain_diameter_m) {
        Some(end) => (Some((end - l.rear_col) as f64 * ctx.grid.dx), Some(true)),
        None => (None, Some(false)),
    }
}

/// Median of the deposit thickness far from the obstacles, the inflow and the outflow:
/// x in [0.25 L, 0.9 L] and, with obstacles, rows more than W/4 across the slope from the
/// first one's centre line.
fn far_field_thickness(fields: &Fields, ctx: &Context) -> Option<f64> {
    let g = &ctx.grid;
    let (nx, ny) = (fields.cells_x, fields.cells_y);
    let centre = ctx
        .frames
        .iter()
        .flatten()
        .next()
        .map(|f| g.y_center(f.row));
    let mut values: Vec<f64> = Vec::new();
    for j in 0..ny {
        if let Some(y) = centre
            && (g.y_center(j) - y).abs() < 0.25 * g.width_m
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
    let nx = fields.cells_x;
    let mut obstacles: Vec<ObstacleDeposit> = (0..ctx.frames.len())
        .map(|index| ObstacleDeposit {
            index,
            ..ObstacleDeposit::default()
        })
        .collect();
    for (index, l) in reached(fields, ctx) {
        let d = &mut obstacles[index];
        if ctx.drains {
            // The pile: thicker than the far-field deposit by more than a grain diameter.
            let threshold = far.unwrap_or(0.0) + ctx.grain_diameter_m;
            let row = &fields.h[l.row * nx..(l.row + 1) * nx];
            let tip = (0..l.front_col)
                .rev()
                .take_while(|&i| row[i] as f64 > threshold)
                .last();
            d.pile_length_m = Some(tip.map_or(0.0, |t| (l.front_col - t) as f64 * g.dx));
        }
        (d.vacuum_length_m, d.vacuum_closed) = vacuum(fields, ctx, l);
    }
    let first = obstacles.first().copied().unwrap_or_default();
    DepositDiagnostics {
        time_s,
        pile_length_m: first.pile_length_m,
        vacuum_length_m: first.vacuum_length_m,
        vacuum_closed: first.vacuum_closed,
        max_thickness_m: fields.h.iter().fold(0.0f64, |m, h| m.max(*h as f64)),
        far_field_thickness_m: far,
        volume_m3: fields.h.iter().map(|h| *h as f64).sum::<f64>() * g.dx * g.dy,
        obstacles,
    }
}
