-- Design studies: a named set of member jobs (variants of one scenario, or listed scenarios).
-- A study's status is derived from its members; `dismissed` is set by DELETE /studies/{id}.

CREATE TABLE studies (
    seq        INTEGER PRIMARY KEY AUTOINCREMENT,
    id         TEXT    NOT NULL UNIQUE,
    name       TEXT    NOT NULL,
    -- The study body as submitted (JSON).
    spec       TEXT    NOT NULL,
    -- The varied JSON pointers, in order (JSON array of strings).
    parameters TEXT    NOT NULL,
    created    TEXT    NOT NULL,
    dismissed  INTEGER NOT NULL DEFAULT 0
);

-- Members are ordinary jobs: the study's id, the member's index and its varied values
-- (JSON object: pointer -> value).
ALTER TABLE jobs ADD COLUMN study_id TEXT REFERENCES studies (id);
ALTER TABLE jobs ADD COLUMN study_index INTEGER;
ALTER TABLE jobs ADD COLUMN study_values TEXT;
-- The job whose results a member reused (identical scenario), if any.
ALTER TABLE jobs ADD COLUMN reused_from TEXT;

CREATE INDEX jobs_study ON jobs (study_id, study_index);
-- Finding a finished job with the same canonical scenario (results are reused).
CREATE INDEX jobs_scenario ON jobs (scenario, status);
