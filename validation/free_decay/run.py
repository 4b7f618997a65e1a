#!/usr/bin/python3
"""Free heave decay of a half-submerged circular cylinder (R = 0.0762 m, 500 kg/m^3, released 0.1 R
above equilibrium in deep water with absorbing ends): run validation_free_decay
(validation/free_decay/free_decay.cpp), compare with the linear one-degree-of-freedom estimate from
Ursell's (1949) added mass and damping at the natural frequency, plot z(t) with the linear response
and its envelope, print PASS/FAIL.

Gate: the period from the zero crossings (mean over the first 3 periods) within 5 % of
T_n = 2 pi / omega_n (omega_n from omega^2 (m + a33(omega)) = rho g 2R L, Ursell's a*); the first two
ratios of successive peaks of one sign within 30 % of exp(-zeta omega_n T_d) (zeta from Ursell's b*);
|relative volume error| <= 1e-10; the run reached its end.

Usage: validation/free_decay/run.py [--build DIR] [--out DIR] [--extra "--rh 10 ..."] [--no-run]
"""
import argparse
import os
import shlex
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PERIOD_BAR, RATIO_BAR, VOL_BAR = 0.05, 0.30, 1e-10
N_RATIOS = 2


def load_summary(path):
    out = {}
    for line in open(path):
        k, _, v = line.strip().partition(",")
        if k and k != "key":
            out[k] = float(v)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "validation"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "validation", "free_decay"))
    ap.add_argument("--extra", default="", help="more options for validation_free_decay, e.g. '--rh 5 --spp 300'")
    ap.add_argument("--no-run", action="store_true", help="only check and plot the existing output")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.build, "validation", "free_decay", "validation_free_decay")
    if not args.no_run:
        if not os.path.exists(exe):
            sys.exit(f"{exe} not found: build the target validation_free_decay first")
        env = dict(os.environ)
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("OMP_WAIT_POLICY", "passive")
        cmd = [exe, "--out", args.out] + shlex.split(args.extra)
        print("$ " + " ".join(cmd), flush=True)
        t0 = time.time()
        rc = subprocess.run(cmd, env=env).returncode
        print(f"driver wall time {time.time() - t0:.0f} s, exit {rc}")
    s = load_summary(os.path.join(args.out, "free_decay_summary.csv"))
    lines = [l for l in open(os.path.join(args.out, "free_decay.csv")) if not l.startswith("#")]
    head = lines[0].strip().split(",")
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    t, z = data[:, head.index("t")], data[:, head.index("z_G")]
    R = s["R"]

    checks = []
    e_T = s["period"] / s["T_n"] - 1.0 if s["period"] > 0 else float("nan")
    checks.append((f"period {s['period']:.4f} s over {int(s['period_periods'])} periods vs T_n {s['T_n']:.4f} s: "
                   f"{100 * e_T:+.2f} % (damped T_d {s['T_d']:.4f} s: {100 * (s['period'] / s['T_d'] - 1):+.2f} %)",
                   s["period_periods"] >= 3 and abs(e_T) <= PERIOD_BAR))
    lin = s["ratio_linear"]
    for k in range(N_RATIOS):
        r = s.get(f"ratio_{k}")
        if r is None:
            checks.append((f"peak ratio {k}: missing", False))
            continue
        checks.append((f"peak ratio {k} (extremum {k + 2} / extremum {k}) {r:.4f} vs linear {lin:.4f}: "
                       f"{100 * (r / lin - 1):+.1f} %", abs(r / lin - 1) <= RATIO_BAR))
    more = [s[f"ratio_{k}"] for k in range(N_RATIOS, 20) if f"ratio_{k}" in s]
    checks.append((f"max |volume error| {s['volume_error_max']:.2e}", s["volume_error_max"] <= VOL_BAR))
    checks.append((f"reached t = {s['t_reached']:.3f} s", s["completed"] == 1.0))
    print(f"linear estimate (Ursell at omega* {s['omega_star']:.4f}: a* {s['a_star']:.4f}, b* {s['b_star']:.4f}): "
          f"T_n {s['T_n']:.4f} s, zeta {s['zeta']:.4f}, peak ratio per period {lin:.4f}")
    ok = True
    for what, passed in checks:
        ok &= passed
        print(f"  {'PASS' if passed else 'FAIL'}  {what}")
    if more:
        print("  (later peak ratios, not gated: " + ", ".join(f"{r:.3f}" for r in more) + ")")
    if "period_peaks" in s:
        print(f"  (period from the extrema times over {int(s['period_peaks_periods'])} periods: {s['period_peaks']:.4f} s, "
              f"{100 * (s['period_peaks'] / s['T_n'] - 1):+.2f} % against T_n; not gated)")
    print(f"  coupling iterations per step: mean {s['iterations_mean']:.2f}, max {int(s['iterations_max'])} "
          f"({int(s['unconverged_steps'])} unconverged); pressure solves per step: mean {s['solves_mean']:.2f}, "
          f"max {int(s['solves_max'])}; {int(s['steps'])} steps, {s['wall_seconds']:.0f} s wall; grid "
          f"{int(s['ny'])} x {int(s['nz'])}, R/h {s['rh']:g}")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        wn, zeta, z0 = s["omega_n"], s["zeta"], s["z0"]
        wd = wn * np.sqrt(1 - zeta**2)
        tt = np.linspace(0, t[-1], 2000)
        env = z0 * np.exp(-zeta * wn * tt)
        zl = env * (np.cos(wd * tt) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * tt))
        fig, ax = plt.subplots(figsize=(9, 4.2))
        ax.plot(t, z / R, "r-", lw=1.6, label=f"sidelaunch (R/h = {s['rh']:g})")
        ax.plot(tt, zl / R, "k--", lw=1, label=r"linear, Ursell $a^*, b^*$ at $\omega_n$")
        ax.plot(tt, env / R, "k:", lw=0.8, label=r"envelope $\pm z_0 e^{-\zeta\omega_n t}$")
        ax.plot(tt, -env / R, "k:", lw=0.8)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(r"$z_G / R$")
        ax.set_title(f"Free heave decay, half-submerged cylinder: T = {s['period']:.3f} s "
                     f"(linear {s['T_n']:.3f} s), zeta = {zeta:.3f}")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        png = os.path.join(args.out, "free_decay.png")
        fig.savefig(png, dpi=130)
        print(f"plot: {png}")
    except ImportError:
        print("matplotlib not available: no plot")
    print(f"free_decay: {'PASS' if ok else 'FAIL'} (period within {100 * PERIOD_BAR:.0f} %, first {N_RATIOS} peak ratios "
          f"within {100 * RATIO_BAR:.0f} % of linear theory, |volume error| <= {VOL_BAR:g})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
