#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests: Debian's PostgreSQL (installed by apt-get if
# missing), initdb in a temporary directory as the unprivileged `postgres` user, listening on
# a free loopback port only, with a database `chuteflow` owned by the `postgres` role and
# password authentication from loopback.
#
#   source scripts/postgres_throwaway.sh start   # exports CHUTEFLOW_TEST_POSTGRES=postgres://…
#   scripts/postgres_throwaway.sh stop "$PGTHROWAWAY_DIR"
#
# `start` prints the URL and exports CHUTEFLOW_TEST_POSTGRES and PGTHROWAWAY_DIR when sourced.
set -euo pipefail

pg_bin() {
    local dir
    dir="$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)"
    [[ -n "$dir" ]] || return 1
    echo "$dir"
}

start() {
    if ! bin="$(pg_bin)"; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null
        bin="$(pg_bin)"
    fi
    local user=postgres
    id "$user" >/dev/null 2>&1 || useradd --system --no-create-home "$user"
    local dir
    dir="$(mktemp -d /tmp/chuteflow-pg.XXXXXX)"
    chown "$user" "$dir"
    local port
    port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
    local password="throwaway-$$-$RANDOM"
    printf '%s\n' "$password" >"$dir/password"
    chown "$user" "$dir/password"
    su -s /bin/sh "$user" -c "'$bin/initdb' -D '$dir/data' -U postgres --pwfile='$dir/password' -A scram-sha-256 -E UTF8 >'$dir/initdb.log' 2>&1"
    su -s /bin/sh "$user" -c "'$bin/pg_ctl' -D '$dir/data' -l '$dir/server.log' -w -t 60 \
        -o \"-c listen_addresses=127.0.0.1 -p $port -c unix_socket_directories='$dir' -c max_connections=200 -c fsync=off\" start >/dev/null"
    PGPASSWORD="$password" "$bin/psql" -h 127.0.0.1 -p "$port" -U postgres -d postgres -qc "CREATE DATABASE chuteflow" >/dev/null
    export PGTHROWAWAY_DIR="$dir"
    export CHUTEFLOW_TEST_POSTGRES="postgres://postgres:$password@127.0.0.1:$port/chuteflow"
    echo "$CHUTEFLOW_TEST_POSTGRES"
}

stop() {
    local dir="$1" bin
    bin="$(pg_bin)" || return 0
    [[ -d "$dir/data" ]] && su -s /bin/sh postgres -c "'$bin/pg_ctl' -D '$dir/data' -m immediate stop >/dev/null 2>&1" || true
    rm -rf "$dir"
}

case "${1:-}" in
    start) start ;;
    stop) stop "${2:?the cluster directory}" ;;
    *) echo "usage: $0 start | stop DIR" >&2; exit 2 ;;
esac
