#!/usr/bin/python3
"""Forced heave of a half-submerged circular cylinder (issue #11, must-show 4): run validation_heave
(validation/heave/heave.cpp) at omega* = omega sqrt(R/g) = 0.5, 0.8, 1.1, compare the added mass
a* = m_a/(rho pi R^2/2) and the damping b* = b/(rho pi R^2/2) sqrt(R/g) with Ursell (1949), plot them
with Vugts' (1968) measurements, print PASS/FAIL (|relative error| <= 10 % for both at every omega*).

Usage: validation/heave/run.py [--build DIR] [--out DIR] [--omega 0.5,0.8,1.1] [--extra "--rh 10 ..."]
The compared value is the radiation force (measured vertical force minus the exact hydrostatic
force of the polygon at its pose), fitted over the last whole periods ("hs" columns).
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
DATA = "/work/shared/validation-data"
BAR = 0.10


def load_ref(name):
    rows = [l.strip().split(",") for l in open(os.path.join(DATA, name)) if l[:1].isalpha() and not l.startswith("source")]
    out = {}
    for src, w, v in rows:
        out.setdefault(src, []).append((float(w), float(v)))
    return {k: np.array(sorted(v)) for k, v in out.items()}


def load_run(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    head = lines[0].strip().split(",")
    vals = np.array([[float(x) for x in l.strip().split(",")] for l in lines[1:]])
    return {h: vals[:, i] for i, h in enumerate(head)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "validation", "heave"))
    ap.add_argument("--omega", default="0.5,0.8,1.1")
    ap.add_argument("--extra", default="", help="more options for validation_heave, e.g. '--rh 10 --spp 300'")
    ap.add_argument("--no-run", action="store_true", help="only compare and plot the existing heave.csv")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.build, "validation", "heave", "validation_heave")
    csv = os.path.join(args.out, "heave.csv")
    if not args.no_run:
        if not os.path.exists(exe):
            sys.exit(f"{exe} not found: build the target validation_heave first")
        env = dict(os.environ)
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("OMP_WAIT_POLICY", "passive")
        cmd = [exe, "--omega", args.omega, "--out", args.out] + shlex.split(args.extra)
        print("$ " + " ".join(cmd), flush=True)
        t0 = time.time()
        subprocess.run(cmd, check=True, env=env)
        print(f"driver wall time {time.time() - t0:.0f} s")
    r = load_run(csv)
    am, bm = load_ref("half_cylinder_heave_added_mass.csv"), load_ref("half_cylinder_heave_damping.csv")
    ua = np.interp(r["omega_star"], am["ursell"][:, 0], am["ursell"][:, 1])
    ub = np.interp(r["omega_star"], bm["ursell"][:, 0], bm["ursell"][:, 1])
    ea, eb = r["a_hs"] / ua - 1.0, r["b_hs"] / ub - 1.0
    ok = True
    print(f"{'w*':>5} {'a*':>7} {'Ursell':>7} {'err':>7}   {'b*':>7} {'Ursell':>7} {'err':>7}   {'grid':>9} {'wall s':>7}  verdict")
    for i, w in enumerate(r["omega_star"]):
        passed = abs(ea[i]) <= BAR and abs(eb[i]) <= BAR
        ok &= passed
        print(f"{w:5.2f} {r['a_hs'][i]:7.4f} {ua[i]:7.4f} {100 * ea[i]:+6.1f}%   {r['b_hs'][i]:7.4f} {ub[i]:7.4f} {100 * eb[i]:+6.1f}%"
              f"   {int(r['ny'][i]):4d}x{int(r['nz'][i]):<4d} {r['seconds'][i]:7.0f}  {'PASS' if passed else 'FAIL'}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
        for ax, ref, key, lab in ((axs[0], am, "a_hs", r"$a_{33}/(\rho\pi R^2/2)$"),
                                  (axs[1], bm, "b_hs", r"$b_{33}/(\rho\pi R^2/2)\,\sqrt{R/g}$")):
            ax.plot(ref["ursell"][:, 0], ref["ursell"][:, 1], "k-", label="Ursell (1949)")
            if "vugts" in ref:
                ax.plot(ref["vugts"][:, 0], ref["vugts"][:, 1], "o", mfc="none", color="0.4", label="Vugts (1968)")
            ax.plot(r["omega_star"], r[key], "rs", ms=7, label="sidelaunch")
            ax.set_xlabel(r"$\omega\sqrt{R/g}$")
            ax.set_ylabel(lab)
            ax.set_xlim(0, 1.7)
            ax.grid(alpha=0.3)
        axs[0].set_ylim(0, 2.0)
        axs[1].set_ylim(0, 0.8)
        axs[0].legend()
        fig.suptitle("Forced heave of a half-submerged circular cylinder, deep water")
        fig.tight_layout()
        png = os.path.join(args.out, "heave.png")
        fig.savefig(png, dpi=130)
        print(f"plot: {png}")
    except ImportError:
        print("matplotlib not available: no plot")
    print(f"heave: {'PASS' if ok else 'FAIL'} (|error| <= {100 * BAR:.0f} % for a* and b* at every omega*)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
