//! The solver against exact solutions, invariants, a naive cell-by-cell reference and the paper's theory.
//!
//! One test crate per layer of the house (each links the library once); each module was a
//! test file of its own.

#[path = "../solver_common/mod.rs"]
mod solver_common;

mod cpu_levels;
mod dead_zone;
mod deposit;
mod exact;
mod invariants;
mod loads;
mod mass;
mod material_bounds;
mod peaks_window;
mod precision;
mod reference;
mod refined_gci;
mod refined_loads;
mod refinement;
mod skipping;
mod symmetry;
mod theory;
mod viscous;
