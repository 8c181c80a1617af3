//! Moving a store into another (`chuteflow copy-store`): every study and every job with
//! everything stored of it (snapshots, fields and their chunks, samples, the checkpoint, the
//! execute request and its callback bookkeeping), from either back end into either.
//!
//! Idempotent: a study or job already in the target (by its id) is left as it is and
//! counted, so a copy that was interrupted is finished by running it again. Each job is
//! copied in one transaction of the target with its rows, so an interruption leaves no half
//! job. Jobs get the target's own sequence numbers (the target may hold jobs of its own);
//! ids, times, results and field bytes are copied as stored. A job the source left running
//! is queued again in the target (its checkpoint is copied with it, so it resumes), as a
//! SQLite server does with its own at start-up. Worker heartbeats are not copied: they are
//! the old store's processes.

use std::collections::BTreeMap;

use futures_util::TryStreamExt;
use sqlx::any::AnyRow;
use sqlx::{AssertSqlSafe, Row};

use super::{Db, StorageError};

/// How a column is read and written (the schema's types, on both back ends).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Int,
    Real,
    Text,
    Bytes,
}

/// A table's copied columns (besides `seq`, and a child table's `job_seq`).
pub(super) struct Table {
    pub name: &'static str,
    pub columns: &'static [(&'static str, Kind)],
}

use Kind::{Bytes, Int, Real, Text};

pub(super) const STUDIES: Table = Table {
    name: "studies",
    columns: &[
        ("id", Text),
        ("name", Text),
        ("spec", Text),
        ("parameters", Text),
        ("created", Text),
        ("dismissed", Int),
        ("search", Text),
        ("owner", Text),
    ],
};

pub(super) const JOBS: Table = Table {
    name: "jobs",
    columns: &[
        ("id", Text),
        ("process_id", Text),
        ("status", Text),
        ("scenario", Text),
        ("message", Text),
        ("created", Text),
        ("started", Text),
        ("finished", Text),
        ("updated", Text),
        ("progress", Real),
        ("simulated_time_s", Real),
        ("end_time_s", Real),
        ("step", Int),
        ("eta_s", Real),
        ("cell_steps_per_s", Real),
        ("resumed_from_s", Real),
        ("result", Text),
        ("study_id", Text),
        ("study_index", Int),
        ("study_values", Text),
        ("study_label", Text),
        ("reused_from", Text),
        ("lease", Text),
        ("owner", Text),
        ("lease_expires", Real),
        ("attempts", Int),
        ("lost_leases", Int),
        ("worker", Text),
        ("attempt_workers", Text),
        ("cell_steps", Int),
    ],
};

/// The tables of a job's rows, each keyed by `job_seq`.
pub(super) const JOB_ROWS: [Table; 7] = [
    Table {
        name: "snapshots",
        columns: &[("idx", Int), ("time_s", Real)],
    },
    Table {
        name: "blobs",
        columns: &[
            ("kind", Text),
            ("idx", Int),
            ("field", Text),
            ("rows", Int),
            ("cols", Int),
            ("compressed", Int),
            ("raw_len", Int),
            ("data", Bytes),
            ("chunks", Int),
        ],
    },
    Table {
        name: "blob_chunks",
        columns: &[
            ("kind", Text),
            ("idx", Int),
            ("field", Text),
            ("chunk", Int),
            ("data", Bytes),
        ],
    },
    Table {
        name: "field_patches",
        columns: &[
            ("patch", Int),
            ("i0", Int),
            ("j0", Int),
            ("i1", Int),
            ("j1", Int),
            ("ratio", Int),
            ("x0_m", Real),
            ("y0_m", Real),
            ("dx_m", Real),
            ("dy_m", Real),
        ],
    },
    Table {
        name: "samples",
        columns: &[("idx", Int), ("data", Text)],
    },
    Table {
        name: "checkpoints",
        columns: &[("time_s", Real), ("created", Text), ("data", Bytes)],
    },
    Table {
        name: "executions",
        columns: &[("request", Text), ("notified", Text)],
    },
];

