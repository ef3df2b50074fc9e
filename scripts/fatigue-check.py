#!/usr/bin/env python3
"""The service's fatigue damage against FLife 2.3 and the `rainflow` package, through its socket.

    fatigue-check.py [SERVICE_BIN]

Starts the service on a free loopback port, then:

- spectral methods: for dense PSDs (the service's own random-vibration response PSD, as a
  stress PSD), a bimodal PSD and a wideband PSD, posts each to /v1/fatigue-damage and builds
  FLife's SpectralData from the same points, with its moments, rates and bandwidth parameters
  set to the service's (FLife integrates by trapezoids; the service integrates the PSD linear
  between its points exactly: the same moments make the methods comparable). Each method's
  life must equal FLife's (Narrowband, WirschingLight, TovoBenasciutti method 2, Dirlik,
  ZhaoBaker method 1) to 1e-9; the narrow band the closed form to 1e-12.
- rainflow: random and adversarial records (plateaus, equal peaks, two points, monotone,
  constant stretches), each counted by rainflow.extract_cycles: the same ranges, means and
  counts, exactly, in the same order; the Miner damage to 1e-12.
- damage spectrum of a PSD (/v1/damage-spectrum): σ_z and ν₀⁺ by an independent quadrature
  (scipy.integrate.quad of |H_z|²·G, log-log between the breakpoints), the damage to 1e-9;
  the equivalent PSD's own narrow-band damage (Miles' σ_z, ν₀⁺ = fn) over the test equal to
  the environment's to 1e-9.
- moments: every PSD's m0 … m4 against their exact integrals in rationals (a 1 mHz segment at
  20 kHz among them), to 1e-12; Wirsching–Light past k ≈ 28, where FLife's damage is negative
  and the service's null.
- damage spectrum of a record: the response of each oscillator by scipy.signal.lsim on the
  record upsampled 40 times (linear between its points: first-order hold is exact there),
  counted by the rainflow package, the damage to 1e-3.
- mean stress: a random record with a tensile mean, counted by the rainflow package, each
  cycle corrected here (Goodman, Gerber, Soderberg, SWT, Morrow) and summed by Miner: the
  service's damage to 1e-9; the rainflow matrix against numpy.histogram2d of the answer's
  own cycles over its own edges, the counts as weights: equal.
- sine environments of the damage spectrum: a sine's damage f·T·z^b and z against the closed
  form (1e-12); a logarithmic sweep's damage against scipy.integrate.quad of
  sweeps·(60/(ln2·R))·z(f)^b over the band, split at each resonance (1e-9).
"""

import json
import math
import pathlib
import sys
import urllib.error
import urllib.request

import service

import numpy as np
from scipy import integrate, signal
from scipy.special import gamma as Gamma
import rainflow
import FLife

TOLERANCE = 1e-9
K, S_REF, N_REF = 5.0, 200.0, 1e6  # MPa
C = N_REF * S_REF**K


