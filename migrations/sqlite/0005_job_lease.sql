-- The token of the claim that holds a running job (NULL otherwise). Every write of a running
-- job's outputs checks it in the same transaction, so a worker that lost the job (dismissed,
-- or taken over after a restart) never writes or deletes anything of it.
ALTER TABLE jobs ADD COLUMN lease TEXT;
