//! Can the server write? (issue 31.6) `/health` reported `ok` while every write failed on a
//! full disk: reads still work, so the database check passes. The probe writes a small file
//! beside the database (where SQLite writes its journal) and removes it; a failure makes
//! `/health` say `degraded`, with the reason.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::storage::Db;

/// Bytes the probe writes: a few database pages, what the smallest write transaction needs.
const PROBE_BYTES: usize = 16 * 1024;

/// The probe file of the database at `db`.
fn probe_path(db: &Path) -> PathBuf {
    let mut name = db.file_name().unwrap_or_default().to_os_string();
    name.push(".health-probe");
    db.with_file_name(name)
}

/// Why writes beside the SQLite file of `db` fail, or `None` when they succeed (and on
/// PostgreSQL, whose server reports a full disk on the write itself).
pub async fn write_problem(db: &Db) -> Option<String> {
    let path = probe_path(db.file_path()?);
    let probe = tokio::task::spawn_blocking(move || {
        let written = std::fs::File::create(&path).and_then(|mut f| f.write_all(&[0; PROBE_BYTES]));
        let _ = std::fs::remove_file(&path);
        written.map_err(|e| (e, path))
    });
    match probe.await {
        Ok(Ok(())) => None,
        Ok(Err((e, path))) => Some(format!(
            "writes fail: {} KiB could not be written to {} ({e}); new jobs and results cannot be stored",
            PROBE_BYTES / 1024,
            path.display()
        )),
        Err(e) => Some(format!("the write probe failed: {e}")),
    }
}
