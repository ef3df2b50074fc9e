#!/usr/bin/env python3
"""The service's random drives against scipy and its shock pulses against pyyeti, through
its socket.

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

Then posts shock pulses (the ramp-plateau 10 g at 10 Hz to 1,000 g at 2 kHz, flat to 10 kHz,
Q = 10, 0.2 s at 100 kHz, by wavelets and by damped sines; and a 20-frequency one, 100 Hz to
8 kHz) and checks with pyyeti's `srs` (absolute acceleration, maximax over the pulse and after
it, zeros appended for ten periods of the lowest oscillator, upsampled linearly to 200 points a
cycle: the service's series is linear between samples) that the achieved SRS the service
reports is pyyeti's to 1e-3, that pyyeti's SRS is within the tolerance, and that velocity and
displacement are numpy's trapezoid integrals of the acceleration (to the rule's own error at
ten samples a cycle, 5e-3 of their peak) and end at rest.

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


def post(base, body, route="random-synthesis"):
    req = urllib.request.Request(f"{base}/v1/{route}", data=json.dumps(body).encode(),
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
        check_pulses(base, failures)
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


def check_pulses(base, failures):
    from pyyeti import srs

    ramp = {"frequencies": [10, 2000, 10000], "values": ["10 g", "1000 g", "1000 g"]}
    twenty = {"frequencies": [100, 1000, 8000], "values": ["50 g", "500 g", "500 g"]}
    cases = [("ramp-plateau, wavelets", {"srs": ramp, "duration": "0.2 s"}),
             ("ramp-plateau, damped sines", {"srs": ramp, "duration": "0.2 s",
                                             "method": "damped_sines"}),
             ("20 frequencies, wavelets, seed 5", {"srs": twenty, "duration": "40 ms", "seed": 5})]
    for name, body in cases:
        t0 = time.perf_counter()
        answer = json.loads(post(base, body, "shock-synthesis"))
        took = time.perf_counter() - t0
        fs = answer["sample_rate_hz"]
        s = answer["series"]
        a, v, d = (np.array(s[k]) for k in ("acceleration", "velocity", "displacement"))
        check = answer["srs_check"]
        f, achieved = np.array(check["frequency_hz"]), np.array(check["achieved"])
        target = np.array(check["target"])
        t1 = time.perf_counter()
        # Zeros after the pulse for ten periods of the lowest oscillator: its residual peak
        # (the service's maximax runs to the end of time; pyyeti's "total" adds less).
        padded = np.concatenate([a, np.zeros(int(10 * fs / f[0]))])
        theirs = srs.srs(padded, fs, f, 10, time="total", ppc=200, rolloff="linear")
        their_time = time.perf_counter() - t1
        worst = float(np.max(np.abs(theirs / achieved - 1)))
        db = 20 * np.log10(theirs / target)
        vi = np.concatenate([[0], np.cumsum((a[1:] + a[:-1]) / 2) / fs])
        di = np.concatenate([[0], np.cumsum((v[1:] + v[:-1]) / 2) / fs])
        dv = float(np.max(np.abs(vi - v)) / np.max(np.abs(v)))
        dd = float(np.max(np.abs(di - d)) / np.max(np.abs(d)))
        rest = max(abs(v[-1]) / np.max(np.abs(v)), abs(d[-1]) / np.max(np.abs(d)))
        print(f"shock {name}: {len(f)} frequencies, {answer['iterations']} iterations, "
              f"{took * 1000:.0f} ms through HTTP; pyyeti srs {their_time * 1000:.0f} ms, "
              f"differs by {worst:.1e}, {db.min():+.2f} to {db.max():+.2f} dB of the target; "
              f"velocity {dv:.1e}, displacement {dd:.1e} of the trapezoid integrals; at rest "
              f"to {rest:.1e}")
        if not answer["within_tolerance"]:
            failures.append(f"shock {name}: not within tolerance: {answer['warnings']}")
        if worst > 1e-3:
            failures.append(f"shock {name}: pyyeti's srs differs by {worst:.2e}")
        if db.min() < -1.5 - 0.02 or db.max() > 3 + 0.02:
            failures.append(f"shock {name}: pyyeti's srs {db.min():+.2f} to {db.max():+.2f} dB")
        if dv > 5e-3 or dd > 5e-3 or rest > 1e-9:
            failures.append(f"shock {name}: integrals {dv:.1e} {dd:.1e}, at rest to {rest:.1e}")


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
