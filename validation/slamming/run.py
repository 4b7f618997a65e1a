#!/usr/bin/python3
"""Wedge water entry at constant speed (issue #11, must-show 5): run validate_slamming for deadrise
30 and 20 deg on three grids, compare the peak pressure coefficient Cp_max = P_max / (0.5 rho V^2)
with the Zhao & Faltinsen (1993) similarity solution (6.92 at 30 deg, 17.8 at 20 deg; see
/work/shared/validation-data/README.md), plot Cp_max(t), print PASS/FAIL (15 % on the finest grid).

Usage: validation/slamming/run.py [--build DIR] [--grids 0.01,0.005,0.0025] [--betas 30,20]
                                  [--out DIR] [--cend 0.35] [--reuse] [--measure cp_surf] [--small-cell F]
The headline measure is cp_surf, the largest pressure interpolated (pressure_at) at points 0.75 h
off the wedge side; the CSV also holds the max over all / cut / uncut pressure cells, the cut cells
after a per-cell 3-step median in time, and a linear extrapolation of the surface pressure onto the
wall. Statistics over the steps where Wagner's wetted half-width c(t) = pi V t / (2 tan beta)
spans >= 5 cells (up to c_end = 0.35 m, inside the 0.5 m half-width wedge and the uniform core),
raw (mean, std, median) and after a 3-step median in time of the series; the verdict uses the mean
of the 3-step median (the raw mean is dominated by single-step spikes from tiny cut cells).
--small-cell F passes FreeSurfaceOptions::small_cell to the solver (files get a _scF suffix).
"""
import argparse
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
REF = {30.0: 6.92, 20.0: 17.8, 10.0: 77.8, 40.0: 3.26}
MEASURES = ["cp_surf", "cp_wall", "cp_full", "cp_cut", "cp_cut_med", "cp_cells"]
TOL = 0.15


def med3(x):
    y = x.copy()
    if len(x) >= 3:
        y[1:-1] = np.median(np.vstack([x[:-2], x[1:-1], x[2:]]), axis=0)
    return y


