# Multi-stage build of vibration-api: a release binary on a small, non-root runtime image.
#
#   docker build -f docker/Dockerfile -t vibration-api .
#   docker run --rm -p 8080:8080 vibration-api
#
# Build context: the repository root.

FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
# Dependencies first, so that a change of the sources alone reuses their layer.
COPY Cargo.toml Cargo.lock ./
RUN mkdir src && echo 'fn main() {}' > src/main.rs && touch src/lib.rs \
    && cargo build --release --locked \
    && rm -rf src
COPY src ./src
# Touch the sources so cargo rebuilds the crate, not the cached stub.
RUN touch src/main.rs src/lib.rs && cargo build --release --locked

FROM debian:bookworm-slim AS runtime
# curl only for the health check; no other packages.
RUN apt-get update \
    && apt-get install -y --no-install-recommends curl ca-certificates \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --system --uid 10001 --no-create-home --shell /usr/sbin/nologin vibration
COPY --from=build /src/target/release/vibration-api /usr/local/bin/vibration-api
USER 10001:10001
ENV HOST=0.0.0.0 \
    PORT=8080 \
    RUST_LOG=info
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD curl -fsS http://127.0.0.1:8080/health || exit 1
# SIGTERM (docker stop) drains in-flight requests before exiting.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/vibration-api"]
