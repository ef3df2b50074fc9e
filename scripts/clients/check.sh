#!/usr/bin/env bash
# The clients a developer would generate from the committed spec, checked:
# - openapi-spec-validator and swagger-parser's validate accept the spec;
# - a Python client (openapi-python-client) calls every analysis and a batch against the
#   server, its answers parsed into typed models with nothing left over (check_python_client.py);
# - TypeScript types (openapi-typescript) under which a batch type-checks, and wrong ones do not
#   (batch.ts, tsc --strict).
# Needs the server binary ($SERVICE_BIN, by default the release build that scripts/schemathesis.sh
# makes), python3 with pip, and Node.js with npm.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
spec="$root/openapi/openapi.json"
work="$(mktemp -d)"
server_pid=""
cleanup() { [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT

python3 -m pip install --quiet --disable-pip-version-check \
  openapi-spec-validator==0.9.0 openapi-python-client==0.29.1
(cd "$here" && npm ci --silent --no-audit --no-fund)

echo "-- validators"
openapi-spec-validator "$spec"
(cd "$here" && node -e "require('@apidevtools/swagger-parser').validate(process.argv[1]).then(() => console.log(process.argv[1] + ': swagger-parser OK'))" "$spec")

echo "-- TypeScript: openapi-typescript, then tsc --strict on a batch"
mkdir -p "$here/generated"
(cd "$here" && npx --no-install openapi-typescript "$spec" -o generated/vibration-api.d.ts --silent \
  && npx --no-install tsc -p tsconfig.json && echo "batch.ts type-checks")

echo "-- Python: openapi-python-client, then every analysis through it"
openapi-python-client generate --path "$spec" --output-path "$work/vibration_client" --meta none >/dev/null
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"${SERVICE_BIN:-$root/target/release/vibration-api}" --port "$port" >"$work/server.log" 2>&1 &
server_pid=$!
python3 - "$port" <<'PY'
import socket, sys, time
for _ in range(200):
    try:
        socket.create_connection(("127.0.0.1", int(sys.argv[1])), timeout=1).close()
        break
    except OSError:
        time.sleep(0.05)
PY
python3 "$here/check_python_client.py" "$work/vibration_client" "$spec" "http://127.0.0.1:$port"
