//! chuteflow: granular avalanches flowing around obstacles on rough slopes
//! (the depth-averaged model of Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022),
//! as a library, an offline command and an HTTP service.
//!
//! Dependencies point one way, from start-up down to the numerics (docs/architecture.md
//! draws the layers): `app` (start-up: the service, worker processes, `copy-store`) →
//! `api` (HTTP) → `jobs` (queue, workers) → `storage` (one handle, SQLite or PostgreSQL) →
//! `run` (the run state machine and its reports) and `study` (design studies: members,
//! search, tables, plots) → `scenario` (input, validation, warnings, planning) → `solver`,
//! `theory` (pure numerics). `encodings` turns arrays and tables into download formats and
//! plots; `cli` holds the offline commands; `config` every setting.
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
