# chuteflow service image: multi-stage build, slim runtime, non-root user, database on a volume.
#
#   docker build -t chuteflow .
#   docker run -p 8080:8080 -v chuteflow-data:/data chuteflow
#
# Portability: .cargo/config.toml builds with `-C target-cpu=native` (AVX2/AVX-512 on the build
# host). For an image that runs on any x86-64 machine this build overrides it with the
# x86-64-v2 baseline; build with `--build-arg RUSTFLAGS="-C target-cpu=native"` for the
# fastest solver on a known host.

FROM rust:1-bookworm AS builder
ARG RUSTFLAGS="-C target-cpu=x86-64-v2"
ENV RUSTFLAGS=${RUSTFLAGS}
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY .cargo .cargo
COPY src src
COPY benches benches
COPY migrations migrations
COPY examples examples
COPY openapi.yaml README.md ./
RUN cargo build --release --locked --bin chuteflow

FROM debian:bookworm-slim
RUN apt-get update \
    && apt-get install -y --no-install-recommends ca-certificates curl \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --home-dir /data --shell /usr/sbin/nologin chuteflow \
    && mkdir -p /data && chown chuteflow:chuteflow /data
COPY --from=builder /src/target/release/chuteflow /usr/local/bin/chuteflow
COPY examples /usr/share/chuteflow/examples
ENV CHUTEFLOW_BIND=0.0.0.0:8080 \
    CHUTEFLOW_DATABASE=/data/chuteflow.db \
    RUST_LOG=info
VOLUME /data
WORKDIR /data
USER chuteflow
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/health || exit 1
# SIGTERM (docker stop) checkpoints running jobs and requeues them; allow time for it.
STOPSIGNAL SIGTERM
ENTRYPOINT ["chuteflow"]
CMD ["serve"]
