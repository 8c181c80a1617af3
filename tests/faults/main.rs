//! Faults and abuse against the real `chuteflow` binary: kill -9, full disks, locked databases, bad configuration, slow and hostile clients.
//!
//! One test crate per layer of the house (each links the library once); each module was a
//! test file of its own.

#[path = "../common/mod.rs"]
mod common;
#[path = "../faults_common/mod.rs"]
mod faults_common;

mod api;
mod config;
mod downloads;
mod fleet;
mod http;
mod large_downloads;
mod moving;
mod smaller;
mod stop;
mod storage;
mod users;
