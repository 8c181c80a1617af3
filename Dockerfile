# chuteflow service image: multi-stage build, slim runtime, non-root user, database on a volume.
#
#   docker build -t chuteflow .
#   docker run -p 8080:8080 -v chuteflow-data:/data --stop-timeout 15 chuteflow
#
# One image for every x86-64 host: the build targets the x86-64 baseline and the solver picks
# its fastest code path (x86-64-v2, v3 with AVX2/FMA, v4 with AVX-512) at start-up
# (`/health` reports it as `cpu_level`; CHUTEFLOW_CPU_LEVEL forces a lower one). An aarch64
# build works the same way with plain (NEON) code.

FROM rust:1-bookworm AS builder
WORKDIR /src

# Dependencies in their own layer, rebuilt only when Cargo.toml or Cargo.lock change: build
# them against stub sources (the manifest names its benches, so they need files too).
COPY Cargo.toml Cargo.lock ./
RUN mkdir -p src benches \
    && echo 'fn main() {}' > src/main.rs \
    && touch src/lib.rs \
    && for b in solver_step field_png; do echo 'fn main() {}' > benches/$b.rs; done \
    && cargo build --profile dist --locked --bin chuteflow \
    && rm -rf src benches

# The crate itself. COPY keeps the context's modification times, which can be older than the
# stub build: touch the roots so that cargo rebuilds the crate.
COPY build.rs ./
COPY src src
COPY benches benches
COPY migrations migrations
COPY examples examples
COPY openapi.yaml README.md ./
RUN touch src/main.rs src/lib.rs \
    && cargo build --profile dist --locked --bin chuteflow \
    && cp target/dist/chuteflow /chuteflow
# The dist profile keeps line tables for profiling (debug = "line-tables-only"): split them off into
# /chuteflow.debug (it stays in this stage: `docker build --target builder` to get it) and
# ship a stripped binary that names it.
RUN objcopy --only-keep-debug /chuteflow /chuteflow.debug \
    && strip --strip-debug --strip-unneeded /chuteflow \
    && objcopy --add-gnu-debuglink=/chuteflow.debug /chuteflow

FROM debian:bookworm-slim
RUN apt-get update \
    && apt-get install -y --no-install-recommends ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin chuteflow \
    && mkdir -p /data && chown chuteflow:chuteflow /data
COPY --from=builder /chuteflow /usr/local/bin/chuteflow
COPY examples /usr/share/chuteflow/examples
# glibc's allocator: two arenas and large blocks (fields, encodings) mapped and unmapped
# whole, so that memory returns after a job or a burst of downloads (docs/operations.md:
# 16 -> 110 -> 64 MB against 161 -> 249 -> 237 MB without, scripts/download_memory.py).
ENV CHUTEFLOW_BIND=0.0.0.0:8080 \
    CHUTEFLOW_DATABASE=/data/chuteflow.db \
    RUST_LOG=info \
    MALLOC_ARENA_MAX=2 \
    MALLOC_MMAP_THRESHOLD_=262144
VOLUME /data
WORKDIR /data
USER chuteflow
EXPOSE 8080
# The port follows CHUTEFLOW_BIND (the shell strips everything up to its last colon), so
# `-e CHUTEFLOW_BIND=0.0.0.0:9000` keeps the health check right.
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS "http://127.0.0.1:${CHUTEFLOW_BIND##*:}/health" || exit 1
# SIGTERM (docker stop) checkpoints running jobs and requeues them; the server exits within
# 10 s (src/app.rs: ≤ 7 s for the workers, 1 s for connections, 1 s for the database), just
# at Docker's default stop timeout: run with `--stop-timeout 15` (or `docker stop -t 15`).
STOPSIGNAL SIGTERM
ENTRYPOINT ["chuteflow"]
CMD ["serve"]
