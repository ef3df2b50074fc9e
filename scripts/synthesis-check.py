#!/usr/bin/env python3
"""The service's random drives against scipy, through its socket.

    synthesis-check.py [SERVICE_BIN]

Posts a 20 s NAVMAT P-9492 drive (Gaussian, and of kurtosis 6 at 12 kHz) and checks, with
tools that are not the service's:

- scipy.signal.welch of the acceleration (Hann, 8192 points, half overlap) integrated over each
  third octave inside the band, against the target's band integral computed here (the PSD's
  log-log segments integrated by numpy's trapezoid rule on 20,000 points a segment): within
  ±1 dB for the Gaussian drive and ±1.5 dB for kurtosis 6 (Welch's estimate itself scatters by
  about ±0.3 dB at these bandwidths);
- the rms (numpy) within 1 % of the target's √∫G df;
- scipy.stats.kurtosis (fisher=False): 3 ± 0.3, and 6 within 10 %;
- velocity and displacement by numpy's FFT integration of the acceleration (no mean) equal
  the service's to 1e-9 of their largest value;
- the same request twice gives the same bytes; a sine is at its peak within 2 %.

With pyExSi installed (`pip install pyExSi==0.43`), also times its `random_gaussian` and
`stationary_nongaussian_signal` (Winterstein's polynomials, no amplitude adjustment) on the same
PSD and prints their band errors and kurtosis beside ours: a comparison, not a pass/fail.
"""

import json
import math
import pathlib
import sys
import time
import urllib.error
import urllib.request

import service

import numpy as np
from scipy import signal, stats

