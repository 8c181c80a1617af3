-- Cell updates solved for each job (every attempt's, redone work included), added at each
-- progress write and at completion: GET /metrics sums them (chuteflow_cell_steps_total).
ALTER TABLE jobs ADD COLUMN cell_steps INTEGER NOT NULL DEFAULT 0;
