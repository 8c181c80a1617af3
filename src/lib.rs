//! chuteflow: granular avalanches flowing around obstacles on rough slopes
//! (the depth-averaged model of Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022),
//! as a library, an offline command and an HTTP service.
//!
//! Dependencies point one way: `api` → `jobs`/`storage` → `runner` → `solver`.
//! `solver` and `theory` are pure numerics; `scenario` is the user-facing input;
//! `fields` encodes arrays for download (NPY, raw, PNG).

pub mod api;
pub mod cli;
pub mod config;
pub mod fields;
pub mod jobs;
pub mod runner;
pub mod scenario;
pub mod solver;
pub mod storage;
pub mod theory;
