#!/usr/bin/env python3
"""The matplotlib peer of `waterbed bench-ui`: the same design view redrawn per edit.

What python-control's sisotool and pyfda do on every slider step: update the curves of a
1400x900 px figure (a z-plane and the four plots of the design window: Q magnitude and phase,
sensitivity, waterbed with its two shaded areas, robust stability) and redraw the canvas (Agg,
no display, no blitting). The responses are Waterbed's own (`waterbed response`) for the
bench-ui project (wafer stage with N bands from 20 Hz to 0.35 fs, log-spaced) at 41 values of
alpha around the preset's 0.98, a sweep like bench-ui's slider makes, so both draw the same
curves on the same grids (which are refined around the bands, so their length follows alpha). Rendering only: the
responses are computed before the clock starts. Each curve gets the full grid, as a matplotlib
user passes it (matplotlib's Agg path simplification is on by default). The robust-stability
bound is not in `waterbed response`'s CSV; the peer draws |T| there, a curve of the same length.

Prints bench-ui's JSON keys (p50Ms, p95Ms, maxMs, samples) for one run.

usage: python3 bench/ui/bench_matplotlib.py [WATERBED_BINARY] [--bands N] [--steps K]
needs: python3-matplotlib (apt-get install python3-matplotlib)
"""
import argparse
import csv
import io
import json
import math
import subprocess
import sys
import time

try:
    import matplotlib
