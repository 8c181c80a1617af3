-- Where the refinement patches of a job's stored fields lie (issue 29): one row per patch,
-- its base cells i0..i1 x j0..j1, the refinement ratio, the lower-left outer corner of its
-- fine cells and their size (m). The patches' fine arrays are blobs beside the base
-- grid's, their field keyed by the patch ('p0:h', 'p0:solid', ...). A uniform run has no rows.
CREATE TABLE field_patches (
    job_seq INTEGER NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    patch   INTEGER NOT NULL,
    i0      INTEGER NOT NULL,
    j0      INTEGER NOT NULL,
    i1      INTEGER NOT NULL,
    j1      INTEGER NOT NULL,
    ratio   INTEGER NOT NULL,
    x0_m    REAL    NOT NULL,
    y0_m    REAL    NOT NULL,
    dx_m    REAL    NOT NULL,
    dy_m    REAL    NOT NULL,
    PRIMARY KEY (job_seq, patch)
);
