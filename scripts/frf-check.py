#!/usr/bin/env python3
"""The service's FRFs against scipy and sdypy-FRF, through its socket.

    frf-check.py [SERVICE_BIN]

Posts a force (white noise) and the response of a resonant digital filter to it (with a little
noise on the output) to /v1/frf for every window, detrend, overlap and segment kind
(power of two, even, odd) and checks, at 1e-10 of each array's largest value:

- input_psd and output_psd against scipy.signal.welch of each record;
- frf (H1) against scipy.signal.csd(x, y) / welch(x), real and imaginary parts;
- h2_magnitude against welch(y) / |csd(x, y)|;
- coherence against scipy.signal.coherence(x, y);

where scipy's G_xx (or G_yy) is below 1e-24 of its largest (the DC bin of a detrended segment
without a window is roundoff), the service's value must be null; then the same record as a
text/csv body, with times and without (the same answer to the last bit), a record in g
(the unit applied), and sdypy-FRF 0.3 (pyFRF 1.5) where its definitions agree with ours: its
windows are numpy's symmetric ones (np.hanning) where ours are scipy's periodic ones, so they
are compared without a window (its "none", our "rectangular"), constant detrend: H1, H2,
coherence, and the receptance it converts from an accelerance (H/(iω)²) against ours.
"""

import json
import pathlib
import sys
import urllib.error
import urllib.request

import service

import numpy as np
from scipy import signal

FS = 1000.0
G = 9.80665


def post(base, path, body, content_type="application/json"):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(f"{base}{path}", data=data,
                                 headers={"Content-Type": content_type})
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.read()
    except urllib.error.HTTPError as e:
        raise SystemExit(f"{path}: {e.code}: {e.read().decode()[:600]}")


def records(n):
    rng = np.random.default_rng(7)
    x = rng.standard_normal(n)
    # A resonance at 120 Hz (ζ ≈ 0.03) and a zero: a biquad by the bilinear transform.
    b, a = signal.bilinear([0, 2 * np.pi * 40, 0], [1, 2 * 0.03 * 2 * np.pi * 120,
                                                     (2 * np.pi * 120) ** 2], FS)
    y = signal.lfilter(b, a, x)
    y += 1e-3 * np.std(y) * rng.standard_normal(n)
    return x, y


def nullable(v):
    return np.array([np.nan if e is None else e for e in v], dtype=float)


def worst(ours, theirs, defined=None):
    """The largest difference over the largest magnitude of theirs where `defined` (every
    bin unless given); where not, ours must be null (inf when it is not)."""
    ours, theirs = nullable(ours), np.asarray(theirs)
    defined = np.ones(len(theirs), bool) if defined is None else defined
    if np.any(np.isnan(ours) != ~defined):
        return float("inf")
    scale = np.max(np.abs(theirs[defined]))
    return float(np.max(np.abs(ours[defined] - theirs[defined])) / scale)


def powered(p):
    """The bins with power: above 1e-24 of the largest (the service's floor)."""
    return p > 1e-24 * np.max(p)


