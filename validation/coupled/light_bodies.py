#!/usr/bin/python3
"""Light bodies in the coupled model: the 2a box section (l_v 1.76, b_v 0.47, h_v 0.228, KG 0.162 m)
released 1 cm above its equilibrium in the 2D canal at body/water densities 0.1, 0.25, 0.5, 0.9,
once with the quasi-simultaneous coupling and once with the relaxed (3.7) iteration beside it.

The light bodies are the hard case for a partitioned coupling: the added mass is then large against
the body's mass, so the plain fixed-point iteration converges slowly or not at all, while the
quasi-simultaneous coupling (the fluid's own added-mass estimate in the body's equation) should not care.

Gate (exit status 0, else 1), quasi-simultaneous runs only: reached t_end without numerical failure,
coupling iterations per step <= 5 on average and <= 10 at most, |volume_error_rel| <= 1e-10.
A launch verdict (exit 3: heel limit, capsize, ...) is physics, not a failure. The relaxed runs are
shown for comparison; their check is printed in parentheses and does not gate.

Usage: validation/coupled/light_bodies.py [--quick] [--build DIR] [--out DIR]
  --quick  ny 80, nz 30, t_end 0.5 s (CI size; full: ny 160, nz 60, t_end 1 s)
  --out    keep the case files and the output there (default: a temporary directory, removed)
"""
import argparse
import datetime
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

from run_info import binary, machine

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

RHO = 999.63                             # fluid.rho default
L, B, H, KG = 1.76, 0.47, 0.228, 0.162   # the 2a box (vessel defaults)
Z_W = -0.006                             # still water level, internal frame (z up from the quay top)
LIFT = 0.01                              # release height above equilibrium
B_C = 1.5                                # canal.b_c: the water surface's width (vertical walls by default)
RISE = B * LIFT / B_C                    # the sinking hull lifts the canal's level: the settled z_G is this much above z_eq
RATIOS = (0.1, 0.25, 0.5, 0.9)
COUPLINGS = {"quasi-simultaneous": ["numerics.coupling=quasi-simultaneous"],
             # the relaxed iteration needs room: 200 iterations, so a slow convergence shows as a count
             "relaxed": ["numerics.coupling=relaxed", "numerics.coupling_max_iter=200"]}
MEAN_MAX, ITER_MAX, VOL_MAX = 5.0, 10, 1e-10
TAIL = 0.3                               # the heave's settled mean is taken over the last 0.3 s

CASE = """[run]
model = "coupled"
t_end = {t_end}
[initial]
start = "free"
G = [0.75, {zg!r}]
[vessel]
m = {m!r}
[grid]
nx = 1
ny = {ny}
nz = {nz}
[output]
interval = 0.5
timeseries_interval = 0.0  # every step: the iteration statistics are per step
"""


def hydrostatics(r):
    """Mass, draft, equilibrium z_G and metacentric height GM of the box at density ratio r."""
    T = r * H
    gm = T / 2 + B**2 / (12 * T) - KG    # KB + BM - KG of a rectangular section
    return r * RHO * L * B * H, T, Z_W - T + KG, gm


def run_one(exe, r, coupling, size, work):
    m, T, z_eq, gm = hydrostatics(r)
    stem = f"box_r{r:g}_{coupling}".replace(".", "p")
    case = os.path.join(work, stem + ".toml")
    with open(case, "w") as f:
        f.write(CASE.format(t_end=size["t_end"], zg=z_eq + LIFT, m=m, ny=size["ny"], nz=size["nz"]))
    cmd = [exe, "run", case, "--out", work]
    for s in COUPLINGS[coupling]:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")   # the machine is shared
    t0 = time.time()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    res = {"r": r, "coupling": coupling, "rc": p.returncode, "wall": time.time() - t0,
           "T": T, "z_eq": z_eq, "gm": gm}
    # "sidelaunch: run failed at step N, t = T s: cause; ..." (app/run_loop.cpp) on a numerical stop
    stop = re.search(r"run (\w+) at step (\d+), t = (\S+) s: (.*?); the output", p.stderr)
    res["stop"] = f"step {stop.group(2)}, t = {float(stop.group(3)):.4f} s: {stop.group(4)}" if stop else ""
    h5 = os.path.join(work, stem + ".h5")
    if not os.path.exists(h5):   # bad input or an error before the output opened
        res.update(state="no output", t=0.0, verdict=(p.stderr.strip().splitlines() or [""])[-1])
        return res
    with h5py.File(h5) as f:
        st = f["status"].attrs
        ts = {k: f["timeseries"][k][()] for k in ("t", "z", "coupling_iterations", "volume_error_rel")}
        res.update(state=st["state"].decode(), t=float(st["t_reached"]),
                   verdict=st["verdict"].decode() if "verdict" in st else "")
    res["reached"] = res["state"] == "completed" and res["t"] >= size["t_end"] - 1e-9
    it, z, t = ts["coupling_iterations"], ts["z"], ts["t"]
    res.update(it_mean=it.mean(), it_max=int(it.max()), vol=np.abs(ts["volume_error_rel"]).max(),
               z_min=z.min(), z_max=z.max(), z_tail=z[t >= t[-1] - TAIL].mean() if res["reached"] else np.nan)
    res["ok"] = (res["reached"] and res["rc"] != 4 and res["it_mean"] <= MEAN_MAX and res["it_max"] <= ITER_MAX
                 and res["vol"] <= VOL_MAX)
    return res


