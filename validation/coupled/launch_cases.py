#!/usr/bin/python3
"""Cases 2a and 8a coupled (issue 12, must-show 4): the launch computed from the free-surface flow,
with the hydrostatic model (the quick estimate) beside it.

For each case: `sidelaunch run CASE --set run.model=coupled` and the same case with the default
hydrostatic model, to t = 3 s (or the terminal event). Prints a table of events (water entry,
contact lost — the thesis: t ~ 0.51 s —, heel extrema and their times, maximum y_G, least keel
clearance over the canal bottom, least quay-side chine distance from the quay edge), the water
volume error, the rise of the mean water level in the canal, the coupling iterations, and writes
PNG plots of y_G, z_G, phi_G and the quay-side chine against t (the thesis' Appendix C) with the
hydrostatic model overlaid. Pass: every coupled run reaches its end without numerical failure
(exit 0 or 3, a launch verdict) and keeps the water volume to 1e-10.

Usage: validation/coupled/launch_cases.py [--build DIR] [--out DIR] [--grid 2d|3d] [--t-end T]
"""
import argparse
import os
import subprocess
import sys
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRIDS = {"2d": (1, 160, 60), "3d": (40, 100, 40)}
FIGURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures")


def run(exe, case, model, out, grid, t_end):
    nx, ny, nz = grid
    cmd = [exe, "run", case, "--out", out, "--set", f"run.model={model}", "--set", f"run.t_end={t_end}",
           "--set", f"grid.nx={nx}", "--set", f"grid.ny={ny}", "--set", f"grid.nz={nz}"]
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    return p.returncode, time.time() - t0, p.stdout + p.stderr


def series(h5):
    with h5py.File(h5, "r") as f:
        ts = f["timeseries"]
        d = {k: ts[k][:] for k in ts.keys()}
        ev = []
        if "events" in f:
            e = f["events"]
            kinds = [k.decode() if isinstance(k, bytes) else str(k) for k in e["kind"][:]]
            ev = list(zip(e["t"][:], kinds, e["value"][:]))
    return d, ev


def events_summary(d, ev, z_bottom):
    out = {}
    first = lambda kind: next((t for t, k, _ in ev if k == kind), float("nan"))
    out["water entry [s]"] = first("water_entry")
    # the last loss: the sleigh may come back onto the edge (contact_regained) and tilt on
    last = lambda kind: next((t for t, k, _ in reversed(ev) if k == kind), float("nan"))
    out["contact lost [s]"] = last("contact_lost")
    out["contact regained (times)"] = sum(1 for _, k, _ in ev if k == "contact_regained")
    ext = [(t, v) for t, k, v in ev if k == "heel_extremum"]
    mx = max(ext, key=lambda e: e[1]) if ext else (float("nan"), float("nan"))
    mn = min(ext, key=lambda e: e[1]) if ext else (float("nan"), float("nan"))
    out["heel max [rad] (t)"] = f"{mx[1]:.4f} ({mx[0]:.3f})"
    out["heel min [rad] (t)"] = f"{mn[1]:.4f} ({mn[0]:.3f})"
    out["max y_G [m]"] = float(np.max(d["y_G_thesis"]))
    # once free (phase 3): the keel's clearance over the canal bottom (the deeper chine, thesis
    # frame: depth below the quay edge) and the quay-side chine's distance from the quay edge
    free = d["phase"] == 3
    if free.any():
        keel = np.maximum(d["left_chine_z"], d["right_chine_z"])[free]
        out["least keel clearance, free [m]"] = float(z_bottom - np.max(keel))
        out["least chine-quay distance, free [m]"] = float(np.min(d["left_chine_y"][free]))
    risks = [k for _, k, _ in ev if k in ("quay_contact", "far_contact", "bottom_contact", "capsize", "heel_limit")]
    out["risk events"] = ", ".join(risks) if risks else "none"
    return out


