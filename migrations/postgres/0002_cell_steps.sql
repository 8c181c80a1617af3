-- Cell updates solved for each job (every attempt's, redone work included), added at each
-- progress write and at completion: GET /metrics sums them (chuteflow_cell_steps_total).
-- The same column as migrations/sqlite/0010_cell_steps.sql.
ALTER TABLE jobs ADD COLUMN cell_steps BIGINT NOT NULL DEFAULT 0;