except ImportError:
    sys.exit("bench_matplotlib.py needs python3-matplotlib: apt-get install python3-matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FS = 2500.0  # the wafer-stage preset's sample rate


def bench_bands(n):
    """The bands of ui/ui_bench.cpp's benchProject."""
    lo, hi = 20.0, 0.35 * FS
    if n == 1:
        return [round(lo * (hi / lo) ** 0.5)]
    return [round(lo * (hi / lo) ** (i / (n - 1))) for i in range(n)]


def responses(binary, bands, alpha):
    cmd = [binary, "response", "--preset", "wafer-stage", "--alpha", repr(alpha)]
    for b in bands:
        cmd += ["--band", str(b)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def nice_range(y, floor, ceiling, step):
    """ui/plot_helper.cpp's niceRange: the axes follow the data as in the window."""
    y = y[np.isfinite(y)]
    lo = min(max(float(y.min()), floor), ceiling)
    hi = min(max(float(y.max()), lo), ceiling)
    pad = 0.05 * (hi - lo)
    lo = step * math.floor((lo - pad) / step)
    hi = step * math.ceil((hi + pad) / step)
    return lo, max(hi, lo + step)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary", nargs="?", default="build/app/waterbed")
    ap.add_argument("--bands", type=int, default=10)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--png", help="also save the last frame (to look at what was timed)")
    args = ap.parse_args()

    bands = bench_bands(args.bands)
    alphas = [0.98 + 0.0005 * (k - 20) for k in range(41)]
    frames = [responses(args.binary, bands, a) for a in alphas]
    ln = math.log(10.0) / 20.0

    fig = plt.figure(figsize=(14, 9), dpi=100)
    grid = fig.add_gridspec(2, 3, width_ratios=[0.8, 1, 1])
    zp = fig.add_subplot(grid[:, 0], aspect="equal")
    qa = fig.add_subplot(grid[0, 1])
    qp = qa.twinx()
    sa = fig.add_subplot(grid[0, 2])
    wa = fig.add_subplot(grid[1, 1])
    ra = fig.add_subplot(grid[1, 2])
    t = np.linspace(0, 2 * np.pi, 400)
    zp.plot(np.cos(t), np.sin(t), "k-", lw=1)
    w = 2 * np.pi * np.array(bands) / FS
    zp.plot(np.cos(w), np.sin(w), "o", color="tab:green")
    poles, = zp.plot([], [], "x", color="tab:red")
    zp.set_xlim(-1.2, 1.2)
    zp.set_ylim(-1.2, 1.2)
    zp.grid(True)
    zp.set_title("z-plane")
    f0 = frames[0]
    hz = f0["hz"]
    q_mag, = qa.semilogx(hz, f0["q_db"], label="|Q|")
    q_ph, = qp.semilogx(hz, f0["q_deg"], "--", color="tab:orange", label="phase Q")
    qa.set_title("Q filter")
    s0, = sa.semilogx(hz, f0["s0_db"], "--", color="grey", label="|S_o| baseline")
    s, = sa.semilogx(hz, f0["s_db"], label="|S| with DOB")
    om, = sa.semilogx(hz, f0["one_minus_zmq_db"], color="tab:red", label="|1 - z^-m Q|")
    sa.set_title("Sensitivity")
    wline, = wa.plot(hz, f0["one_minus_zmq_db"] * ln, color="tab:red", label="ln |1 - z^-m Q|")
    wa.axhline(0.0, color="grey", ls=":")
    wa.set_title("Waterbed")
    rq, = ra.semilogx(hz, f0["q_db"], label="|Q|")
    rb, = ra.semilogx(hz, f0["t_db"], "--", color="tab:green", label="|T| (for the bound)")
    ra.set_title("Robust stability")
    for a in (qa, sa, wa, ra):
        a.grid(True, which="both", alpha=0.3)
        a.legend(loc="lower left", fontsize="small")
        a.set_xlabel("Frequency (Hz)")
    qa.set_xlim(hz[0], hz[-1])
    sa.set_xlim(hz[0], hz[-1])
    ra.set_xlim(hz[0], hz[-1])
    wa.set_xlim(0, hz[-1])
    fills = []
    fig.tight_layout()
    fig.canvas.draw()

    times = []
    for k in range(args.steps):
        phase = k % 80
        offset = phase - 20 if phase < 40 else 60 - phase  # bench-ui's +-20 step sweep
        f = frames[offset + 20]
        t0 = time.perf_counter()
        q_mag.set_data(f["hz"], f["q_db"])
        q_ph.set_data(f["hz"], f["q_deg"])
        qa.set_ylim(*nice_range(f["q_db"], -60, 60, 10))
        qp.set_ylim(*nice_range(f["q_deg"], -1e6, 1e6, 45))
        s0.set_data(f["hz"], f["s0_db"])
        s.set_data(f["hz"], f["s_db"])
        om.set_data(f["hz"], f["one_minus_zmq_db"])
        sa.set_ylim(*nice_range(np.concatenate([f["s0_db"], f["s_db"], f["one_minus_zmq_db"]]),
                                -80, 40, 10))
        y = f["one_minus_zmq_db"] * ln
        wline.set_data(f["hz"], y)
        for p in fills:
            p.remove()
        fills = [wa.fill_between(f["hz"], y, 0, where=y < 0, color="tab:blue", alpha=0.35),
                 wa.fill_between(f["hz"], y, 0, where=y > 0, color="tab:red", alpha=0.35)]
        wa.set_ylim(*nice_range(y, -4, 4, 0.5))
        rq.set_data(f["hz"], f["q_db"])
        rb.set_data(f["hz"], f["t_db"])
        ra.set_ylim(*nice_range(np.concatenate([f["q_db"], f["t_db"]]), -60,
                                max(f["q_db"].max(), 0) + 60, 10))
        r = alphas[offset + 20]
        poles.set_data(r * np.cos(np.concatenate([w, -w])), r * np.sin(np.concatenate([w, -w])))
        fig.canvas.draw()
        times.append(1e3 * (time.perf_counter() - t0))

    if args.png:
        fig.savefig(args.png)
    times.sort()

    def at(q):
        return times[min(max(math.ceil(q * len(times)), 1), len(times)) - 1]

    print(json.dumps({"bands": args.bands, "gridPoints": int(hz.size), "samples": len(times),
                      "p50Ms": at(0.5), "p95Ms": at(0.95), "maxMs": times[-1]}, indent=4))


if __name__ == "__main__":
    main()
