"""The service started for a check script: on a free loopback port, waited for until /health
answers. `python3 scripts/<check>.py` puts this folder on the module path."""

import socket
import subprocess
import time
import urllib.request


def start(binary, env=None):
    """The server's process and its base URL."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen([binary, "--port", str(port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=env)
    base = f"http://127.0.0.1:{port}"
    for _ in range(200):
        try:
            urllib.request.urlopen(base + "/health", timeout=1)
            break
        except OSError:
            time.sleep(0.05)
    return server, base
