-- The client (a name of CHUTEFLOW_TOKENS_FILE) that submitted a job or a study. NULL when no
-- named client did: rows from before this migration, and everything submitted without a
-- tokens file (open, or the one CHUTEFLOW_TOKEN). With a tokens file, rows without an owner
-- are seen and dismissed by admins only. Study members carry their study's owner.
ALTER TABLE jobs ADD COLUMN owner TEXT;
ALTER TABLE studies ADD COLUMN owner TEXT;

-- A client's job list, newest first.
CREATE INDEX jobs_owner ON jobs (owner, seq);