/// Tables a copy leaves out, and why: a test holds every table of the schema to this list
/// or to the copied ones.
#[cfg_attr(not(test), allow(dead_code))]
pub(super) const NOT_COPIED: [&str; 1] = ["workers"];

/// What a copy did.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct CopyCounts {
    pub studies_copied: u64,
    pub studies_present: u64,
    pub jobs_copied: u64,
    pub jobs_present: u64,
    /// Jobs the source left running, queued again in the target.
    pub jobs_requeued: u64,
    /// Rows copied with the jobs, per table.
    pub rows: BTreeMap<&'static str, u64>,
}

/// One stored value, as its column's kind reads it.
enum Cell {
    Int(Option<i64>),
    Real(Option<f64>),
    Text(Option<String>),
    Bytes(Option<Vec<u8>>),
}

fn read(row: &AnyRow, columns: &[(&str, Kind)]) -> Result<Vec<Cell>, StorageError> {
    columns
        .iter()
        .map(|&(name, kind)| {
            Ok(match kind {
                Int => Cell::Int(row.try_get(name)?),
                Real => Cell::Real(row.try_get(name)?),
                Text => Cell::Text(row.try_get(name)?),
                Bytes => Cell::Bytes(row.try_get(name)?),
            })
        })
        .collect()
}

fn bind<'q>(
    mut q: sqlx::query::Query<'q, sqlx::Any, sqlx::any::AnyArguments>,
    cells: Vec<Cell>,
) -> sqlx::query::Query<'q, sqlx::Any, sqlx::any::AnyArguments> {
    for cell in cells {
        q = match cell {
            Cell::Int(v) => q.bind(v),
            Cell::Real(v) => q.bind(v),
            Cell::Text(v) => q.bind(v),
            Cell::Bytes(v) => q.bind(v),
        };
    }
    q
}

fn names(columns: &[(&str, Kind)]) -> String {
    columns.iter().map(|c| c.0).collect::<Vec<_>>().join(", ")
}

