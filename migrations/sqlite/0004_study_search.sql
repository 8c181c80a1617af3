-- The one-parameter search of a search study: the question and its state (JSON: pointer,
-- range, target, tolerance, done, found, answer, bracket, evaluations, message), updated by
-- the search driver as members finish, so that a restart resumes the search. NULL for the
-- other studies.
ALTER TABLE studies ADD COLUMN search TEXT;
