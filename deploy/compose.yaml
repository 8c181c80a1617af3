# chuteflow on more than one process: PostgreSQL, one API process, N worker processes.
# Not run by CI (no container engine there); it uses exactly the commands and settings the
# multi-process tests run (tests/faults/fleet.rs): `chuteflow serve --workers 0` and
# `chuteflow worker`, CHUTEFLOW_DATABASE as a postgres:// URL, the password from a file.
#
#   docker compose -f deploy/compose.yaml up --build --scale worker=4
#
# The API listens on http://localhost:8080; every worker claims jobs from the same queue.
name: chuteflow

secrets:
  db_password:
    file: ./db_password.txt   # one line, the PostgreSQL password (create it first)

services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_DB: chuteflow
      POSTGRES_USER: chuteflow
      POSTGRES_PASSWORD_FILE: /run/secrets/db_password
    secrets: [db_password]
    volumes: [pgdata:/var/lib/postgresql/data]
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U chuteflow -d chuteflow"]
      interval: 5s
      retries: 20

  api:
    build: { context: .., dockerfile: Dockerfile }
    command: ["serve", "--workers", "0"]
    environment:
      CHUTEFLOW_BIND: 0.0.0.0:8080
      CHUTEFLOW_DATABASE: postgres://chuteflow@postgres:5432/chuteflow
      CHUTEFLOW_DATABASE_PASSWORD_FILE: /run/secrets/db_password
      # CHUTEFLOW_TOKEN: set one (or CHUTEFLOW_TOKENS_FILE) before exposing the port.
    secrets: [db_password]
    ports: ["8080:8080"]
    depends_on: { postgres: { condition: service_healthy } }
    stop_grace_period: 15s

  worker:
    build: { context: .., dockerfile: Dockerfile }
    command: ["worker", "--jobs", "1"]
    environment:
      CHUTEFLOW_DATABASE: postgres://chuteflow@postgres:5432/chuteflow
      CHUTEFLOW_DATABASE_PASSWORD_FILE: /run/secrets/db_password
      CHUTEFLOW_SOLVER_THREADS: "2"
    secrets: [db_password]
    depends_on: { postgres: { condition: service_healthy } }
    # SIGTERM checkpoints the running job and hands it back at once (within 10 s).
    stop_grace_period: 15s
    deploy: { replicas: 2 }
    healthcheck: { disable: true }   # the image's check probes an HTTP port a worker has not

volumes:
  pgdata: {}
