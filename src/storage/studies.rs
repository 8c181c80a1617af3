//! Studies and their member jobs. A study row holds the body as submitted and the varied
//! pointers; members are ordinary job rows carrying the study's id, their index and values.
//! A member whose scenario equals that of a successful job reuses its result and outputs
//! (copied, so that dismissing one never touches the other).

use serde::Serialize;
use sqlx::AnyConnection;

use super::jobs::dismiss_in;
use super::rows::JobRow;
use super::status::Flag;
use super::{Db, JobStatus, StorageError, now};
use crate::study::names;

/// A study's row.
#[derive(Debug, Clone, PartialEq, sqlx::FromRow, Serialize)]
pub struct StudyRow {
    pub seq: i64,
    pub id: String,
    pub name: String,
    /// The study body as submitted (JSON).
    pub spec: String,
    /// The varied pointers (JSON array).
    pub parameters: String,
    pub created: String,
    #[sqlx(try_from = "Flag")]
    pub dismissed: bool,
    /// The search and its state (JSON), for a search study.
    pub search: Option<String>,
    /// The client that submitted the study (its members are that client's too), if named.
    pub owner: Option<String>,
}

/// A member to insert.
pub struct NewMember {
    pub job_id: String,
    pub scenario_json: String,
    pub end_time_s: f64,
    /// pointer → value (JSON object).
    pub values_json: String,
    /// What the member is beside its study ([`crate::study::names::member_what`]): with the
    /// study's name and the member's index, its stored label.
    pub what: String,
}

/// A study to insert.
pub struct NewStudy<'a> {
    pub id: &'a str,
    pub name: &'a str,
    pub spec_json: &'a str,
    pub parameters_json: &'a str,
    /// The search and its initial state (JSON), for a search study.
    pub search_json: Option<&'a str>,
    pub process_id: &'a str,
    pub members: Vec<NewMember>,
    /// The submitting client, if named.
    pub owner: Option<&'a str>,
}

/// A member's job with what the study tables need.
#[derive(Debug, Clone)]
pub struct MemberRow {
    pub job: JobRow,
    pub values_json: Option<String>,
    pub result_json: Option<String>,
    /// The job whose results this member reused, if any.
    pub reused_from: Option<String>,
}

/// The columns of [`StudyRow`].
macro_rules! study_columns {
    () => {
        "seq, id, name, spec, parameters, created, dismissed, search, owner"
    };
}

impl Db {
    /// Stores a study and all its members in one transaction: members with the scenario of
    /// a successful job reuse its results, the others are queued.
    pub async fn insert_study(&self, s: NewStudy<'_>) -> Result<StudyRow, StorageError> {
        let mut tx = self.write_tx().await?;
        let t = now();
        let row: StudyRow = sqlx::query_as(concat!(
            "INSERT INTO studies (id, name, spec, parameters, created, search, owner) \
             VALUES ($1, $2, $3, $4, $5, $6, $7) \
             RETURNING ",
            study_columns!()
        ))
        .bind(s.id)
        .bind(s.name)
        .bind(s.spec_json)
        .bind(s.parameters_json)
        .bind(&t)
        .bind(s.search_json)
        .bind(s.owner)
        .fetch_one(&mut *tx)
        .await?;
        for (index, m) in s.members.iter().enumerate() {
            let label = names::member_name(s.name, index, &m.what);
            insert_member(&mut tx, s.id, s.process_id, (index, &label), m, &t).await?;
        }
        tx.commit().await?;
        Ok(row)
    }

    /// The searches still going on: (study id, study body, search JSON) of the search studies
    /// neither dismissed nor done.
    pub async fn active_searches(&self) -> Result<Vec<(String, String, String)>, StorageError> {
        let searches: Vec<(String, String, String)> = sqlx::query_as(
            "SELECT id, spec, search FROM studies WHERE search IS NOT NULL AND dismissed = 0 \
             ORDER BY seq",
        )
        .fetch_all(&self.pool)
        .await?;
        let done = |search: &str| {
            serde_json::from_str::<serde_json::Value>(search)
                .is_ok_and(|v| v["done"].as_bool() == Some(true))
        };
        Ok(searches.into_iter().filter(|(_, _, s)| !done(s)).collect())
    }

