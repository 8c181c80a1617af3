-- Jobs, their stored snapshots/fields (blobs), time-series samples and checkpoints.
-- Times are RFC 3339 UTC strings with microseconds ("2026-01-02T03:04:05.123456Z"),
-- which sort lexically in time order.

CREATE TABLE jobs (
    seq              INTEGER PRIMARY KEY AUTOINCREMENT,
    id               TEXT    NOT NULL UNIQUE,
    process_id       TEXT    NOT NULL,
    status           TEXT    NOT NULL
                     CHECK (status IN ('accepted', 'running', 'successful', 'failed', 'dismissed')),
    scenario         TEXT    NOT NULL,
    message          TEXT,
    created          TEXT    NOT NULL,
    started          TEXT,
    finished         TEXT,
    updated          TEXT    NOT NULL,
    progress         REAL    NOT NULL DEFAULT 0,
    simulated_time_s REAL    NOT NULL DEFAULT 0,
    end_time_s       REAL    NOT NULL,
    step             INTEGER NOT NULL DEFAULT 0,
    eta_s            REAL,
    cell_steps_per_s REAL,
    resumed_from_s   REAL,
    result           TEXT
);

-- FIFO claim of queued jobs and status-filtered listings.
CREATE INDEX jobs_status_created ON jobs (status, created, seq);

-- Stored snapshots (one row per snapshot; the fields are in `blobs`).
CREATE TABLE snapshots (
    job_seq INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    idx     INTEGER NOT NULL,
    time_s  REAL    NOT NULL,
    PRIMARY KEY (job_seq, idx)
);

-- Field arrays: raw little-endian f32 (or u8 for the solid mask), zlib-compressed when large.
-- kind: 'snapshot' (idx = snapshot index), 'deposit' (idx = 0) or 'solid' (idx = 0).
CREATE TABLE blobs (
    job_seq    INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    kind       TEXT    NOT NULL CHECK (kind IN ('snapshot', 'deposit', 'solid')),
    idx        INTEGER NOT NULL,
    field      TEXT    NOT NULL,
    rows       INTEGER NOT NULL,
    cols       INTEGER NOT NULL,
    compressed INTEGER NOT NULL,
    raw_len    INTEGER NOT NULL,
    data       BLOB    NOT NULL,
    PRIMARY KEY (job_seq, kind, idx, field)
);

-- Diagnostics time series, one JSON object per sample.
CREATE TABLE samples (
    job_seq INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    idx     INTEGER NOT NULL,
    data    TEXT    NOT NULL,
    PRIMARY KEY (job_seq, idx)
);

-- The latest checkpoint of a running job (compressed `runner::Run::checkpoint` bytes).
CREATE TABLE checkpoints (
    job_seq INTEGER PRIMARY KEY REFERENCES jobs (seq) ON DELETE CASCADE,
    time_s  REAL    NOT NULL,
    created TEXT    NOT NULL,
    data    BLOB    NOT NULL
);
