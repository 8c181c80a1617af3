#!/bin/bash
# chuteflow workers as a Slurm job array: each task is one `chuteflow worker` that claims
# jobs from the shared PostgreSQL queue and exits once nothing was claimable for 2 minutes,
# so the allocation ends when the study is done. Submit as many tasks as you want workers:
#
#   sbatch --array=1-16 deploy/slurm/workers.sbatch
#
# Each node needs only the chuteflow binary and the database URL (the password in a file
# only you can read). Not run by CI (no Slurm here); the command and settings are the ones
# the multi-process tests run (tests/faults/fleet.rs).
#SBATCH --job-name=chuteflow-workers
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=12:00:00
#SBATCH --signal=TERM@30
set -euo pipefail
export CHUTEFLOW_DATABASE="${CHUTEFLOW_DATABASE:-postgres://chuteflow@db.example.org:5432/chuteflow?sslmode=verify-full}"
export CHUTEFLOW_DATABASE_PASSWORD_FILE="${CHUTEFLOW_DATABASE_PASSWORD_FILE:-$HOME/.chuteflow-db-password}"
# SIGTERM (Slurm's time limit, scancel) checkpoints the running job and hands it back.
exec chuteflow worker --jobs 1 --solver-threads "${SLURM_CPUS_PER_TASK:-2}" --exit-when-idle 120
