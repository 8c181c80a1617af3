-- A study member's name after the study and its varied values (`width_slope #4: slope 35°,
-- width 0.08 m`), written with the member: the job list shows it where the scenario's own name
-- (the base's, the same for every member, and part of the canonical hash results are reused
-- by) would not tell the members apart. NULL outside studies and for members stored before.
ALTER TABLE jobs ADD COLUMN study_label TEXT;