def level_rise(h5):
    """Mean rise of the water level near the far wall (the last 0.3 m of the canal, clear of the
    hull) over the field outputs from t = 1 s, from the water height Σ_k F_s h_k of each column."""
    with h5py.File(h5, "r") as f:
        y, z = f["grid"]["y_centre"][:], f["grid"]["z"][:]
        hz = np.diff(z)
        cols = (y > y.max() - 0.3) & (y < y.max() - 0.02)
        levels, times = [], []
        for k in sorted(f["fields"].keys()):
            fs = f["fields"][k]
            Fs = fs["F_s"][:]  # (nz, ny, nx)
            depth = np.einsum("kjx,k->jx", Fs, hz)[cols].mean()
            levels.append(depth)
            times.append(float(fs.attrs["time"]))
    levels, times = np.array(levels), np.array(times)
    late = times >= 1.0
    return float(levels[late].mean() - levels[0]) if late.any() else float("nan")


def plot(case, coupled, hydro, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    for a, (col, label) in zip(ax.flat, [("y_G_thesis", "y_G [m]"), ("z_G_thesis", "z_G [m] (down)"),
                                         ("phi_G_thesis", "phi_G [rad]"), ("left_chine_y", "quay-side chine y [m]")]):
        a.plot(coupled["t"], coupled[col], label="coupled")
        a.plot(hydro["t"], hydro[col], "--", label="hydrostatic")
        a.set_xlabel("t [s]")
        a.set_ylabel(label)
        a.grid(True, alpha=0.3)
    ax[0, 0].legend()
    fig.suptitle(f"case {case}: coupled vs hydrostatic")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--out", default=os.path.join(ROOT, "validation", "coupled", "out"))
    ap.add_argument("--grid", choices=GRIDS, default="2d")
    ap.add_argument("--t-end", type=float, default=3.0)
    ap.add_argument("--cases", default="2a,8a")
    args = ap.parse_args()
    exe = os.path.join(args.build, "sidelaunch")
    os.makedirs(args.out, exist_ok=True)
    grid = GRIDS[args.grid]
    ok = True
    rows = {}
    for case in args.cases.split(","):
        res = {}
        for model in ("coupled", "hydrostatic"):
            out = os.path.join(args.out, f"{case}_{args.grid}_{model}")
            code, wall, log = run(exe, case, model, out, grid, args.t_end)
            if code not in (0, 3):
                print(f"{case} {model}: exit {code}\n{log[-2000:]}")
                ok = ok and model != "coupled"
                continue
            d, ev = series(os.path.join(out, f"{case}.h5"))
            res[model] = (d, ev, wall)
        if "coupled" not in res or "hydrostatic" not in res:
            continue
        # canal bottom below the quay edge (thesis frame, z down): h_lc
        z_bottom = 0.246
        for model in ("coupled", "hydrostatic"):
            d, ev, wall = res[model]
            s = events_summary(d, ev, z_bottom)
            s["reached t [s]"] = float(d["t"][-1])
            s["wall [s]"] = wall
            if model == "coupled":
                s["coupling iterations mean / max"] = (f"{np.mean(d['coupling_iterations'][1:]):.2f} / "
                                                       f"{int(np.max(d['coupling_iterations']))}")
                vol = float(np.max(np.abs(d["volume_error_rel"])))
                s["max |volume error|"] = vol
                ok = ok and vol <= 1e-10
            rows[(case, model)] = s
        plot(case, res["coupled"][0], res["hydrostatic"][0], os.path.join(FIGURES, f"{case}_{args.grid}.png"))
        rows[(case, "coupled")]["water-level rise, far side, t >= 1 s [m]"] = level_rise(
            os.path.join(args.out, f"{case}_{args.grid}_coupled", f"{case}.h5"))
    keys = []
    for s in rows.values():
        keys += [k for k in s if k not in keys]
    cols = list(rows.keys())
    fmt = lambda v: f"{v:.4g}" if isinstance(v, float) else str(v)
    lines = ["| quantity | " + " | ".join(f"{c} {m}" for c, m in cols) + " |",
             "|---|" + "---|" * len(cols)]
    for k in keys:
        lines.append(f"| {k} | " + " | ".join(fmt(rows[c].get(k, "")) for c in cols) + " |")
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(ROOT, "validation", "coupled", f"launch_cases_{args.grid}.md"), "w") as f:
        f.write(f"# Cases {args.cases}, coupled vs hydrostatic ({args.grid}, grid {grid})\n\n"
                f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n"
                f"- command: `validation/coupled/launch_cases.py --grid {args.grid} --t-end {args.t_end}`\n"
                f"- machine: {os.cpu_count()} cores, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'all')}\n"
                f"- plots: validation/coupled/figures/<case>_{args.grid}.png\n\n{table}\n")
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