G = 9.80665
NAVMAT = {"frequencies": [20, 80, 350, 2000],
          "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]}
F = np.array([20.0, 80.0, 350.0, 2000.0])
V = np.array([0.01, 0.04, 0.04, 0.007]) * G * G


def post(base, body):
    req = urllib.request.Request(f"{base}/v1/random-synthesis", data=json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.read()
    except urllib.error.HTTPError as e:
        raise SystemExit(f"{e.code}: {e.read().decode()[:600]}")


def target_power(lo, hi):
    """∫G df over [lo, hi] by the trapezoid rule on the log-log segments (not the service's
    closed form)."""
    total = 0.0
    for i in range(len(F) - 1):
        a, b = max(lo, F[i]), min(hi, F[i + 1])
        if b <= a:
            continue
        f = np.geomspace(a, b, 20_000)
        slope = math.log(V[i + 1] / V[i]) / math.log(F[i + 1] / F[i])
        g = V[i] * (f / F[i]) ** slope
        total += np.trapezoid(g, f)
    return total


def third_octaves(lo, hi):
    half = 10 ** (1 / 20)
    for k in range(-40, 20):
        c = 1000 * 10 ** (k / 10)
        if c / half >= lo * (1 - 1e-12) and c * half <= hi * (1 + 1e-12):
            yield c, c / half, c * half


def band_errors(x, fs):
    f, p = signal.welch(x, fs, window="hann", nperseg=8192, noverlap=4096, scaling="density")
    df = f[1] - f[0]
    out = []
    for c, lo, hi in third_octaves(F[0], F[-1]):
        inside = np.clip(np.minimum(f + df / 2, hi) - np.maximum(f - df / 2, lo), 0, None)
        achieved = float(np.sum(p * inside))
        out.append((c, 10 * math.log10(achieved / target_power(lo, hi))))
    return out


def integrals(a, fs):
    n = len(a)
    spectrum = np.fft.rfft(a - a.mean())
    w = 2 * np.pi * np.fft.rfftfreq(n, 1 / fs)
    w[0] = 1.0
    v = spectrum / (1j * w)
    d = -spectrum / w ** 2
    v[0] = d[0] = 0.0
    if n % 2 == 0:
        v[-1] = d[-1] = 0.0
    return np.fft.irfft(v, n), np.fft.irfft(d, n)


def main(binary):
    server, base = service.start(binary)
    failures = []
    try:
        rms_target = math.sqrt(target_power(F[0], F[-1]))
        for kurtosis, fs, limit in [(3, 5120, 1.0), (6, 12000, 1.5)]:
            t0 = time.perf_counter()
            raw = post(base, {"psd": NAVMAT, "duration": "20 s", "kurtosis": kurtosis,
                              "sample_rate": fs, "seed": 11})
            took = time.perf_counter() - t0
            answer = json.loads(raw)
            a = np.array(answer["series"]["acceleration"])
            errors = band_errors(a, fs)
            worst = max(abs(e) for _, e in errors)
            rms = float(np.sqrt(np.mean(a * a)))
            k = float(stats.kurtosis(a, fisher=False))
            v, d = integrals(a, fs)
            dv = np.max(np.abs(v - answer["series"]["velocity"])) / np.max(np.abs(v))
            dd = np.max(np.abs(d - answer["series"]["displacement"])) / np.max(np.abs(d))
            print(f"kurtosis {kurtosis} at {fs} Hz: {len(errors)} third octaves, worst "
                  f"{worst:.3f} dB (scipy welch); rms {rms:.4f} against {rms_target:.4f}; "
                  f"kurtosis {k:.3f} (scipy); velocity {dv:.1e}, displacement {dd:.1e} of "
                  f"numpy's FFT integrals; {took * 1000:.0f} ms through HTTP")
            if worst > limit:
                failures.append(f"kurtosis {kurtosis}: a band {worst:.3f} dB off (limit {limit})")
            if abs(rms / rms_target - 1) > 0.01:
                failures.append(f"kurtosis {kurtosis}: rms {rms} against {rms_target}")
            if kurtosis == 3 and abs(k - 3) > 0.3 or kurtosis == 6 and abs(k / 6 - 1) > 0.1:
                failures.append(f"kurtosis {kurtosis}: scipy says {k}")
            if dv > 1e-9 or dd > 1e-9:
                failures.append(f"kurtosis {kurtosis}: integrals differ by {dv:.2e}, {dd:.2e}")
            if len(errors) < 18:
                failures.append(f"only {len(errors)} bands")
            if kurtosis == 6 and post(base, {"psd": NAVMAT, "duration": "20 s", "kurtosis": 6,
                                             "sample_rate": fs, "seed": 11}) != raw:
                failures.append("the same request gave other bytes")
        quiet = {"frequencies": [20, 2000], "values": ["1e-8 g^2/Hz", "1e-8 g^2/Hz"]}
        tone = json.loads(post(base, {"psd": quiet, "duration": "2 s",
                                      "sines": [{"frequency": 120, "amplitude": "2 g"}]}))
        peak = float(np.max(np.abs(tone["series"]["acceleration"])))
        if abs(peak / (2 * G) - 1) > 0.02:
            failures.append(f"a 2 g sine peaks at {peak / G} g")
        try:
            compare_pyexsi(rms_target)
        except ImportError:
            print("pyExSi not installed: no comparison with it")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    finally:
        server.terminate()
        server.wait()


def line_psd(n, fs):
    """The target at the lines of n samples at fs (log-log between breakpoints, 0 outside), as
    pyExSi takes a PSD."""
    f = np.fft.rfftfreq(n, 1 / fs)
    g = np.zeros_like(f)
    inside = (f >= F[0]) & (f <= F[-1])
    idx = np.clip(np.searchsorted(F, f[inside], side="right") - 1, 0, len(F) - 2)
    slope = np.log(V[idx + 1] / V[idx]) / np.log(F[idx + 1] / F[idx])
    g[inside] = V[idx] * (f[inside] / F[idx]) ** slope
    return g


def compare_pyexsi(rms_target):
    import pyExSi as es

    fs, n = 5120, 20 * 5120
    g = line_psd(n, fs)
    t0 = time.perf_counter()
    x = es.random_gaussian(n, g, fs, rg=np.random.default_rng(11))
    took = time.perf_counter() - t0
    x = x * rms_target / np.std(x) if np.std(x) > 0 else x
    errors = band_errors(x, fs)
    print(f"pyExSi {getattr(es, '__version__', '?')} random_gaussian: {took * 1000:.0f} ms in "
          f"process, worst third octave {max(abs(e) for _, e in errors):.3f} dB, kurtosis "
          f"{stats.kurtosis(x, fisher=False):.3f}")
    # Its non-Gaussian drive (Winterstein's polynomials, without an amplitude adjustment) at
    # 12 kHz, as ours above.
    fs, n = 12000, 20 * 12000
    g = line_psd(n, fs)
    t0 = time.perf_counter()
    x = es.stationary_nongaussian_signal(n, g, fs, k_u=6, rg=np.random.default_rng(11))
    took = time.perf_counter() - t0
    x = x * rms_target / np.std(x)
    errors = band_errors(x, fs)
    print(f"pyExSi stationary_nongaussian_signal (k_u=6): {took * 1000:.0f} ms in process, worst "
          f"third octave {max(abs(e) for _, e in errors):.3f} dB, kurtosis "
          f"{stats.kurtosis(x, fisher=False):.3f}")


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))