    /// Stores a search's new state and, when it goes on, its next member (queued, or reusing
    /// an identical finished job) after the study's last, in one transaction; nothing when
    /// the study was dismissed meanwhile or its state is no longer `previous_json` (another
    /// process advanced it first: each finished member advances a search exactly once,
    /// whichever process sees it). Whether the state was stored.
    pub async fn advance_search(
        &self,
        study_id: &str,
        process_id: &str,
        previous_json: &str,
        search_json: &str,
        next: Option<NewMember>,
    ) -> Result<bool, StorageError> {
        let mut tx = self.write_tx().await?;
        let stored = sqlx::query(
            "UPDATE studies SET search = $1 WHERE id = $2 AND dismissed = 0 AND search = $3",
        )
        .bind(search_json)
        .bind(study_id)
        .bind(previous_json)
        .execute(&mut *tx)
        .await?;
        if stored.rows_affected() == 0 {
            return Ok(false);
        }
        if let Some(m) = next {
            let (index, name): (i64, String) = sqlx::query_as(
                "SELECT (SELECT COALESCE(MAX(study_index) + 1, 0) FROM jobs WHERE study_id = $1), \
                 name FROM studies WHERE id = $1",
            )
            .bind(study_id)
            .fetch_one(&mut *tx)
            .await?;
            let index = index as usize;
            let label = names::member_name(&name, index, &m.what);
            insert_member(&mut tx, study_id, process_id, (index, &label), &m, &now()).await?;
        }
        tx.commit().await?;
        Ok(true)
    }

    /// Studies newest first (only those of `owner` when given), starting below the cursor
    /// `before_seq`; at most `limit`.
    pub async fn list_studies(
        &self,
        owner: Option<&str>,
        before_seq: Option<i64>,
        limit: u32,
    ) -> Result<Vec<StudyRow>, StorageError> {
        Ok(sqlx::query_as(concat!(
            "SELECT ",
            study_columns!(),
            " FROM studies WHERE ($1 IS NULL OR seq < $1) AND ($3 IS NULL OR owner = $3) \
             ORDER BY seq DESC LIMIT $2"
        ))
        .bind(before_seq)
        .bind(i64::from(limit))
        .bind(owner)
        .fetch_all(&self.pool)
        .await?)
    }

    /// A study's row.
    pub async fn study(&self, id: &str) -> Result<Option<StudyRow>, StorageError> {
        Ok(sqlx::query_as(concat!(
            "SELECT ",
            study_columns!(),
            " FROM studies WHERE id = $1"
        ))
        .bind(id)
        .fetch_optional(&self.pool)
        .await?)
    }

    /// A study's members in index order, with the results of the successful ones when
    /// `with_results`.
    pub async fn study_members(
        &self,
        study_id: &str,
        with_results: bool,
    ) -> Result<Vec<MemberRow>, StorageError> {
        let jobs: Vec<JobRow> = sqlx::query_as(concat!(
            "SELECT ",
            super::rows::status_columns!(),
            " FROM jobs WHERE study_id = $1 ORDER BY study_index"
        ))
        .bind(study_id)
        .fetch_all(&self.pool)
        .await?;
        let extra: Vec<(Option<String>, Option<String>, Option<String>)> = sqlx::query_as(
            "SELECT study_values, CASE WHEN $2 THEN result END, reused_from FROM jobs \
             WHERE study_id = $1 ORDER BY study_index",
        )
        .bind(study_id)
        .bind(with_results)
        .fetch_all(&self.pool)
        .await?;
        Ok(jobs
            .into_iter()
            .zip(extra)
            .map(|(job, (values_json, result_json, reused_from))| MemberRow {
                job,
                values_json,
                result_json,
                reused_from,
            })
            .collect())
    }

    /// Dismisses a study and every member (each as `DELETE /jobs/{id}` would); returns the
    /// ids of members that were running (their workers are to be told), or `None` for an
    /// unknown study.
    pub async fn dismiss_study(&self, id: &str) -> Result<Option<Vec<String>>, StorageError> {
        let mut tx = self.write_tx().await?;
        let found = sqlx::query("UPDATE studies SET dismissed = 1 WHERE id = $1")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        if found.rows_affected() == 0 {
            return Ok(None);
        }
        let members: Vec<(i64, String, JobStatus)> =
            sqlx::query_as("SELECT seq, id, status FROM jobs WHERE study_id = $1")
                .bind(id)
                .fetch_all(&mut *tx)
                .await?;
        let mut running = Vec::new();
        for (seq, job_id, status) in members {
            if status == JobStatus::Running {
                running.push(job_id);
            }
            dismiss_in(&mut tx, seq, status).await?;
        }
        tx.commit().await?;
        Ok(Some(running))
    }
}