def outcome(x):
    if x.get("reached"):
        return "t_end" + ("" if x["rc"] == 0 else f", {x['verdict']}")
    if x["stop"]:
        return ("did not converge: " if "did not converge" in x["stop"] else "failed: ") + x["stop"]
    return f"{x['state']} at t = {x['t']:.4f} s ({x['verdict']})"


def table(rows):
    head = ("| ρ_b/ρ | T [m] | GM [m] | coupling | exit | outcome | wall [s] | iter mean | iter max | max abs vol err "
            "| z min [m] | z max [m] | z̄ last 0.3 s − z_eq [mm] | z̄ − (z_eq + rise) [mm] | check |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for x in rows:
        chk = "PASS" if x.get("ok") else "FAIL"
        if x["coupling"] != "quasi-simultaneous":
            chk = f"({chk})"
        if "it_mean" in x:
            dz = 1e3 * (x["z_tail"] - x["z_eq"])   # nan (no settled mean) if the run stopped early
            tail = "– | –" if np.isnan(dz) else f"{dz:+.2f} | {dz - 1e3 * RISE:+.2f}"
            num = f"{x['it_mean']:.2f} | {x['it_max']} | {x['vol']:.1e} | {x['z_min']:.4f} | {x['z_max']:.4f} | {tail}"
        else:
            num = " | ".join(["–"] * 7)
        out.append(f"| {x['r']:g} | {x['T']:.4f} | {x['gm']:.3f} | {x['coupling']} | {x['rc']} | {outcome(x)} | "
                   f"{x['wall']:.1f} | {num} | {chk} |")
    return "\n".join(out)




def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="ny 80, nz 30, t_end 0.5 s")
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--out", help="keep cases and output here (default: a temporary directory)")
    args = ap.parse_args()
    size = {"ny": 80, "nz": 30, "t_end": 0.5} if args.quick else {"ny": 160, "nz": 60, "t_end": 1.0}
    exe = os.path.join(args.build, "sidelaunch")
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build sidelaunch first")
    work = args.out or tempfile.mkdtemp(prefix="light_bodies_")
    os.makedirs(work, exist_ok=True)
    # run a private copy (copy2 keeps the build time): a rebuild during the runs cannot mix two builds
    exe = shutil.copy2(exe, os.path.join(work, "sidelaunch"))
    build = binary(exe)
    command = " ".join([os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)] + sys.argv[1:])
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

    rows = []
    for r in RATIOS:   # sequentially: one core each, the machine is shared
        for coupling in COUPLINGS:
            x = run_one(exe, r, coupling, size, work)
            rows.append(x)
            print(f"r = {r:<4g} {coupling:<18s} exit {x['rc']}  {outcome(x)}  ({x['wall']:.1f} s)  "
                  f"{'PASS' if x.get('ok') else 'FAIL'}" + ("" if coupling == "quasi-simultaneous" else " (not gated)"),
                  flush=True)
    os.remove(exe)
    if not args.out:
        shutil.rmtree(work)

    md = table(rows)
    print("\n" + md)
    ok = all(x.get("ok") for x in rows if x["coupling"] == "quasi-simultaneous")
    grid = f"1 x {size['ny']} x {size['nz']} cells, t_end {size['t_end']} s"
    with open(os.path.join(HERE, "light_bodies.md"), "w") as f:
        f.write(f"# Light bodies: the 2a box, coupled model ({grid})\n\n"
                f"- date: {started}\n- command: `{command}`\n- machine: {machine()}, OMP_NUM_THREADS=1\n- binary: {build}\n"
                f"- released {LIFT * 100:g} cm above equilibrium z_eq = z_w − T + KG (z_w = {Z_W} m, KG = {KG} m); "
                f"z = z_G, internal frame; rise = b_v · 1 cm / canal.b_c = {RISE * 1e3:.2f} mm, the level rise "
                f"of the {B_C} m canal as the hull sinks (a run that did not reach t_end: –)\n"
                f"- gate (quasi-simultaneous): reached t_end, no numerical failure, iterations mean <= {MEAN_MAX:g}, "
                f"max <= {ITER_MAX}, max |volume_error_rel| <= {VOL_MAX:g}; relaxed = (3.7) with "
                f"coupling_max_iter = 200, check in parentheses, not gated\n"
                f"- result: {'PASS' if ok else 'FAIL'}\n\n{md}\n")
    print(f"\n{'PASS' if ok else 'FAIL'}: wrote {os.path.join(HERE, 'light_bodies.md')}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
