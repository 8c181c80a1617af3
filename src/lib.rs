//! chuteflow: granular avalanches flowing around obstacles on rough slopes
//! (the depth-averaged model of Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022),
//! as a library, an offline command and an HTTP service.
//!
//! Dependencies point one way:
//! `app` (start-up) → `api` (HTTP) → `jobs` (queue, workers) → `storage` (one handle) →
//! `run` (the run state machine and its reports) → `study` (design studies: members,
//! tables, plots) → `scenario` (input, validation, planning)
//! → `solver`, `theory` (pure numerics). `encodings` turns arrays and tables into download
//! formats (NPY, raw, PNG, CSV); `cli` holds the offline commands.
//!
//! `storage` and `jobs` are internal: the binary and the tests reach the service through
//! [`app::Application`].

pub mod api;
pub mod app;
pub mod cli;
pub mod config;
pub mod encodings;
pub(crate) mod jobs;
pub mod run;
pub mod scenario;
pub mod solver;
pub(crate) mod storage;
pub mod study;
pub mod theory;