def load(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    a = np.array([[float(v) for v in l.strip().split(",")] for l in lines[1:] if l.strip()])
    return {n: a[:, i] for i, n in enumerate(names)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--grids", default="0.01,0.005,0.0025")
    ap.add_argument("--betas", default="30,20")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "validation", "slamming"))
    ap.add_argument("--cend", type=float, default=0.35)
    ap.add_argument("--cmin-cells", type=float, default=5.0)
    ap.add_argument("--measure", default="cp_surf", choices=MEASURES)
    ap.add_argument("--small-cell", type=float, default=0.0,
                    help="FreeSurfaceOptions::small_cell (merge cut cells with F_b below it; 0 = solver default, off)")
    ap.add_argument("--reuse", action="store_true", help="reuse existing CSVs instead of running")
    args = ap.parse_args()
    grids = sorted((float(g) for g in args.grids.split(",")), reverse=True)
    betas = [float(b) for b in args.betas.split(",")]
    os.makedirs(args.out, exist_ok=True)
    exe = os.path.join(args.build, "validation", "slamming", "validate_slamming")
    if not args.reuse and not os.path.exists(exe):
        sys.exit(f"{exe} not found: cmake --build {args.build} --target validate_slamming")
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", "1")
    env.setdefault("OMP_WAIT_POLICY", "passive")
    runs, walls, sizes = {}, {}, {}
    for beta in betas:
        for h in grids:
            tag = f"_sc{args.small_cell:g}" if args.small_cell > 0 else ""
            csv = os.path.join(args.out, f"wedge_b{beta:g}_h{h:g}{tag}.csv")
            log = csv[:-4] + ".log"
            if not (args.reuse and os.path.exists(csv) and os.path.exists(log)):
                r = subprocess.run([exe, "--beta", str(beta), "--h", str(h), "--cend", str(args.cend), "--csv", csv,
                                    "--small-cell", str(args.small_cell)],
                                   check=True, capture_output=True, text=True, env=env)
                open(log, "w").write(r.stdout)
            txt = open(log).read()
            w = txt.split("WALL")[1].split()
            walls[(beta, h)] = float(w[0])
            sizes[(beta, h)] = (int(w[4]), int(w[6]), int(w[2]))  # ny, nz, steps
            runs[(beta, h)] = load(csv)

    ok = True
    rows = []
    tag = f"_sc{args.small_cell:g}" if args.small_cell > 0 else ""
    print(f"Cp_max = P_max/(0.5 rho V^2); small_cell {args.small_cell:g}; window c >= {args.cmin_cells:g} h up to "
          f"c_end {args.cend:g} m; measure {args.measure}; verdict: mean of its 3-step median in time within "
          f"{TOL:.0%} of the reference on the finest grid")
    print(f"{'beta':>4} {'h (m)':>7} {'ny x nz':>9} {'steps':>5} {'wall s':>7} {'c/h end':>7} | raw {'mean':>7} {'std':>7} "
          f"{'median':>6} {'err':>7} | med3 {'mean':>6} {'std':>5} {'err':>6} | {'spikes':>6}")
    for beta in betas:
        ref = REF[beta]
        for h in grids:
            d = runs[(beta, h)]
            win = (d["c_wagner"] >= args.cmin_cells * h)
            ny, nz, steps = sizes[(beta, h)]
            x = d[args.measure]
            xm = med3(x)
            m, s, md, mm, sm = x[win].mean(), x[win].std(), np.median(x[win]), xm[win].mean(), xm[win].std()
            e, em = m / ref - 1.0, mm / ref - 1.0
            spikes = np.mean(x[win] > 1.5 * ref)  # steps with the measure above 1.5 Cp_ref
            verdict = ""
            if h == min(grids):
                passed = abs(em) <= TOL
                ok &= passed
                verdict = "  PASS" if passed else "  FAIL"
            print(f"{beta:4g} {h:7.4f} {ny:4d}x{nz:<4d} {steps:5d} {walls[(beta, h)]:7.1f} {d['c_over_h'][-1]:7.1f} | "
                  f"{m:11.2f} {s:7.2f} {md:6.2f} {e:+7.1%} | {mm:11.2f} {sm:5.2f} {em:+6.1%} | {spikes:6.1%}{verdict}")
            others = " ".join(f"{k} {np.median(d[k][win]):.2f}/{med3(d[k])[win].mean():.2f}" for k in MEASURES if k != args.measure)
            cut = d["cp_cut"][win]
            print(f"{'':>14}median/med3-mean of the others: {others}")
            print(f"{'':>14}cut-cell max > 2 Cp_ref in {np.mean(cut > 2 * ref):.0%} of steps (max {cut.max():.0f}); "
                  f"F_b of that cell when > 3 Cp_ref: median {np.median(d['fb_cut_peak'][win][cut > 3 * ref]) if (cut > 3 * ref).any() else float('nan'):.2g}"
                  f"; merged cells per step {d['merged'][win].mean():.1f}")
            rows.append((beta, h, ny, nz, steps, walls[(beta, h)], m, s, md, e, mm, sm, em,
                         *[np.median(d[k][win]) for k in MEASURES], spikes))
        # second half of the run (c in [c_end/2, c_end]): the same physical window on every grid
        for h in grids:
            d = runs[(beta, h)]
            win = d["c_wagner"] >= 0.5 * args.cend
            x = med3(d[args.measure])[win]
            xw = med3(d["cp_wall"])[win]
            print(f"{'':>4} {h:7.4f} second half c in [{0.5 * args.cend:.3f}, {args.cend:.3f}] m, med3: {args.measure} "
                  f"{x.mean():.2f} ({x.mean() / ref - 1:+.1%}), cp_wall {xw.mean():.2f} ({xw.mean() / ref - 1:+.1%})")
        print(f"{'':>4} reference (Zhao & Faltinsen 1993) beta {beta:g}: Cp_max = {ref}")
    with open(os.path.join(args.out, f"summary{tag}.csv"), "w") as f:
        f.write(f"# window c >= {args.cmin_cells:g} h; headline {args.measure}; reference {REF}\n")
        f.write("beta,h,ny,nz,steps,wall_s,mean,std,median,err,med3_mean,med3_std,med3_err,"
                + ",".join(f"{k}_median" for k in MEASURES) + ",frac_above_1.5ref\n")
        for r in rows:
            f.write(",".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in r) + "\n")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(3, len(betas), figsize=(6 * len(betas), 12), squeeze=False)
        for col, beta in enumerate(betas):
            ref = REF[beta]
            ax = axs[0, col]
            for h in grids:
                d = runs[(beta, h)]
                ln, = ax.plot(d["c_wagner"], d[args.measure], lw=0.8, label=f"{args.measure} h = {h:g} m")
                ax.plot(d["c_wagner"], d["cp_wall"], lw=0.6, ls=":", color=ln.get_color())
                ax.axvline(args.cmin_cells * h, color=ln.get_color(), lw=0.5, ls="--")
            ax.axhline(ref, color="k", lw=1.2, label=f"Zhao & Faltinsen {ref}")
            ax.axhspan(ref * (1 - TOL), ref * (1 + TOL), color="k", alpha=0.08)
            ax.set_ylim(0, 1.6 * ref)
            ax.set_title(f"deadrise {beta:g}°, small_cell {args.small_cell:g}: {args.measure} raw (solid), cp_wall (dotted)",
                         fontsize=9)
            ax.set_xlabel("Wagner wetted half-width c(t) (m)")
            ax.set_ylabel(r"$C_{p,\max}$")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
            ax = axs[1, col]
            d = runs[(beta, min(grids))]
            ax.semilogy(d["c_wagner"], d["cp_cut"], lw=0.5, color="0.6", label="max over cut cells, raw")
            ax.semilogy(d["c_wagner"], med3(d["cp_cut"]), lw=0.7, color="C1", label="same, 3-step median of the series")
            ax.semilogy(d["c_wagner"], d["cp_cut_med"], lw=0.7, color="C2", label="per-cell 3-step median, then max")
            ax.semilogy(d["c_wagner"], d["cp_full"], lw=0.7, color="C0", label="max over uncut cells")
            ax.axhline(ref, color="k", lw=1.2)
            ax.set_ylim(1, None)
            ax.set_title(f"deadrise {beta:g}°, h = {min(grids):g} m: cell-maximum spikes")
            ax.set_xlabel("Wagner wetted half-width c(t) (m)")
            ax.set_ylabel(r"$C_{p,\max}$")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3, which="both")
            ax = axs[2, col]
            for h in grids:
                d = runs[(beta, h)]
                ax.plot(d["c_over_h"], med3(d[args.measure]), lw=0.8, label=f"h = {h:g} m")
            ax.axhline(ref, color="k", lw=1.2)
            ax.axhspan(ref * (1 - TOL), ref * (1 + TOL), color="k", alpha=0.08)
            ax.set_xscale("log")
            ax.set_ylim(0, 1.6 * ref)
            ax.set_title(f"deadrise {beta:g}°: {args.measure} (3-step median) against c/h")
            ax.set_xlabel("c(t) / h (cells across the wetted half-width)")
            ax.set_ylabel(r"$C_{p,\max}$")
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3, which="both")
        fig.tight_layout()
        png = os.path.join(args.out, f"slamming{tag}.png")
        fig.savefig(png, dpi=120)
        print(f"plot: {png}")
    except ImportError:
        print("matplotlib not available: no plot")
    print("slamming:", "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
