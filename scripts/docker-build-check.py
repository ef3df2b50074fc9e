#!/usr/bin/env python3
"""Replays the build stage of docker/Dockerfile without a Docker engine, then runs its binary.

No engine runs here (nor in CI), so nothing would notice a Dockerfile whose build cannot work —
as happened when the manifest gained benchmark targets the stage did not lay out. This lays
out, in an empty temporary folder, exactly what the stage's WORKDIR and COPY instructions put
there from the build context (the repository), runs its RUN commands in order with bash, and
then checks the file that the runtime stage copies out of it (`COPY --from=build …`): it must
exist, run, and answer /health. It is not a container: the toolchain and crates are the
machine's (the same Rust version as the image's `rust:1.95` tag), and the runtime stage's
packages are not installed.

    python3 scripts/docker-build-check.py            # about 3 minutes: a clean release build
"""

import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCKERFILE = os.path.join(ROOT, "docker", "Dockerfile")


def instructions(text):
    """(keyword, arguments) of each instruction, continuation lines joined, comments dropped."""
    out, current = [], ""
    for line in text.splitlines():
        stripped = line.strip()
        if not current and (not stripped or stripped.startswith("#")):
            continue
        if stripped.startswith("#"):
            continue
        if stripped.endswith("\\"):
            current += stripped[:-1] + " "
            continue
        current += stripped
        keyword, _, rest = current.partition(" ")
        out.append((keyword.upper(), rest.strip()))
        current = ""
    return out


def main():
    steps = instructions(open(DOCKERFILE).read())
    froms = [i for i, (k, _) in enumerate(steps) if k == "FROM"]
    stage = steps[froms[0] + 1 : froms[1]]
    name = steps[froms[0]][1].split()[-1]
    exported = [
        a for k, a in steps[froms[1] :] if k == "COPY" and a.startswith(f"--from={name} ")
    ]
    if not exported:
        sys.exit(f"the runtime stage copies nothing from the {name!r} stage")
    artifact = shlex.split(exported[0])[1]
    work = tempfile.mkdtemp(prefix="docker-build-check-")
    env = {k: v for k, v in os.environ.items() if k != "CARGO_TARGET_DIR"}
    cwd = work
    try:
        for keyword, args in stage:
            if keyword == "WORKDIR":
                cwd = os.path.join(work, args.lstrip("/"))
                os.makedirs(cwd, exist_ok=True)
            elif keyword == "COPY":
                parts = shlex.split(args)
                if any(p.startswith("--") for p in parts):
                    sys.exit(f"COPY with flags is not replayed: {args}")
                *sources, dest = parts
                target = os.path.join(cwd, dest)
                # Docker's rules: a directory's contents go into the destination; a file goes
                # into it when it names a folder (a trailing /, or several sources).
                into = dest.endswith("/") or len(sources) > 1 or os.path.isdir(target)
                for src in sources:
                    path = os.path.join(ROOT, src)
                    if not os.path.exists(path):
                        sys.exit(f"COPY {src}: not in the build context")
                    if os.path.isdir(path):
                        shutil.copytree(path, target, dirs_exist_ok=True)
                    else:
                        folder = target if into else os.path.dirname(target)
                        os.makedirs(folder, exist_ok=True)
                        shutil.copy2(path, os.path.join(target, os.path.basename(src)) if into else target)
                print(f"COPY {' '.join(sources)} → {dest}", flush=True)
            elif keyword == "RUN":
                print(f"RUN {args[:100]}{'…' if len(args) > 100 else ''}", flush=True)
                done = subprocess.run(["bash", "-euo", "pipefail", "-c", args], cwd=cwd, env=env)
                if done.returncode != 0:
                    sys.exit(f"RUN failed with exit status {done.returncode}: {args}")
            elif keyword in ("ENV", "ARG", "LABEL"):
                if keyword == "ENV":
                    for pair in shlex.split(args):
                        key, _, value = pair.partition("=")
                        env[key] = value
            else:
                sys.exit(f"{keyword} in the build stage is not replayed")
        binary = os.path.join(work, artifact.lstrip("/"))
        if not os.access(binary, os.X_OK):
            sys.exit(f"the build stage did not produce {artifact}")
        version = subprocess.run([binary, "--version"], capture_output=True, text=True)
        print(version.stdout.strip())
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        server = subprocess.Popen(
            [binary, "--port", str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        try:
            for _ in range(100):
                try:
                    with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=1) as r:
                        print(f"/health: {r.status} {r.read().decode()}")
                        break
                except OSError:
                    time.sleep(0.1)
            else:
                sys.exit("the built binary did not answer /health")
        finally:
            server.terminate()
            server.wait(timeout=10)
        print(f"the build stage of {os.path.relpath(DOCKERFILE, ROOT)} builds {artifact}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
