#!/usr/bin/python3
"""Dam break of Martin & Moyce (1952): run the free-surface solver at a/10, a/20, a/40, compare the
surge front Z = x/a against the measurements (T = t sqrt(2g/a) <= 3.4), plot, print pass/fail.

Usage: validation/dam_break/run.py [--build DIR] [--grids 10,20,40] [--out DIR] [--solver mgpcg]
The runner is bench_dam_break (benchmarks/dam_break.cpp) in its `front` mode.
Bars (issue 4): RMS deviation <= 0.30 a at a/20 and a/40; |Z_20 - Z_40| < 0.05 a at every data time.
"""
import argparse
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def load_data():
    rows = [l.strip().split(",") for l in open(os.path.join(HERE, "martin_moyce_1952_n2.csv")) if l[:1].isdigit()]
    return np.array([[float(x) for x in r] for r in rows])


def load_run(path):
    rows = [l.strip().split(",") for l in open(path) if l[:1].isdigit()]
    a = np.array([[float(x) for x in r[:3]] for r in rows])
    return np.r_[0.0, a[:, 1]], np.r_[1.0, a[:, 2]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "surface"))
    ap.add_argument("--grids", default="10,20,40")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "dam_break"))
    ap.add_argument("--solver", default="mgpcg")
    ap.add_argument("--T", type=float, default=3.4)
    args = ap.parse_args()
    grids = [int(g) for g in args.grids.split(",")]
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.build, "benchmarks", "bench_dam_break")
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build the target bench_dam_break first")
    data = load_data()
    sel = data[:, 0] <= 3.4
    runs = {}
    for n in grids:
        csv = os.path.join(args.out, f"front_a{n}.csv")
        subprocess.run([exe, "front", str(n), str(args.T), csv, args.solver], check=True)
        runs[n] = load_run(csv)
    ok = True
    print(f"{'grid':>6} {'RMS/a':>7} {'max/a':>7} {'mean/a':>7}")
    zi = {}
    for n in grids:
        T, Z = runs[n]
        zi[n] = np.interp(data[sel, 0], T, Z)
        dev = zi[n] - data[sel, 1]
        rms, mx, mean = np.sqrt(np.mean(dev ** 2)), np.max(np.abs(dev)), np.mean(dev)
        bar = n in (20, 40)
        passed = rms <= 0.30
        ok &= passed or not bar
        print(f"a/{n:<4} {rms:7.3f} {mx:7.3f} {mean:+7.3f}" + (f"   RMS <= 0.30: {'pass' if passed else 'FAIL'}" if bar else ""))
    if 20 in zi and 40 in zi:
        d = np.max(np.abs(zi[20] - zi[40]))
        passed = d < 0.05
        ok &= passed
        print(f"max |Z(a/20) - Z(a/40)| = {d:.3f} a   (< 0.05: {'pass' if passed else 'FAIL'})")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for n in grids:
            ax.plot(runs[n][0], runs[n][1], label=f"sidelaunch a/{n}")
        ax.plot(data[:, 0], data[:, 1], "ko", label="Martin & Moyce (1952), n² = 2")
        ax.set_xlabel(r"$T = t\,(2g/a)^{1/2}$")
        ax.set_ylabel(r"$Z = x/a$")
        ax.set_xlim(0, 3.5)
        ax.set_ylim(1, 5)
        ax.grid(alpha=0.3)
        ax.legend()
        ax.set_title("Dam break: surge front")
        png = os.path.join(args.out, "dam_break_front.png")
        fig.tight_layout()
        fig.savefig(png, dpi=120)
        print(f"plot: {png}")
    except ImportError:
        print("matplotlib not available: no plot")
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
