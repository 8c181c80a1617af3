//! The HTTP API and the offline commands against the real app or binary, each on a random loopback port with a temporary SQLite database.
//!
//! One test crate per layer of the house (each links the library once); each module was a
//! test file of its own.

#[path = "../common/mod.rs"]
mod common;

mod callbacks;
mod callbacks_tls;
mod cli_study;
mod convergence;
mod finest;
mod fleet;
mod jobs;
mod loads;
mod obstacles;
mod ogc;
mod ogc_results;
mod pictures;
mod restart;
mod search_grid;
mod service;
mod spec;
mod studies;
mod study_report;
mod study_search;
mod study_warnings;