def post(base, path, body):
    req = urllib.request.Request(f"{base}{path}", data=json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        raise SystemExit(f"{e.code} from {path}: {e.read().decode()[:800]}")


def flife_lives(f, g_mpa, answer):
    """FLife's lives for the PSD (MPa²/Hz), its spectral data set to the service's moments."""
    sd = FLife.SpectralData(input={"PSD": np.asarray(g_mpa), "f": np.asarray(f)})
    m = answer["moments"]
    scale = 1e-12  # Pa² → MPa²
    # FLife's moments are in rad/s: m_i(ω) = (2π)^i·m_i(Hz); the methods use its m0, m1, m2, m4
    # through ratios and its rates in Hz.
    two_pi = 2 * math.pi
    sd.moments = np.array([m["m0"] * scale, m["m1"] * scale * two_pi, m["m2"] * scale * two_pi**2,
                           float("nan"), m["m4"] * scale * two_pi**4])
    sd.nu = answer["zero_crossing_rate_hz"]
    sd.m_p = answer["peak_rate_hz"]
    sd.alpha1 = m["m1"] / math.sqrt(m["m0"] * m["m2"])
    sd.alpha2 = answer["irregularity_factor"]
    return {
        "narrowband": FLife.Narrowband(sd).get_life(C, K),
        "wirsching_light": FLife.WirschingLight(sd).get_life(C, K),
        "tovo_benasciutti": FLife.TovoBenasciutti(sd).get_life(C, K, method="method 2"),
        "dirlik": FLife.Dirlik(sd).get_life(C, K),
        "zhao_baker": FLife.ZhaoBaker(sd).get_life(C, K, method="method 1"),
    }


def exact_moments(f, g):
    """m0, m1, m2, m4 of the PSD linear between (f, g), integrated exactly in rationals of the
    doubles given, then rounded once."""
    from fractions import Fraction
    m = [Fraction(0)] * 4
    for (f0, f1), (g0, g1) in zip(zip(f, f[1:]), zip(g, g[1:])):
        f0, f1, g0, g1 = (Fraction(x) for x in (f0, f1, g0, g1))
        if f1 <= f0:
            continue
        slope = (g1 - g0) / (f1 - f0)
        a = g0 - slope * f0
        for j, i in enumerate((0, 1, 2, 4)):
            m[j] += a * (f1 ** (i + 1) - f0 ** (i + 1)) / (i + 1) + slope * (f1 ** (i + 2) - f0 ** (i + 2)) / (i + 2)
    return [float(x) for x in m]


def main(binary):
    server, base = service.start(binary)
    failures, worst = [], 0.0
    worst_m = [0.0]
    try:
        sn = {"exponent": K, "reference_stress": f"{S_REF} MPa", "reference_cycles": N_REF}
        # The service's own random-vibration response PSD, read as a stress PSD in MPa²/Hz.
        rv = post(base, "/v1/random-vibration", {
            "psd": {"frequencies": [20, 80, 350, 2000], "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]},
            "system": {"natural_frequency": 200, "q_factor": 10}, "response_psd_points": 2000})
        dense_f = rv["response_psd"]["frequency_hz"]
        dense_g = [v * 1e-2 for v in rv["response_psd"]["acceleration"]]
        f = np.linspace(0, 1000, 2001)
        bimodal = 5.0 * np.exp(-((f - 50) / 5) ** 2) + 1.0 * np.exp(-((f - 600) / 40) ** 2)
        psds = {
            "random-vibration response": (dense_f, dense_g),
            "bimodal": (f.tolist(), bimodal.tolist()),
            "wideband": ([1.0, 2000.0], [10.0, 10.0]),
            "narrow": ([99.0, 100.0, 101.0], [0.0, 50.0, 0.0]),
        }
        # A narrow steep segment far from 0 Hz: a 1 mHz spike at 20 kHz.
        psds["1 mHz at 20 kHz"] = ([10.0, 19999.999, 20000.0, 20000.001, 30000.0], [1e-3, 1e-3, 500.0, 1e-2, 1e-2])
        for name, (fs, gs) in psds.items():
            answer = post(base, "/v1/fatigue-damage", {
                "sn_curve": sn, "psd": {"frequencies": fs, "values": [f"{g!r} MPa^2/Hz" for g in gs]},
                "duration": 3600})
            want = flife_lives(fs, gs, answer)
            for method, life in want.items():
                got = answer["methods"][method]["life_s"]
                err = abs(got - life) / life
                worst = max(worst, err)
                if err > TOLERANCE:
                    failures.append(f"{name} {method}: life {got} s, FLife {life} s ({err:.2e})")
            # The moments against their exact integrals in rationals (the doubles' own values).
            exact = exact_moments(fs, [g * 1e12 for g in gs])
            for key, want_m in zip(("m0", "m1", "m2", "m4"), exact):
                err = abs(answer["moments"][key] - want_m) / want_m
                worst_m[0] = max(worst_m[0], err)
                if err > 1e-12:
                    failures.append(f"{name} {key}: {answer['moments'][key]!r} vs exact {want_m!r} ({err:.2e})")
            m0 = answer["moments"]["m0"] * 1e-12
            nb = answer["zero_crossing_rate_hz"] * math.sqrt(2 * m0) ** K * math.gamma(1 + K / 2) / C
            if abs(answer["methods"]["narrowband"]["damage_rate_per_s"] - nb) > 1e-12 * nb:
                failures.append(f"{name}: narrow band {answer['methods']['narrowband']['damage_rate_per_s']} vs {nb}")
            print(f"ok  {name}: α₂ = {answer['irregularity_factor']:.4f}, Dirlik life {answer['methods']['dirlik']['life_s']:.6g} s")
        # Rainflow: the same cycles, exactly.
        rng = np.random.default_rng(7)
        records = {
            "random": (rng.normal(0, 50e6, 20000)).tolist(),
            "random walk": np.cumsum(rng.normal(0, 5e6, 20000)).tolist(),
            "plateaus": [0, 1e7, 1e7, 1e7, -2e7, -2e7, 3e7, 3e7, 3e7, -1e7, 0, 0, 2e7, 2e7, -3e7, 1e7],
            "equal peaks": [0, 5e7, -5e7, 5e7, -5e7, 5e7, -5e7, 5e7, -5e7, 5e7, -5e7, 5e7, -5e7, 5e7, -5e7, 0],
            "monotone": [float(i) * 1e6 for i in range(16)],
            "two values": [1e7, -1e7] * 8,
            "constant then a step": [0.0] * 8 + [4e7] * 8,
            "integers": rng.integers(-5, 6, 5000).astype(float).tolist(),
        }
        for name, x in records.items():
            answer = post(base, "/v1/fatigue-damage", {"sn_curve": sn, "record": {"sample_rate": 1000, "values": x}})
            want = [(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles(x)]
            got = list(zip(answer["cycles"]["range"], answer["cycles"]["mean"], answer["cycles"]["count"]))
            if got != want:
                failures.append(f"rainflow {name}: {len(got)} cycles, the package {len(want)}; first difference at "
                                f"{next((i for i, (a, b) in enumerate(zip(got, want)) if a != b), min(len(got), len(want)))}")
            damage = sum(c * (r / 2 / (S_REF * 1e6)) ** K / N_REF for r, _, c in want)
            own = len(x) / 1000
            if abs(answer["damage"] - damage) > 1e-12 * max(damage, 1e-300):
                failures.append(f"rainflow {name}: damage {answer['damage']} vs {damage}")
            if abs(answer["record_duration_s"] - own) > 1e-15:
                failures.append(f"rainflow {name}: duration {answer['record_duration_s']}")
            print(f"ok  rainflow {name}: {len(want)} cycles, damage {answer['damage']:.6g}")
        # The damage spectrum of a PSD, against an independent quadrature.
        bf = np.array([20.0, 80.0, 350.0, 2000.0])
        bg = np.array([0.01, 0.04, 0.04, 0.007]) * 9.80665**2
        b_exp, q, t_env, t_test = 8.0, 10.0, 3.6e6, 3600.0
        zeta = 1 / (2 * q)
        ds = post(base, "/v1/damage-spectrum", {
            "psd": {"frequencies": bf.tolist(), "values": bg.tolist()}, "duration": t_env,
            "natural_frequencies": {"from": 25, "to": 1500, "points": 7}, "q_factor": q,
            "fatigue_exponent": b_exp, "test_duration": t_test})
        def g_at(f):
            i = min(max(np.searchsorted(bf, f) - 1, 0), len(bf) - 2)
            return bg[i] * (f / bf[i]) ** (math.log(bg[i + 1] / bg[i]) / math.log(bf[i + 1] / bf[i]))
        for i, fn in enumerate(ds["fds"]["frequency_hz"]):
            wn = 2 * math.pi * fn
            h2 = lambda f: 1 / (wn**4 * ((1 - (f / fn) ** 2) ** 2 + (2 * zeta * f / fn) ** 2))
            cuts = sorted(set(bf.tolist() + [c for c in (fn * (1 - 4 * zeta), fn, fn * (1 + 4 * zeta)) if bf[0] < c < bf[-1]]))
            m0 = sum(integrate.quad(lambda f: h2(f) * g_at(f), a, b, epsabs=0, epsrel=1e-13, limit=500)[0] for a, b in zip(cuts, cuts[1:]))
            m2 = sum(integrate.quad(lambda f: f * f * h2(f) * g_at(f), a, b, epsabs=0, epsrel=1e-13, limit=500)[0] for a, b in zip(cuts, cuts[1:]))
            nu = math.sqrt(m2 / m0)
            want = nu * t_env * (math.sqrt(2 * m0)) ** b_exp * Gamma(1 + b_exp / 2)
            got = ds["fds"]["damage"][i]
            if abs(got - want) > 1e-9 * want:
                failures.append(f"FDS of a PSD at {fn} Hz: {got} vs quadrature {want} ({abs(got - want) / want:.2e})")
            g_eq = ds["equivalent_psd"]["acceleration"][i]
            sigma = math.sqrt(q * g_eq / (32 * math.pi**3 * fn**3))
            back = fn * t_test * (math.sqrt(2) * sigma) ** b_exp * Gamma(1 + b_exp / 2)
            if abs(back - got) > 1e-9 * got:
                failures.append(f"equivalent PSD at {fn} Hz does {back}, the environment {got}")
        print(f"ok  damage spectrum of a PSD: {len(ds['fds']['damage'])} oscillators against quad")
        # The damage spectrum of a record, against lsim on a fine grid and the rainflow package.
        fs_rec = 10000.0
        n = 2000
        t = np.arange(n) / fs_rec
        acc = (np.exp(-30 * t) * (40 * np.sin(2 * np.pi * 300 * t) + 25 * np.sin(2 * np.pi * 1100 * t + 1))
               + rng.normal(0, 3, n))
        acc[0] = acc[-1] = 0.0
        rec = post(base, "/v1/damage-spectrum", {
            "record": {"times": t.tolist(), "accelerations": acc.tolist()}, "fatigue_exponent": 5,
            "natural_frequencies": {"from": 100, "to": 1600, "points_per_octave": 1}, "q_factor": 10})
        fine = np.linspace(t[0], t[-1], (n - 1) * 40 + 1)
        fine_acc = np.interp(fine, t, acc)
        worst_rec = 0.0
        for i, fn in enumerate(rec["fds"]["frequency_hz"]):
            wn = 2 * math.pi * fn
            sys_ = signal.lti([-1.0], [1.0, 2 * 0.05 * wn, wn * wn])
            _, z, _ = signal.lsim(sys_, fine_acc, fine, interp=True)
            want = sum(c * (r / 2) ** 5 for r, _, c, _, _ in rainflow.extract_cycles(np.concatenate([[0.0], z])))
            got = rec["fds"]["damage"][i]
            err = abs(got - want) / want
            worst_rec = max(worst_rec, err)
            if err > 1e-3:
                failures.append(f"FDS of a record at {fn} Hz: {got} vs lsim + rainflow {want} ({err:.2e})")
        print(f"ok  damage spectrum of a record: {len(rec['fds']['damage'])} oscillators, {worst_rec:.2e} from lsim + rainflow at most")
        check_mean_stress(base, rainflow, failures)
        check_sine_environments(base, failures)
        # Past k ≈ 28 Wirsching–Light's a_k = 0.926 − 0.033k is negative, and so is FLife's
        # damage: the service gives null and says why (where they differ, on purpose).
        steep = post(base, "/v1/fatigue-damage", {
            "sn_curve": {"exponent": 30, "reference_stress": f"{S_REF} MPa", "reference_cycles": N_REF},
            "psd": {"frequencies": [10, 100, 300, 500], "values": ["1 MPa^2/Hz", "10 MPa^2/Hz", "10 MPa^2/Hz", "1 MPa^2/Hz"]},
            "duration": 3600})
        sd = FLife.SpectralData(input={"PSD": np.array([1.0, 10.0, 10.0, 1.0]), "f": np.array([10.0, 100.0, 300.0, 500.0])})
        flife_wl = FLife.WirschingLight(sd).get_life(N_REF * S_REF**30, 30.0)
        if steep["methods"]["wirsching_light"] is not None or flife_wl >= 0:
            failures.append(f"Wirsching–Light at k = 30: the service {steep['methods']['wirsching_light']}, FLife's life {flife_wl}")
        print(f"ok  Wirsching–Light at k = 30: FLife's life {flife_wl:.3g} s (negative), the service null")
        print(f"ok  moments against exact rational integration: {worst_m[0]:.2e} at most")
        print(f"fatigue-damage against FLife {FLife.__version__ if hasattr(FLife, '__version__') else '2.3'} and "
              f"rainflow {rainflow.__version__}: largest difference of a life {worst:.2e} (tolerance {TOLERANCE})")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    finally:
        server.terminate()
        server.wait()


def check_mean_stress(base, rainflow, failures):
    rng = np.random.default_rng(5)
    x = 120e6 + 80e6 * signal.lfilter([1.0], [1.0, -0.9], rng.standard_normal(4000)) / 2.3
    su, sy, sf, k = 900e6, 600e6, 1200e6, 5.0
    corrections = {
        "goodman": ({"ultimate_strength": su}, lambda a, m: a / (1 - m / su)),
        "gerber": ({"ultimate_strength": su}, lambda a, m: a / (1 - (max(m, 0) / su) ** 2)),
        "soderberg": ({"yield_strength": sy}, lambda a, m: a / (1 - m / sy)),
        "swt": ({}, lambda a, m: math.sqrt((m + a) * a) if m + a > 0 else 0.0),
        "morrow": ({"fatigue_strength_coefficient": sf}, lambda a, m: a / (1 - m / sf)),
    }
    worst_ms = 0.0
    for name, (strength, eq) in corrections.items():
        answer = post(base, "/v1/fatigue-damage", {
            "sn_curve": {"exponent": k, "reference_stress": f"{S_REF} MPa", "reference_cycles": N_REF},
            "record": {"sample_rate": 1000, "values": x.tolist()},
            "mean_stress": dict(correction=name, **strength),
            "matrix": {"range_bins": 12, "mean_bins": 9}})
        want = sum(c * (eq(r / 2, m) / (S_REF * 1e6)) ** k / N_REF
                   for r, m, c, _, _ in rainflow.extract_cycles(x))
        err = abs(answer["damage"] - want) / want
        worst_ms = max(worst_ms, err)
        if err > 1e-9:
            failures.append(f"mean stress {name}: damage {answer['damage']} vs {want} ({err:.2e})")
        m = answer["rainflow_matrix"]
        c = answer["cycles"]
        hist, _, _ = np.histogram2d(c["range"], c["mean"], bins=[m["range_edges"], m["mean_edges"]],
                                    weights=c["count"])
        if not np.array_equal(hist, np.array(m["counts"])):
            failures.append(f"rainflow matrix ({name}): not numpy's histogram2d of its cycles")
    print(f"ok  mean-stress corrections against rainflow + the closed forms: {worst_ms:.2e} at most; "
          f"the rainflow matrix is numpy's histogram2d of its own cycles")


def check_sine_environments(base, failures):
    g, zeta, b = 9.80665, 0.03, 8.0
    band = {"from": 10, "to": 1000, "points": 15}
    h = lambda r: 1 / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)
    sine = post(base, "/v1/damage-spectrum", {
        "sine": {"frequency": 120, "amplitude": "3 g", "duration": "1 h"},
        "natural_frequencies": band, "damping_ratio": zeta, "fatigue_exponent": b})
    sweep = post(base, "/v1/damage-spectrum", {
        "sine_sweep": {"from": 5, "to": 2000, "rate_octaves_per_min": 2, "amplitude": "1.5 g",
                       "sweeps": 3},
        "natural_frequencies": band, "damping_ratio": zeta, "fatigue_exponent": b})
    worst_sine = worst_sweep = 0.0
    for i, fn in enumerate(sine["fds"]["frequency_hz"]):
        wn = 2 * math.pi * fn
        z = 3 * g / wn**2 * h(120 / fn)
        worst_sine = max(worst_sine, abs(sine["ers"]["relative_displacement"][i] / z - 1),
                         abs(sine["fds"]["damage"][i] / (120 * 3600 * z**b) - 1))
        zf = lambda f: (1.5 * g / wn**2 * h(f / fn)) ** b
        pieces = [5, fn * (1 - 10 * zeta), fn, fn * (1 + 10 * zeta), 2000]
        integral = sum(integrate.quad(zf, a, c, epsabs=0, epsrel=1e-13, limit=500)[0]
                       for a, c in zip(pieces, pieces[1:]))
        want = 3 * 60 / (math.log(2) * 2) * integral
        worst_sweep = max(worst_sweep, abs(sweep["fds"]["damage"][i] / want - 1))
    if worst_sine > 1e-12:
        failures.append(f"sine environment: {worst_sine:.2e} from the closed form")
    if worst_sweep > 1e-9:
        failures.append(f"sine sweep: {worst_sweep:.2e} from scipy's quad")
    print(f"ok  damage spectrum of a sine: {worst_sine:.2e} from the closed form; of a sweep: "
          f"{worst_sweep:.2e} from scipy.integrate.quad")


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))
