-- The peak fields of a finished run are blobs of kind 'peak' (idx 0, fields h, speed,
-- pressure, time_h, time_speed, time_pressure). SQLite cannot widen a CHECK constraint, so
-- the table is rebuilt with the same columns and rows.
CREATE TABLE blobs_with_peaks (
    job_seq    INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    kind       TEXT    NOT NULL CHECK (kind IN ('snapshot', 'deposit', 'peak', 'solid')),
    idx        INTEGER NOT NULL,
    field      TEXT    NOT NULL,
    rows       INTEGER NOT NULL,
    cols       INTEGER NOT NULL,
    compressed INTEGER NOT NULL,
    raw_len    INTEGER NOT NULL,
    data       BLOB    NOT NULL,
    chunks     INTEGER NOT NULL DEFAULT 0,
    PRIMARY KEY (job_seq, kind, idx, field)
);
INSERT INTO blobs_with_peaks (job_seq, kind, idx, field, rows, cols, compressed, raw_len, data, chunks)
    SELECT job_seq, kind, idx, field, rows, cols, compressed, raw_len, data, chunks FROM blobs;
DROP TABLE blobs;
ALTER TABLE blobs_with_peaks RENAME TO blobs;