/// Inserts member `index` with its `label` (owned by the study's owner): reusing a successful
/// job with the same scenario, or queued.
async fn insert_member(
    tx: &mut AnyConnection,
    study_id: &str,
    process_id: &str,
    (index, label): (usize, &str),
    m: &NewMember,
    t: &str,
) -> sqlx::Result<()> {
    let source: Option<(i64, String, Option<String>)> = sqlx::query_as(
        "SELECT seq, id, result FROM jobs WHERE scenario = $1 AND status = 'successful' \
         ORDER BY seq DESC LIMIT 1",
    )
    .bind(&m.scenario_json)
    .fetch_optional(&mut *tx)
    .await?;
    let (status, message) = match &source {
        // The member's own identity (issue 31.6): the job it reuses (maybe another
        // owner's) is not named, and its run group says it was reused, not solved.
        Some(_) => (
            "successful",
            "finished: reused the results of an earlier run of the identical scenario".to_string(),
        ),
        None => ("accepted", "queued".to_string()),
    };
    let (seq,): (i64,) = sqlx::query_as(
        "INSERT INTO jobs (id, process_id, status, scenario, message, created, updated, end_time_s, \
         study_id, study_index, study_values, study_label, owner) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, (SELECT owner FROM studies WHERE id = $9)) \
         RETURNING seq",
    )
    .bind(&m.job_id)
    .bind(process_id)
    .bind(status)
    .bind(&m.scenario_json)
    .bind(&message)
    .bind(t)
    .bind(t)
    .bind(m.end_time_s)
    .bind(study_id)
    .bind(index as i64)
    .bind(&m.values_json)
    .bind(label)
    .fetch_one(&mut *tx)
    .await?;
    let Some((from_seq, from_id, result)) = source else {
        return Ok(());
    };
    sqlx::query(
        "UPDATE jobs SET (result, started, finished, progress, simulated_time_s, step, eta_s, \
         cell_steps_per_s, reused_from) = (SELECT $1, $2, $2, 100, simulated_time_s, step, 0, \
         0.0, $3 FROM jobs WHERE seq = $4) WHERE seq = $5",
    )
    .bind(result.as_deref().map(reused_result))
    .bind(t)
    .bind(&from_id)
    .bind(from_seq)
    .bind(seq)
    .execute(&mut *tx)
    .await?;
    for copy in [
        "INSERT INTO blobs (job_seq, kind, idx, field, rows, cols, compressed, raw_len, data, chunks) \
         SELECT $1, kind, idx, field, rows, cols, compressed, raw_len, data, chunks FROM blobs WHERE job_seq = $2",
        "INSERT INTO blob_chunks (job_seq, kind, idx, field, chunk, data) \
         SELECT $1, kind, idx, field, chunk, data FROM blob_chunks WHERE job_seq = $2",
        "INSERT INTO field_patches (job_seq, patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m) \
         SELECT $1, patch, i0, j0, i1, j1, ratio, x0_m, y0_m, dx_m, dy_m FROM field_patches WHERE job_seq = $2",
        "INSERT INTO snapshots (job_seq, idx, time_s) SELECT $1, idx, time_s FROM snapshots WHERE job_seq = $2",
        "INSERT INTO samples (job_seq, idx, data) SELECT $1, idx, data FROM samples WHERE job_seq = $2",
    ] {
        sqlx::query(copy)
            .bind(seq)
            .bind(from_seq)
            .execute(&mut *tx)
            .await?;
    }
    Ok(())
}

/// A reused result as the member's own: its run group says it was reused and took no
/// solving time (the source job's wall time and speed are not the member's).
fn reused_result(result: &str) -> String {
    let Ok(mut value) = serde_json::from_str::<serde_json::Value>(result) else {
        return result.to_string();
    };
    if let Some(run) = value
        .get_mut("run")
        .and_then(serde_json::Value::as_object_mut)
    {
        run.insert("wall_time_s".into(), 0.0.into());
        run.insert("cell_steps_per_s".into(), 0.0.into());
        run.insert("reused".into(), true.into());
    }
    value.to_string()
}
