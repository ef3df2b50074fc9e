#!/usr/bin/env python3
"""Arrow IPC answers read by pyarrow, against the JSON answer to the same request.

    arrow-check.py [SERVICE_BIN]

Starts the service on a free loopback port and asks several analyses (a series, a sweep, a
spectrum, a PSD, an identified record) for `format=arrow` and for JSON. Each Arrow column must
equal, value for value and bit for bit, an array of the JSON answer of the same length; each
field with a unit suffix must carry its unit; every scalar in the schema's metadata must be the
JSON answer's value at that dotted path.
"""

import json
import pathlib
import sys
import urllib.request

import service

import pyarrow as pa

QUERIES = [
    "free-response?system.natural_frequency=5&system.damping_ratio=0.05&initial.displacement=0.01&samples.points=20001",
    "forced-response?system.mass=10&system.stiffness=1000&system.damping_ratio=0.05&force.amplitude=10"
    "&force.frequency=1.5&sweep.from=0.1&sweep.to=10&sweep.points=1000&sweep.spacing=log",
    "shock-response-spectrum?excitation.type=half_sine&excitation.peak=50%20g&excitation.duration=11%20ms",
    "random-vibration?psd.frequencies=20,80,350,2000&psd.values=0.01%20g%5E2%2FHz,0.04%20g%5E2%2FHz,"
    "0.04%20g%5E2%2FHz,0.007%20g%5E2%2FHz&system.natural_frequency=200&system.q_factor=10",
    "transient-response?system.mass=10&system.stiffness=40000&system.damping_ratio=0.05"
    "&excitation.type=base_table&excitation.times=0,0.01,0.02&excitation.accelerations=0,50,0&samples.points=500",
    "damage-spectrum?psd.frequencies=20,2000&psd.values=0.01%20g%5E2%2FHz,0.01%20g%5E2%2FHz&duration=3600"
    "&fatigue_exponent=5&test_duration=60&natural_frequencies.from=20&natural_frequencies.to=1000",
    "spectral-density?record.sample_rate=400&unit=g&record.values="
    + ",".join(str(round(0.5 * __import__("math").sin(0.785 * j) + 0.01 * j, 4)) for j in range(256)),
]


def arrays(value, path=""):
    """Every array of numbers (or nulls) in the JSON answer, by path."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from arrays(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list) and all(v is None or isinstance(v, (int, float)) for v in value):
        yield path, value


def scalar_at(value, path):
    for part in path.split("."):
        value = value[part]
    return value


def main(binary):
    server, base = service.start(binary)
    try:
        failures = []
        for query in QUERIES:
            name = query.split("?")[0]
            answer = json.load(urllib.request.urlopen(f"{base}/v1/{query}", timeout=60))
            raw = urllib.request.urlopen(f"{base}/v1/{query}&format=arrow", timeout=60)
            if raw.headers["Content-Type"] != "application/vnd.apache.arrow.stream":
                failures.append(f"{name}: content type {raw.headers['Content-Type']}")
                continue
            table = pa.ipc.open_stream(raw.read()).read_all()
            candidates = dict(arrays(answer))
            for field in table.schema:
                column = table.column(field.name).to_pylist()
                match = [p for p, a in candidates.items() if len(a) == len(column) and a == column]
                if not match:
                    failures.append(f"{name}: column {field.name} equals no array of the JSON answer")
                if field.name.endswith(("_s", "_m", "_hz", "_m_s", "_m_s2", "_n")) and not (
                    field.metadata and b"unit" in field.metadata
                ):
                    failures.append(f"{name}: column {field.name} has no unit")
            for key, text in (table.schema.metadata or {}).items():
                if scalar_at(answer, key.decode()) != json.loads(text):
                    failures.append(f"{name}: metadata {key.decode()} = {text.decode()} is not the JSON's")
            print(f"ok  {name}: {table.num_rows} rows × {table.num_columns} columns, "
                  f"{len(table.schema.metadata or {})} scalars")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))
