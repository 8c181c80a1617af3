-- Leases that expire, so that any number of worker processes can share one queue: a claim
-- sets `lease_expires` (seconds since 1970 by the database's clock) and the holder renews it
-- while it solves; a job whose lease has expired (its worker was killed, lost its machine or
-- was paused) is claimed again by another worker and resumed from its last checkpoint.
-- `attempts` counts claims, `lost_leases` the claims that ended by expiry (a job that keeps
-- killing workers fails after CHUTEFLOW_MAX_LOST_LEASES), `worker` names the holder of the
-- latest claim and `attempt_workers` every claim's worker in order.
ALTER TABLE jobs ADD COLUMN lease_expires REAL;
ALTER TABLE jobs ADD COLUMN attempts INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN lost_leases INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN worker TEXT;
ALTER TABLE jobs ADD COLUMN attempt_workers TEXT;

-- Live processes that solve jobs, each with a heartbeat (seconds since 1970, database clock).
CREATE TABLE workers (
    id        TEXT    PRIMARY KEY,
    host      TEXT    NOT NULL,
    pid       INTEGER NOT NULL,
    version   TEXT    NOT NULL,
    cpu_level TEXT    NOT NULL,
    role      TEXT    NOT NULL,
    slots     INTEGER NOT NULL,
    jobs      INTEGER NOT NULL,
    started   REAL    NOT NULL,
    heartbeat REAL    NOT NULL
);
