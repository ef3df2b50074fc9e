#!/usr/bin/env bash
# Property-based API conformance: schemathesis generates a few hundred cases per operation from
# the committed openapi/openapi.json and sends them to a release server on loopback.
#
# Checked: no 5xx, status codes, content types, headers and bodies that conform to the spec,
# schema-violating requests rejected (every check, as scripts/schemathesis.toml configures them;
# a check named on the command line would override that file). Not checked:
# `positive_data_acceptance`, because the
# spec cannot state the rules that make a schema-valid body meaningless ("exactly one of
# stiffness, natural_frequency, static_deflection", "a torsional system takes no mass", a
# sweep's `to` above its `from"): such bodies are rightly answered 422.
set -euo pipefail
cd "$(dirname "$0")/.."
examples="${SCHEMATHESIS_EXAMPLES:-200}"
port="${SCHEMATHESIS_PORT:-18765}"

python3 -m pip install --quiet --disable-pip-version-check schemathesis==4.32.5
cargo build --release --locked
./target/release/vibration-api --port "$port" >/tmp/vibration-api-schemathesis.log 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do
  if python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/health', timeout=1)" 2>/dev/null; then
    break
  fi
  sleep 0.1
done
python3 -m schemathesis.cli --config-file scripts/schemathesis.toml run openapi/openapi.json \
  --url "http://127.0.0.1:$port" \
  --max-examples "$examples" \
  --request-timeout 30
