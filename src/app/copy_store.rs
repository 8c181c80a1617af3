//! `chuteflow copy-store --from … --to …`: moves a store's studies and jobs into another
//! ([`crate::storage::Db::copy_into`]), e.g. from the embedded SQLite file to PostgreSQL,
//! and prints what it copied as JSON.

use std::time::Duration;

use anyhow::Context;

use crate::config::CopyStoreArgs;
use crate::storage::{Db, StoreSettings};

const SETTINGS: StoreSettings = StoreSettings {
    connections: 2,
    busy_timeout: Duration::from_secs(10),
};

/// Runs the copy on its own runtime.
pub fn copy_store_blocking(args: CopyStoreArgs) -> anyhow::Result<()> {
    let (from, to) = args.targets()?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let source = Db::open(&from, SETTINGS)
            .await
            .with_context(|| format!("opening --from {}", from.redacted()))?;
        let target = Db::open(&to, SETTINGS)
            .await
            .with_context(|| format!("opening --to {}", to.redacted()))?;
        tracing::info!(from = %from.redacted(), to = %to.redacted(), "copying");
        let counts = source.copy_into(&target).await.context("copying")?;
        source.close().await;
        target.close().await;
        let report = serde_json::json!({
            "from": from.redacted(),
            "to": to.redacted(),
            "copied": counts,
        });
        println!("{}", serde_json::to_string_pretty(&report)?);
        Ok(())
    })
}
