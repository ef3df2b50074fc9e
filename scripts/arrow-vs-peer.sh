#!/usr/bin/env bash
# The Arrow target of issue 13, measured: the 1,000,000-point free response as the Python
# peer's JSON, the service's JSON and the service's Arrow IPC stream, alternated, 7 times each
# (curl, bodies to /dev/null), and the medians and ratios printed.
#
# usage: cargo build --release && scripts/arrow-vs-peer.sh
#
# Needs the peer's venv that ../shared/perf/compare.sh makes (PERF_WORK, default
# ~/.cache/vibration-perf). 127.0.0.1 only; both servers are stopped at the end, by PID.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
perf="${PERF_DIR:-$root/../shared/perf}"
work="${PERF_WORK:-${XDG_CACHE_HOME:-$HOME/.cache}/vibration-perf}"
bin="${SERVICE_BIN:-$root/target/release/vibration-api}"
runs="${RUNS:-7}"
[[ -x "$work/.venv/bin/uvicorn" ]] || { echo "no peer venv in $work: run ../shared/perf/compare.sh once" >&2; exit 2; }
peer_port=18861 service_port=18862
PERF_VENV="$work/.venv" "$perf/peer/run.sh" "$peer_port" >/dev/null 2>&1 &
peer=$!
HOST=127.0.0.1 PORT="$service_port" RUST_LOG=warn "$bin" >/dev/null 2>&1 &
service=$!
stop() { pkill -P "$peer" 2>/dev/null || true; kill "$peer" "$service" 2>/dev/null || true; }
trap stop EXIT
for _ in $(seq 1 100); do
    curl -sf -o /dev/null "http://127.0.0.1:$peer_port/health" &&
        curl -sf -o /dev/null "http://127.0.0.1:$service_port/health" && break
    sleep 0.2
done
body="$perf/bodies/free-1000000.json"
t() { curl -s -o /dev/null -w '%{time_total}\n' -H 'content-type: application/json' --data-binary @"$body" "$1"; }
peer_url="http://127.0.0.1:$peer_port/v1/free-response"
url="http://127.0.0.1:$service_port/v1/free-response"
t "$peer_url" >/dev/null; t "$url" >/dev/null; t "$url?format=arrow" >/dev/null
out="$(for _ in $(seq 1 "$runs"); do
    echo "peer_json $(t "$peer_url")"
    echo "service_json $(t "$url")"
    echo "service_arrow $(t "$url?format=arrow")"
done)"
python3 - "$out" <<'PY'
import collections, statistics, sys
d = collections.defaultdict(list)
for line in sys.argv[1].splitlines():
    k, v = line.split()
    d[k].append(float(v) * 1000)
for k, v in d.items():
    print(f"{k:14} median {statistics.median(v):6.1f} ms  (min {min(v):.1f}, max {max(v):.1f})")
p = statistics.median(d["peer_json"])
print(f"service arrow / peer json = {statistics.median(d['service_arrow']) / p:.3f}")
print(f"service json  / peer json = {statistics.median(d['service_json']) / p:.3f}")
PY
