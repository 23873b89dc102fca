#!/usr/bin/env python3
"""The peer of bench/design_bench.cpp in Debian's python3-scipy.

Does the same work as `designAndResponses`: design the direct Q for the wafer stage (m = 2, alpha
0.99, n bands) by the Diophantine equation, then evaluate Q, 1 - z^-m Q, S_o, S (Y eq. 9), T and
P C on the same number of grid points with scipy.signal.freqz (expanded polynomials, what a
MATLAB/SciPy user writes). Prints the median time per design+evaluation for 1, 5 and 10 bands
and, when given the C++ benchmark's JSON (`design_bench --benchmark_format=json > b.json`), the
ratio; then the same for the Diophantine solve alone (np.linalg.solve on the Sylvester matrix
against `diophantineOnly`, core/diophantine.h).

With `--bench PATH/design_bench` both sides run in one process tree, interleaved: ROUNDS rounds
(default 5), each one run of the C++ benchmark (its CPU time per iteration) followed by the
SciPy timing (CPU time, time.process_time), so both see the same load of a shared machine; the
medians are over all rounds.

usage: python3 bench/design_scipy.py [b.json]
       python3 bench/design_scipy.py --bench build/bench/design_bench [ROUNDS]
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy import signal

FS = 2500.0
M = 2


def band_poly(freqs, r):
    p = np.array([1.0])
    for f in freqs:
        w = 2 * np.pi * f / FS
        p = np.convolve(p, [1.0, -2 * r * np.cos(w), r * r])
    return p


def design(freqs, alpha):
    a_alpha = band_poly(freqs, alpha)
    a_beta = band_poly(freqs, 1.0)
    na = len(a_beta) - 1
    n = M + na
    s = np.zeros((n, n))
    for j in range(M):
        s[j:j + na + 1, j] = a_beta
    for j in range(na):
        s[M + j, M + j] = 1.0
    sol = np.linalg.solve(s, np.concatenate([a_alpha, np.zeros(n - len(a_alpha))]))
    return sol[M:], a_alpha  # B_Q, A_alpha


def plant_and_controller():
    bp = 3.129e-7 * np.array([0, 0, 1, 1])          # z^-2 (1 + z^-1)
    ap = np.array([1, -2, 1.0])
    wc = 2 * np.pi * 40
    t = 1 / FS
    zz, zp, zi = np.exp(-wc / np.sqrt(12) * t), np.exp(-wc * np.sqrt(12) * t), np.exp(-2 * np.pi * 4 * t)
    bc = np.convolve([1, -zz], [1, -zi])
    ac = np.convolve([1, -zp], [1, -1])
    z = np.exp(-1j * 2 * np.pi * 40 / FS)
    k = 1 / abs(np.polyval(bp[::-1], z) / np.polyval(ap[::-1], z) * np.polyval(bc[::-1], z) / np.polyval(ac[::-1], z))
    bn = np.array([1, -2, 1.0])                      # z^-m Phat^-1 numerator
    an = 3.129e-7 * 2 / 1.8 * np.array([1, 0.8])
    return bp, ap, k * bc, ac, bn, an


def run(nbands, points):
    freqs = [20.0 + 95.0 * i for i in range(nbands)]
    bp, ap, bc, ac, bn, an = plant_and_controller()
    w = np.geomspace(2 * np.pi * 0.25 / FS, np.pi, points)
    bq, aq = design(freqs, 0.99)
    _, q = signal.freqz(bq, aq, worN=w)
    _, p = signal.freqz(bp, ap, worN=w)
    _, c = signal.freqz(bc, ac, worN=w)
    _, pn = signal.freqz(bn, an, worN=w)
    zm = np.exp(-1j * M * w)
    om = 1 - zm * q
    l = p * c
    s = om / (1 + l + q * pn * p - zm * q)
    out = [20 * np.log10(np.abs(v)) for v in (q, om, 1 / (1 + l), s, 1 - s, l)]
    out += [np.unwrap(np.angle(v)) for v in (q, om, s, l)]
    return out


CLOCK = time.perf_counter


def median_time(nbands, points, reps=200):
    times = []
    for _ in range(reps):
        t0 = CLOCK()
        run(nbands, points)
        times.append(CLOCK() - t0)
    return float(np.median(times))


def median_design_time(nbands, reps=2000):
    freqs = [20.0 + 95.0 * i for i in range(nbands)]
    times = []
    for _ in range(reps):
        t0 = CLOCK()
        design(freqs, 0.99)
        times.append(CLOCK() - t0)
    return float(np.median(times))


def interleaved(bench, rounds):
    """Medians of both sides over `rounds` interleaved rounds, CPU time."""
    global CLOCK
    CLOCK = time.process_time
    cpp = {}
    py = {}
    for r in range(rounds):
        out = subprocess.run([bench, "--benchmark_format=json",
                              "--benchmark_filter=designAndResponses|diophantineOnly|designOnly"],
                             check=True, capture_output=True, text=True).stdout
        for b in json.loads(out)["benchmarks"]:
            cpp.setdefault(b["name"], []).append(
                b["cpu_time"] * {"us": 1e-6, "ms": 1e-3, "ns": 1e-9}[b["time_unit"]])
            if b["name"].startswith("designAndResponses/"):
                cpp.setdefault(b["name"] + ":points", []).append(int(b.get("gridPoints", 2500)))
        for n in (1, 5, 10):
            pts = cpp.get(f"designAndResponses/{n}:points", [2500])[-1]
            py.setdefault(("run", n), []).append(median_time(n, pts, 100))
        for n in (1, 5, 10, 24):
            py.setdefault(("design", n), []).append(median_design_time(n, 500))
    med = lambda v: float(np.median(v))
    print(f"{rounds} interleaved rounds, CPU time; load before/after: see uptime")
    print(f"{'bands':>5} {'scipy median (ms)':>18} {'waterbed median (ms)':>21} {'ratio':>7}")
    for n in (1, 5, 10):
        ts, tc = med(py[("run", n)]), med(cpp[f"designAndResponses/{n}"])
        print(f"{n:>5} {ts * 1e3:>18.3f} {tc * 1e3:>21.3f} {ts / tc:>7.2f}")
    print()
    print("Diophantine solve alone (numpy: dense Sylvester solve; waterbed: core/diophantine)")
    print(f"{'bands':>5} {'numpy median (us)':>18} {'waterbed median (us)':>21} {'ratio':>7}")
    for n in (1, 5, 10, 24):
        ts, tc = med(py[("design", n)]), med(cpp[f"diophantineOnly/{n}"])
        print(f"{n:>5} {ts * 1e6:>18.2f} {tc * 1e6:>21.2f} {ts / tc:>7.2f}")
    print()
    print("waterbed designOnly (us): " + ", ".join(
        f"{n} bands {med(cpp[f'designOnly/{n}']) * 1e6:.1f}" for n in (1, 5, 10)))


def cpp_medians(benchmarks, prefix):
    out = {}
    for b in benchmarks:
        name = b["name"]
        if name.startswith(prefix + "/") and b.get("aggregate_name", "median") == "median":
            n = int(name.split("/")[1].split("_")[0])
            out[n] = (b["real_time"] * {"us": 1e-6, "ms": 1e-3, "ns": 1e-9}[b["time_unit"]],
                      int(b.get("gridPoints", 2500)))
    return out


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--bench":
        interleaved(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 5)
        return
    benchmarks = []
    if len(sys.argv) > 1:
        with open(sys.argv[1]) as f:
            benchmarks = json.load(f)["benchmarks"]
    cpp = cpp_medians(benchmarks, "designAndResponses")
    print(f"{'bands':>5} {'scipy median (ms)':>18} {'waterbed median (ms)':>21} {'ratio':>7}")
    for n in (1, 5, 10):
        pts = cpp.get(n, (None, 2500))[1]
        ts = median_time(n, pts)
        if n in cpp:
            print(f"{n:>5} {ts * 1e3:>18.3f} {cpp[n][0] * 1e3:>21.3f} {ts / cpp[n][0]:>7.2f}")
        else:
            print(f"{n:>5} {ts * 1e3:>18.3f} {'-':>21} {'-':>7}")
    dio = cpp_medians(benchmarks, "diophantineOnly")
    print()
    print("Diophantine solve alone (numpy: dense Sylvester solve; waterbed: core/diophantine)")
    print(f"{'bands':>5} {'numpy median (us)':>18} {'waterbed median (us)':>21} {'ratio':>7}")
    for n in (1, 5, 10, 24):
        ts = median_design_time(n)
        if n in dio:
            print(f"{n:>5} {ts * 1e6:>18.2f} {dio[n][0] * 1e6:>21.2f} {ts / dio[n][0]:>7.2f}")
        else:
            print(f"{n:>5} {ts * 1e6:>18.2f} {'-':>21} {'-':>7}")


if __name__ == "__main__":
    main()
