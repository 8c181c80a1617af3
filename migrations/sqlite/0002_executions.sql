-- What an execute request asked for besides its inputs (OGC `response`, `outputs` and
-- `subscriber`, as JSON), and how far its subscriber has been told of the job's status.
-- `notified` is the last status the subscriber's callbacks were sent for; NULL when there is
-- no subscriber or it has been told of a final status.

CREATE TABLE executions (
    job_seq  INTEGER PRIMARY KEY REFERENCES jobs (seq) ON DELETE CASCADE,
    request  TEXT    NOT NULL,
    notified TEXT
);

-- The callback notifier's poll reads only the jobs whose subscriber may still be told.
CREATE INDEX executions_to_notify ON executions (job_seq) WHERE notified IS NOT NULL;
