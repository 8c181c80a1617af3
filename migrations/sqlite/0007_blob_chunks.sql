-- Large blobs are stored in pieces of at most 256 KiB (`blob_chunks`, in order), so that a
-- download reads and decodes one piece at a time instead of the whole field. `blobs.chunks`
-- counts the pieces; 0 means the bytes are in `blobs.data` itself (small blobs, and every
-- blob written before this migration: both stay readable).
ALTER TABLE blobs ADD COLUMN chunks INTEGER NOT NULL DEFAULT 0;

CREATE TABLE blob_chunks (
    job_seq INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    kind    TEXT    NOT NULL,
    idx     INTEGER NOT NULL,
    field   TEXT    NOT NULL,
    chunk   INTEGER NOT NULL,
    data    BLOB    NOT NULL,
    PRIMARY KEY (job_seq, kind, idx, field, chunk)
);
