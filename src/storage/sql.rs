//! The phrases of SQL that differ between the back ends; every other query is one text for
//! both (`$N` parameters, `ON CONFLICT`, `RETURNING`, `CASE`, `COALESCE`).

/// A storage back end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// One SQLite file, one server process (the embedded default).
    Sqlite,
    /// A PostgreSQL server shared by any number of API and worker processes.
    Postgres,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Sqlite => "sqlite",
            Backend::Postgres => "postgres",
        }
    }

    /// The statement that opens a write transaction. SQLite's `BEGIN IMMEDIATE` takes the
    /// write lock up front, so a transaction that reads before it writes waits (busy
    /// timeout) for other writers instead of failing when it upgrades its lock; PostgreSQL
    /// locks rows as it goes.
    pub(super) fn begin_write(self) -> &'static str {
        match self {
            Backend::Sqlite => "BEGIN IMMEDIATE",
            Backend::Postgres => "BEGIN",
        }
    }

    /// Seconds since 1970 by the database's clock (leases and heartbeats use the one clock
    /// every process shares, not each machine's own).
    pub(super) fn now_epoch_s(self) -> &'static str {
        match self {
            Backend::Sqlite => "((julianday('now') - 2440587.5) * 86400.0)",
            Backend::Postgres => "CAST(EXTRACT(EPOCH FROM clock_timestamp()) AS DOUBLE PRECISION)",
        }
    }

    /// Seconds from the stored time `earlier` to the stored time `later` (RFC 3339 texts).
    pub(super) fn seconds_between(self, later: &str, earlier: &str) -> String {
        match self {
            Backend::Sqlite => format!("((julianday({later}) - julianday({earlier})) * 86400.0)"),
            Backend::Postgres => format!(
                "CAST(EXTRACT(EPOCH FROM (CAST({later} AS TIMESTAMPTZ) - CAST({earlier} AS TIMESTAMPTZ))) AS DOUBLE PRECISION)"
            ),
        }
    }

    /// What a claim's row choice appends so that competing workers skip each other's rows
    /// instead of waiting on them; SQLite serialises writers with `BEGIN IMMEDIATE`.
    pub(super) fn skip_locked(self) -> &'static str {
        match self {
            Backend::Sqlite => "",
            Backend::Postgres => " FOR UPDATE SKIP LOCKED",
        }
    }
}

/// `$first, $first+1, …` for `n` parameters (an `IN (…)` list).
pub(super) fn parameters(first: usize, n: usize) -> String {
    (first..first + n)
        .map(|i| format!("${i}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    #[test]
    fn parameter_lists() {
        assert_eq!(super::parameters(3, 2), "$3, $4");
        assert_eq!(super::parameters(1, 0), "");
    }
}
