//! The offline commands: `run` (one scenario to completion, outputs to a directory), `study`
//! (a design study, member after member) and `bench` (solver throughput on the paper's
//! supercritical case).

mod bench;
mod run;
mod study;

pub use bench::{BenchArgs, BenchResult, bench, bench_scenario, measure};
pub use run::{RunArgs, run};
pub use study::{StudyArgs, study};
