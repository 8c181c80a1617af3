-- Where the refinement patches of a job's stored fields lie (issue 29): the same table as
-- migrations/sqlite/0011_field_patches.sql.
CREATE TABLE field_patches (
    job_seq BIGINT           NOT NULL REFERENCES jobs (seq) ON DELETE CASCADE,
    patch   BIGINT           NOT NULL,
    i0      BIGINT           NOT NULL,
    j0      BIGINT           NOT NULL,
    i1      BIGINT           NOT NULL,
    j1      BIGINT           NOT NULL,
    ratio   BIGINT           NOT NULL,
    x0_m    DOUBLE PRECISION NOT NULL,
    y0_m    DOUBLE PRECISION NOT NULL,
    dx_m    DOUBLE PRECISION NOT NULL,
    dy_m    DOUBLE PRECISION NOT NULL,
    PRIMARY KEY (job_seq, patch)
);