/// `$first, $first+1, …` for `n` values.
fn params(first: usize, n: usize) -> String {
    (first..first + n)
        .map(|i| format!("${i}"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Db {
    /// Copies every study and job of this store into `to` ([the module](self)).
    pub async fn copy_into(&self, to: &Db) -> Result<CopyCounts, StorageError> {
        let mut counts = CopyCounts::default();
        self.copy_studies(to, &mut counts).await?;
        let jobs: Vec<(i64, String)> = sqlx::query_as("SELECT seq, id FROM jobs ORDER BY seq")
            .fetch_all(&self.pool)
            .await?;
        for (seq, id) in jobs {
            self.copy_job(to, seq, &id, &mut counts).await?;
        }
        Ok(counts)
    }

    async fn copy_studies(&self, to: &Db, counts: &mut CopyCounts) -> Result<(), StorageError> {
        let cols = STUDIES.columns;
        let select = format!("SELECT {} FROM studies ORDER BY seq", names(cols));
        let insert = format!(
            "INSERT INTO studies ({}) VALUES ({}) ON CONFLICT (id) DO NOTHING",
            names(cols),
            params(1, cols.len())
        );
        let mut rows = sqlx::query(AssertSqlSafe(select)).fetch(&self.pool);
        while let Some(row) = rows.try_next().await? {
            let done = bind(
                sqlx::query(AssertSqlSafe(insert.clone())),
                read(&row, cols)?,
            )
            .execute(&to.pool)
            .await?;
            match done.rows_affected() {
                0 => counts.studies_present += 1,
                _ => counts.studies_copied += 1,
            }
        }
        Ok(())
    }

    /// Copies one job and its rows in one transaction of `to`, unless `to` has it.
    async fn copy_job(
        &self,
        to: &Db,
        seq: i64,
        id: &str,
        counts: &mut CopyCounts,
    ) -> Result<(), StorageError> {
        let cols = JOBS.columns;
        let select = format!("SELECT {} FROM jobs WHERE seq = $1", names(cols));
        let Some(row) = sqlx::query(AssertSqlSafe(select))
            .bind(seq)
            .fetch_optional(&self.pool)
            .await?
        else {
            return Ok(()); // deleted since it was listed
        };
        let mut tx = to.write_tx().await?;
        let insert = format!(
            "INSERT INTO jobs ({}) VALUES ({}) ON CONFLICT (id) DO NOTHING RETURNING seq",
            names(cols),
            params(1, cols.len())
        );
        let new_seq: Option<i64> = bind(sqlx::query(AssertSqlSafe(insert)), read(&row, cols)?)
            .fetch_optional(&mut *tx)
            .await?
            .map(|r| r.try_get(0))
            .transpose()?;
        let Some(new_seq) = new_seq else {
            counts.jobs_present += 1;
            tracing::debug!(job = id, "already in the target");
            return Ok(());
        };
        for table in &JOB_ROWS {
            let copied = self.copy_rows(&mut tx, table, seq, new_seq).await?;
            *counts.rows.entry(table.name).or_default() += copied;
        }
        let requeued = sqlx::query(
            "UPDATE jobs SET status = 'accepted', message = $1, eta_s = NULL, lease = NULL, \
             lease_expires = NULL WHERE seq = $2 AND status = 'running'",
        )
        .bind("queued again: it was running when its store was copied here")
        .bind(new_seq)
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        counts.jobs_copied += 1;
        counts.jobs_requeued += requeued.rows_affected();
        Ok(())
    }

    /// Copies the rows of `table` of job `seq` as rows of job `new_seq` in `tx`, streamed
    /// (one row in memory at a time).
    async fn copy_rows(
        &self,
        tx: &mut sqlx::Transaction<'static, sqlx::Any>,
        table: &Table,
        seq: i64,
        new_seq: i64,
    ) -> Result<u64, StorageError> {
        let cols = table.columns;
        let select = format!(
            "SELECT {} FROM {} WHERE job_seq = $1",
            names(cols),
            table.name
        );
        let insert = format!(
            "INSERT INTO {} (job_seq, {}) VALUES ($1, {})",
            table.name,
            names(cols),
            params(2, cols.len())
        );
        let mut rows = sqlx::query(AssertSqlSafe(select))
            .bind(seq)
            .fetch(&self.pool);
        let mut copied = 0;
        while let Some(row) = rows.try_next().await? {
            let q = sqlx::query(AssertSqlSafe(insert.clone())).bind(new_seq);
            bind(q, read(&row, cols)?).execute(&mut **tx).await?;
            copied += 1;
        }
        Ok(copied)
    }

    /// The tables of this store's schema (besides the migrations' own), for checking the
    /// copy's lists against it.
    #[cfg(test)]
    pub(super) async fn table_columns(
        &self,
    ) -> Result<BTreeMap<String, Vec<String>>, StorageError> {
        let tables: Vec<(String, String)> =
            match self.backend {
                super::Backend::Sqlite => {
                    sqlx::query_as(
                        "SELECT m.name, p.name FROM sqlite_master m, pragma_table_info(m.name) p \
                     WHERE m.type = 'table' AND m.name NOT LIKE 'sqlite_%' \
                     AND m.name NOT LIKE '_sqlx%' ORDER BY m.name, p.cid",
                    )
                    .fetch_all(&self.pool)
                    .await?
                }
                super::Backend::Postgres => sqlx::query_as(
                    "SELECT table_name::text, column_name::text FROM information_schema.columns \
                     WHERE table_schema = current_schema() AND table_name NOT LIKE '\\_sqlx%' \
                     ORDER BY table_name, ordinal_position",
                )
                .fetch_all(&self.pool)
                .await?,
            };
        let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for (table, column) in tables {
            out.entry(table).or_default().push(column);
        }
        Ok(out)
    }
}
