//! What a step costs on this machine: the cost estimate's model of the solver's speed
//! (docs/performance.md, "The cost estimate's model"). A sweep costs a time per cell update
//! and a time per grid row on one thread, a second thread adds a fixed share of the first's
//! speed, and a refined step adds serial interface work for the base cells under each patch.
//! Fitted to `chuteflow bench` and to the paper cases' runs on the 2-core machine of the
//! docs; skipped static tiles count in full, so a run that skips many is estimated high.

use crate::solver::refine::{CellRect, RATIO};

/// Sweep time per cell update on one thread (s): `chuteflow bench --threads 1` with the
/// contact flux at rows of 282–1200 cells fits 7.0 ns per cell (Kurganov–Tadmor is 4–6 %
/// cheaper; the estimate takes the dearer flux).
pub const CELL_UPDATE_S: f64 = 7.0e-9;
/// Sweep time per grid row and step on one thread (s): a row's set-up and its loops' scalar
/// remainders, which make a short row dear per cell (the same fit: 1.1 µs).
pub const ROW_UPDATE_S: f64 = 1.1e-6;
/// Interface work per base step for each base cell under a patch (s): its ghost values and
/// flux registers on the calling thread while the others wait, refluxing, and averaging
/// down on the team (the supercritical default timed by section: 1.0 + 2.2 + 0.1 + 1.8 s
/// over 18 166 base steps with 15 600 base cells under the patch, docs/performance.md).
pub const INTERFACE_PER_COVERED_CELL_S: f64 = 1.8e-8;
/// Each solver thread's share of one thread's sweep speed when several run: the uniform
/// 1200 × 360 run is 1.55 × faster on 2 threads than on 1.
pub const THREAD_EFFICIENCY: f64 = 0.775;

/// Seconds of one base step of an `nx` × `ny` grid refined by `patches`, each taking
/// `sub_steps` sub-steps of its fine grid (`solver::refine`), on `threads` solver threads.
pub fn base_step_s(
    (nx, ny): (usize, usize),
    patches: &[CellRect],
    sub_steps: usize,
    threads: usize,
) -> f64 {
    let sweep =
        |cols: usize, rows: usize| rows as f64 * (ROW_UPDATE_S + cols as f64 * CELL_UPDATE_S);
    let mut parallel = sweep(nx, ny);
    let mut serial = 0.0;
    for p in patches {
        let (cols, rows) = p.size();
        parallel += sub_steps as f64 * sweep(RATIO * cols, RATIO * rows);
        serial += (cols * rows) as f64 * INTERFACE_PER_COVERED_CELL_S;
    }
    parallel / speed_up(threads) + serial
}

/// A sweep's speed on `threads` threads over its speed on one.
fn speed_up(threads: usize) -> f64 {
    if threads <= 1 {
        1.0
    } else {
        threads as f64 * THREAD_EFFICIENCY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model against the runs it was fitted to (docs/performance.md): the uniform
    /// 1200 × 360 grid at 3.4 ms a step on one thread and 1.55 × less on two; a patch adds
    /// its sweeps and its serial interface work, which a second thread does not speed up.
    #[test]
    fn a_step_costs_its_rows_cells_and_interface() {
        let one = base_step_s((1200, 360), &[], 2, 1);
        assert!(
            (one - 360.0 * (1.1e-6 + 1200.0 * 7.0e-9)).abs() < 1e-15,
            "{one}"
        );
        let two = base_step_s((1200, 360), &[], 2, 2);
        assert!((one / two - 1.55).abs() < 1e-12, "{}", one / two);
        let patch = CellRect {
            i0: 10,
            j0: 20,
            i1: 110,
            j1: 70,
        };
        let refined = base_step_s((600, 180), &[patch], 2, 2);
        let sweeps = base_step_s((600, 180), &[], 2, 1) + 2.0 * base_step_s((200, 100), &[], 2, 1);
        let serial = 5000.0 * INTERFACE_PER_COVERED_CELL_S;
        assert!(
            (refined - (sweeps / 1.55 + serial)).abs() < 1e-15,
            "{refined}"
        );
        // One sub-step costs one fine sweep less.
        let once = base_step_s((600, 180), &[patch], 1, 2);
        let fine = base_step_s((200, 100), &[], 1, 2);
        assert!((refined - once - fine).abs() < 1e-15);
    }
}
