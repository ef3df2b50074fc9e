# docker compose -f docker/compose.yaml up --build
# The service on http://localhost:8080 (docs at /docs). Stateless: scale with --scale vibration-api=N
# behind any load balancer.
services:
  vibration-api:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: vibration-api:0.1.0
    ports:
      - "8080:8080"
    environment:
      RUST_LOG: info
      MAX_BODY_BYTES: "1048576"
      REQUEST_TIMEOUT_SECS: "30"
      HEAVY_CONCURRENCY: "2"
    # SIGTERM drains in-flight requests; give the longest one (the time limit) room to finish.
    stop_signal: SIGTERM
    stop_grace_period: 35s
    read_only: true
    restart: unless-stopped
    deploy:
      resources:
        limits:
          cpus: "2"
          memory: 1g
