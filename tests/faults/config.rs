//! Start-up with bad settings (issue 15.11, 15.13): every one is refused with an error that
//! names it and a non-zero exit, never a panic nor a server that starts anyway.

use crate::common;
use crate::faults_common;

use faults_common::run_to_exit;

/// Starts the binary with one bad setting and checks how it refuses.
fn refused(var: &str, value: &str, named: &str) {
    let (_dir, db) = common::temp_db();
    let (status, log) = run_to_exit(&db, &[(var, value)]);
    let status = status.unwrap_or_else(|| panic!("{var}={value:?}: the server started:\n{log}"));
    assert!(!status.success(), "{var}={value:?} exited 0:\n{log}");
    assert_ne!(status.code(), Some(101), "{var}={value:?} panicked:\n{log}");
    assert!(
        !log.contains("panicked"),
        "{var}={value:?} panicked:\n{log}"
    );
    assert!(
        log.contains(named),
        "{var}={value:?}: the error does not name {named}:\n{log}"
    );
}

#[test]
fn bad_numbers_are_named() {
    for value in ["inf", "1e300", "-1", "NaN", "0"] {
        refused(
            "CHUTEFLOW_CHECKPOINT_INTERVAL_S",
            value,
            "CHUTEFLOW_CHECKPOINT_INTERVAL_S",
        );
    }
    refused(
        "CHUTEFLOW_STORAGE_RETRY_S",
        "inf",
        "CHUTEFLOW_STORAGE_RETRY_S",
    );
    refused(
        "CHUTEFLOW_DB_BUSY_TIMEOUT_S",
        "-3",
        "CHUTEFLOW_DB_BUSY_TIMEOUT_S",
    );
    refused("CHUTEFLOW_MAX_QUEUED", "0", "CHUTEFLOW_MAX_QUEUED");
    refused("CHUTEFLOW_MAX_CELLS", "0", "CHUTEFLOW_MAX_CELLS");
    refused("CHUTEFLOW_MAX_SNAPSHOTS", "0", "CHUTEFLOW_MAX_SNAPSHOTS");
    refused("CHUTEFLOW_DB_CONNECTIONS", "0", "CHUTEFLOW_DB_CONNECTIONS");
    // clap's own parse errors name the flag.
    refused("CHUTEFLOW_WORKERS", "many", "--workers");
    refused("CHUTEFLOW_MAX_BODY_BYTES", "-5", "--max-body-bytes");
}

#[test]
fn bad_places_are_named() {
    refused("CHUTEFLOW_BIND", "not an address", "CHUTEFLOW_BIND");
    refused(
        "CHUTEFLOW_DATABASE",
        "/nonexistent/dir/chuteflow.db",
        "CHUTEFLOW_DATABASE",
    );
    refused(
        "CHUTEFLOW_CORS_ORIGINS",
        "https://ok.example,bad\u{7f}origin",
        "CHUTEFLOW_CORS_ORIGINS",
    );
}

#[test]
fn an_empty_token_is_not_auth_off() {
    refused("CHUTEFLOW_TOKEN", "", "CHUTEFLOW_TOKEN");
    refused("CHUTEFLOW_TOKEN", "  \t ", "CHUTEFLOW_TOKEN");
}

/// An unknown CPU level is a parse error; a level this CPU lacks is refused by name (issue
/// 17; on a machine with every level only the first can be tried).
#[test]
fn bad_cpu_levels_are_named() {
    refused("CHUTEFLOW_CPU_LEVEL", "x86-64-v9", "--cpu-level");
    let lacking = chuteflow::solver::CpuLevel::ALL
        .into_iter()
        .find(|l| !l.is_supported());
    if let Some(level) = lacking {
        refused("CHUTEFLOW_CPU_LEVEL", level.name(), "CHUTEFLOW_CPU_LEVEL");
    }
}
