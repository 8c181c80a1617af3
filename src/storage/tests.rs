//! One storage test suite run against both back ends: every whole operation on [`Db`] with
//! the same expectations on a fresh SQLite file and on a fresh PostgreSQL database.
//!
//! The PostgreSQL half needs a server: `CHUTEFLOW_TEST_POSTGRES` names one
//! (`postgres://user:password@127.0.0.1:port/db`, a role that may create databases; `.ci/run`
//! starts a throwaway cluster with `scripts/postgres_throwaway.sh`). Each test makes its own
//! database there. Those tests are `#[ignore]`d so that `cargo test` passes without a server;
//! `.ci/run` runs them with `--ignored`, and they fail if the variable is unset.

mod cases;

use std::time::Duration;

use sqlx::Connection;

use super::{DatabaseTarget, Db, StoreSettings};

const SETTINGS: StoreSettings = StoreSettings {
    connections: 4,
    busy_timeout: Duration::from_secs(10),
};

/// A fresh SQLite database in a temporary directory (kept alive by the returned guard).
pub(super) async fn sqlite() -> (Db, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let target = DatabaseTarget::Sqlite(dir.path().join("store.db"));
    (
        Db::open(&target, SETTINGS).await.expect("SQLite opens"),
        dir,
    )
}

/// A fresh PostgreSQL database on the server `CHUTEFLOW_TEST_POSTGRES` names.
pub(super) async fn postgres() -> (Db, ()) {
    let url = std::env::var("CHUTEFLOW_TEST_POSTGRES").expect(
        "CHUTEFLOW_TEST_POSTGRES must name a PostgreSQL server for these tests \
         (.ci/run starts one: scripts/postgres_throwaway.sh)",
    );
    let target = fresh_postgres_database(&url).await;
    (
        Db::open(&target, SETTINGS).await.expect("PostgreSQL opens"),
        (),
    )
}

/// Creates a database with a new name on the server of `url` and names it.
pub(super) async fn fresh_postgres_database(url: &str) -> DatabaseTarget {
    sqlx::any::install_default_drivers();
    let name = format!("t_{}", uuid::Uuid::new_v4().simple());
    let mut admin = sqlx::AnyConnection::connect(url)
        .await
        .expect("the test server answers");
    sqlx::query(sqlx::AssertSqlSafe(format!("CREATE DATABASE {name}")))
        .execute(&mut admin)
        .await
        .expect("CREATE DATABASE");
    admin.close().await.ok();
    let mut target = url::Url::parse(url).expect("a URL");
    target.set_path(&format!("/{name}"));
    DatabaseTarget::Postgres(target)
}

/// `suite!(case, …)`: for each case in [`cases`], a test on SQLite and one on PostgreSQL.
macro_rules! suite {
    ($($case:ident),* $(,)?) => {
        $(
            mod $case {
                #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
                async fn sqlite() {
                    let (db, _guard) = super::sqlite().await;
                    super::cases::$case(db).await;
                }

                #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
                #[ignore = "needs PostgreSQL: set CHUTEFLOW_TEST_POSTGRES (.ci/run does)"]
                async fn postgres() {
                    let (db, _guard) = super::postgres().await;
                    super::cases::$case(db).await;
                }
            }
        )*
    };
}

suite!(
    insert_claim_and_fairness,
    queue_limit_and_counts,
    lease_expiry_requeues_and_fails,
    fencing_after_loss,
    snapshots_blobs_and_chunks,
    checkpoints_replace,
    complete_and_dismiss,
    studies_members_and_reuse,
    search_state_advances_once,
    listing_filters_and_owners,
    notifications_claimed_once,
    workers_heartbeats,
    competing_claims_never_double,
    copy_store_moves_everything,
    patch_fields_beside_the_base,
);
