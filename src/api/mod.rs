//! The HTTP API (OGC API – Processes conventions).

use crate::config::ServeArgs;

/// Builds a tokio runtime and serves until SIGINT/SIGTERM.
pub fn serve_blocking(args: ServeArgs) -> anyhow::Result<()> {
    let _ = args;
    todo!("service helper")
}
