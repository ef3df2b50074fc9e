#!/usr/bin/env bash
# Load benchmark against the real server on 127.0.0.1 only, bounded in time and requests.
#
#   scripts/load.sh            # release build, 10 s per scenario
#   DURATION=5 scripts/load.sh
#
# Scenarios: POST and GET of one forced response; a 1,000-point sweep as JSON, CSV and SVG; a
# 10,000-point free response. Each scenario is reported with req/s and p50/p99 latency and as a ratio to GET /health (a
# trivial JSON answer of the same binary) measured in the same run. Then: a 1,000,000-point
# free response timed end to end, and the peak RSS of the server under a burst of them.
# Needs wrk (Debian: apt-get install wrk) and curl.
set -euo pipefail
cd "$(dirname "$0")/.."
duration="${DURATION:-10}"
port="${PORT:-18766}"
base="http://127.0.0.1:$port"
work="$(mktemp -d)"
trap 'kill "${server:-0}" 2>/dev/null || true; rm -rf "$work"' EXIT

command -v wrk >/dev/null || { echo "wrk is needed: apt-get install wrk" >&2; exit 1; }
cargo build --release --locked --quiet
HEAVY_CONCURRENCY="${HEAVY_CONCURRENCY:-2}" ./target/release/vibration-api --port "$port" >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 1 100); do curl -fs "$base/health" >/dev/null && break; sleep 0.1; done

post_script() { # name body
  cat >"$work/$1.lua" <<LUA
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = '$2'
LUA
}
post_script single '{"system":{"mass":10,"stiffness":1000,"damping_ratio":0.05},"force":{"amplitude":10,"frequency":1.5}}'
post_script sweep '{"system":{"mass":10,"stiffness":1000,"damping_ratio":0.05},"force":{"amplitude":10},"sweep":{"from":0.1,"to":10,"points":1000,"spacing":"log"}}'
post_script free10k '{"system":{"mass":10,"stiffness":1000,"damping_ratio":0.05},"initial":{"displacement":0.005},"samples":{"duration":2,"points":10000}}'

# The same requests as GET URLs (what a portal's <img src> sends).
single_query='system.mass=10&system.stiffness=1000&system.damping_ratio=0.05&force.amplitude=10&force.frequency=1.5'
sweep_query='system.mass=10&system.stiffness=1000&system.damping_ratio=0.05&force.amplitude=10&sweep.from=0.1&sweep.to=10&sweep.points=1000&sweep.spacing=log'

run() { # label path [script]
  local args=(-t2 -c16 -d"${duration}s" --latency)
  [ $# -ge 3 ] && args+=(-s "$work/$3.lua")
  wrk "${args[@]}" "$base$2" >"$work/$1.out"
  local rps p50 p99
  rps=$(awk '/Requests\/sec/ {print $2}' "$work/$1.out")
  p50=$(awk '$1=="50%" {print $2}' "$work/$1.out")
  p99=$(awk '$1=="99%" {print $2}' "$work/$1.out")
  echo "$1 $rps $p50 $p99"
}

echo "scenario req/s p50 p99" >"$work/results"
run baseline_health /health >>"$work/results"
run forced_single_point /v1/forced-response single >>"$work/results"
run forced_single_point_get "/v1/forced-response?$single_query" >>"$work/results"
run forced_sweep_1000 /v1/forced-response sweep >>"$work/results"
run forced_sweep_1000_csv "/v1/forced-response?$sweep_query&format=csv" >>"$work/results"
run forced_sweep_1000_svg "/v1/forced-response?$sweep_query&format=svg" >>"$work/results"
run free_response_10000 /v1/free-response free10k >>"$work/results"

echo
echo "| scenario | req/s | ratio to /health | p50 | p99 |"
echo "| --- | ---: | ---: | ---: | ---: |"
awk 'NR==2 {base=$2} NR>1 {printf "| %s | %.0f | %.3f | %s | %s |\n", $1, $2, $2/base, $3, $4}' "$work/results"

echo
big='{"system":{"natural_frequency":50,"damping_ratio":0.02},"initial":{"displacement":0.001},"samples":{"duration":1,"points":1000000}}'
# Server-side time to the response head (samples computed; the body streams after) from its own
# latency histogram: the change of its sum and count over the runs below.
server_time() {
  curl -fs "$base/metrics" | awk '/^http_request_duration_seconds_(sum|count)\{route="\/v1\/free-response",method="POST",status="200"\}/ {print $2}' | paste -sd' '
}
read -r sum0 count0 <<<"$(server_time)"
for i in 1 2 3 4 5 6 7; do
  curl -s -o /dev/null -w "%{time_total}\n" -XPOST "$base/v1/free-response" -H 'Content-Type: application/json' -d "$big"
done | sort -n | awk '{t[NR]=$1} END {printf "1,000,000-point free response, end to end (7 runs): median %.0f ms, best %.0f ms\n", t[4]*1000, t[1]*1000}'
read -r sum1 count1 <<<"$(server_time)"
awk -v s0="$sum0" -v s1="$sum1" -v c0="$count0" -v c1="$count1" 'BEGIN {printf "  server time to the first byte (the samples computed; the body is then streamed as it is formatted): mean %.0f ms over %d runs\n", (s1-s0)/(c1-c0)*1000, c1-c0}'

rss_before=$(awk '/VmRSS/ {print $2}' "/proc/$server/status")
for i in $(seq 1 16); do
  curl -s -o /dev/null -w "%{http_code}\n" -XPOST "$base/v1/free-response" -H 'Content-Type: application/json' -d "$big" >>"$work/burst" &
done
wait $(jobs -p | grep -v "^$server$") 2>/dev/null || true
sleep 0.5
peak=$(awk '/VmHWM/ {print $2}' "/proc/$server/status")
ok=$(grep -c '^200$' "$work/burst" || true)
busy=$(grep -c '^503$' "$work/burst" || true)
echo "burst of 16 concurrent 1,000,000-point requests: $ok answered, $busy refused 503 (HEAVY_CONCURRENCY=${HEAVY_CONCURRENCY:-2}); RSS before $((rss_before / 1024)) MiB, peak $((peak / 1024)) MiB"