def main(binary):
    server, base = service.start(binary)
    failures = []
    try:
        x, y = records(20_000)
        scipy_windows = {"hann": "hann", "hamming": "hamming", "blackman": "blackman",
                         "rectangular": "boxcar", "flattop": "flattop"}
        cases = 0
        worst_seen = 0.0
        for window, theirs in scipy_windows.items():
            for detrend in ["constant", "linear", "none"]:
                for overlap in [0.0, 0.5, 0.75]:
                    for nperseg in [1024, 1000, 999]:
                        if window != "hann" and (overlap != 0.5 or nperseg != 1000):
                            continue
                        cases += 1
                        body = {"input": {"values": x.tolist(), "unit": "N"},
                                "output": {"values": y.tolist(), "unit": "m/s^2"},
                                "sample_rate": FS, "segment_points": nperseg,
                                "overlap": overlap, "window": window, "detrend": detrend}
                        a = json.loads(post(base, "/v1/frf", body))
                        noverlap = int(np.floor(overlap * nperseg))
                        kw = dict(fs=FS, window=theirs, nperseg=nperseg, noverlap=noverlap,
                                  detrend=False if detrend == "none" else detrend)
                        _, pxx = signal.welch(x, **kw)
                        _, pyy = signal.welch(y, **kw)
                        _, pxy = signal.csd(x, y, **kw)
                        _, coh = signal.coherence(x, y, **kw)
                        both = powered(pxx) & powered(pyy)
                        with np.errstate(divide="ignore", invalid="ignore"):
                            h1 = pxy / pxx
                            h2 = pyy / np.abs(pxy)
                        errors = {
                            "input_psd": worst(a["input_psd"], pxx),
                            "output_psd": worst(a["output_psd"], pyy),
                            "real": worst(a["frf"]["real"], h1.real, powered(pxx)),
                            "imag": worst(a["frf"]["imag"], h1.imag, powered(pxx)),
                            "h2": worst(a["h2_magnitude"], h2, both),
                            "coherence": worst(a["coherence"], coh, both),
                        }
                        name = f"{window}/{detrend}/{overlap}/{nperseg}"
                        for what, e in errors.items():
                            worst_seen = max(worst_seen, e)
                            if not e <= 1e-10:
                                failures.append(f"{name}: {what} differs by {e:.2e}")
        print(f"frf: {cases} window, detrend, overlap and segment cases against scipy's welch, "
              f"csd and coherence: worst {worst_seen:.1e} of the largest value")

        # The same record as CSV (with its times, and without them, the rate in the query),
        # and in g.
        times = [i / FS for i in range(len(x))]
        body = {"input": {"values": x.tolist(), "unit": "N"},
                "output": {"values": y.tolist(), "unit": "g"}, "sample_rate": FS}
        as_json = post(base, "/v1/frf", body)
        timed = dict(body, times=times)
        del timed["sample_rate"]
        as_json_timed = post(base, "/v1/frf", timed)
        rows = [f"{float(u)!r},{float(v)!r}" for u, v in zip(x, y)]
        timed_csv = "\n".join(f"{t!r},{row}" for t, row in zip(times, rows))
        as_csv = post(base, "/v1/frf", f"time [s],force [N],acceleration [g]\n{timed_csv}\n"
                      .encode(), "text/csv")
        bare_csv = post(base, f"/v1/frf?sample_rate={FS}",
                        ("force [N],acceleration [g]\n" + "\n".join(rows) + "\n").encode(),
                        "text/csv")
        if json.loads(as_json_timed) != json.loads(as_csv):
            failures.append("the timed CSV body gave another answer than the JSON one")
        if json.loads(as_json) != json.loads(bare_csv):
            failures.append("the CSV body without times gave another answer than the JSON one")
        a = json.loads(as_json)
        _, pyy = signal.welch(y * G, fs=FS, nperseg=a["segment_points"])
        e = worst(a["output_psd"], pyy)
        print(f"frf: the CSV body's answer is the JSON one's; a record in g differs from "
              f"scipy's welch of it in SI by {e:.1e}")
        if not e <= 1e-10:
            failures.append(f"output in g: {e:.2e}")

        compare_sdypy(base, x, y, failures)
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    finally:
        server.terminate()
        server.wait()


def compare_sdypy(base, x, y, failures):
    import sdypy.FRF as sdypy_frf

    nperseg = 1000
    body = {"input": {"values": x.tolist(), "unit": "N"},
            "output": {"values": y.tolist(), "unit": "m/s^2"},
            "sample_rate": FS, "segment_points": nperseg, "overlap": 0.5,
            "window": "rectangular", "detrend": "constant"}
    a = json.loads(post(base, "/v1/frf", body))
    theirs = sdypy_frf.FRF(int(FS), exc=x, resp=y, exc_type="f", resp_type="a", window="none",
                           nperseg=nperseg, noverlap=nperseg // 2, fft_len=nperseg)
    with np.errstate(divide="ignore", invalid="ignore"):
        h1 = theirs.get_FRF(frf_estimator="H1", frf_form="accelerance")[0, 0]
        h2 = theirs.get_FRF(frf_estimator="H2", frf_form="accelerance")[0, 0]
        coh = theirs.get_coherence()[0]
        receptance = theirs.get_FRF(frf_estimator="H1", frf_form="receptance")[0, 0]
    # Without a window the DC bin of a detrended segment is roundoff: no power (null in ours).
    defined = powered(np.asarray(a["input_psd"])) & powered(np.asarray(a["output_psd"]))
    errors = {
        "H1 real": worst(a["frf"]["real"], h1.real, defined),
        "H1 imag": worst(a["frf"]["imag"], h1.imag, defined),
        "|H2|": worst(a["h2_magnitude"], np.abs(h2), defined),
        "coherence": worst(a["coherence"], coh, defined),
        "receptance": worst(a["receptance"][1:], np.abs(receptance[1:]), defined[1:]),
    }
    print(f"frf against sdypy-FRF {getattr(sdypy_frf, '__version__', '?')} (no window, constant "
          f"detrend): " + ", ".join(f"{k} {v:.1e}" for k, v in errors.items()))
    for what, e in errors.items():
        if not e <= 1e-10:
            failures.append(f"sdypy-FRF: {what} differs by {e:.2e}")


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))
