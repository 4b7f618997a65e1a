#!/usr/bin/python3
"""Draft test (thesis 4.1): a box released at rest with G at the still-water level in a closed tank
settles at the Archimedes draft; the mean z_G over the last 2 s is compared with the exact equilibrium.

The tank is closed, so the water volume V_w is fixed: at rest the hull displaces V = m/rho (draft
T = m/(rho l_v b_v), upright box), and the water plus the displaced volume fill the tank's (vertical-
walled) cross-section A up to the level h above the bottom:
    h = (V_w + V_flow) / A,   z_eq = -h_lc + h - T + KG        (internal frame, z up from the quay top)
with V_w the water volume at t = 0 from the time series (column water_volume), V_flow the displaced
volume the flow sees (3D: l_v b_v T = m/rho; 2D: b_v T per metre of slab, times the slab length) and
A = slab length x b_c (2D) or l_c x b_c (3D). Written as a level change: h - h_w = b_v l_v (T - KG) / A,
the change of the displaced volume spread over the WHOLE tank area (not tank minus waterplane: the
hull's draft is measured from the moving surface), i.e. about -24.5 mm in 2D, -5.1 mm in 3D (thesis:
"about 0.024 m", "about 0.005 m").

The thesis measures z_G from the initial water level, up (G "at zero water level" at t = 0; settled
0.080 m in 2D, 0.099 m in 3D): z_thesis = z - (h_w - h_lc).

Gate (exit 0, else 1): every run reaches t_end; |mean z_G - z_eq| <= 1 mm on the base grids and
<= 0.5 mm on the grids twice finer, both for the mean of the last 2 s and for the mean from
t = 1 s on; max |volume_error_rel| <= 1e-10. The closed tank hardly damps
the heave (the walls reflect its waves): at 6 s z_G still swings by centimetres, so the last-2 s mean
depends on where the window cuts it; the table also gives the swing and the mean over t >= 1 s.

Usage: validation/coupled/draft_test.py [--3d] [--3d-fine] [--t-end S] [--t-end-3d S] [--jobs N]
                                        [--fine-threads N] [--build DIR] [--out DIR [--reuse]]
  --3d         also run config/presets/draft-3d.toml (base grid; several minutes)
  --3d-fine    also run it on the grid twice finer (60 x 180 x 74 cells; about half an hour to 16 s
               on two cores), gate 0.5 mm
  --fine-threads  OpenMP threads of the 3D fine run (default 1; the other runs take one each)
  --t-end      run.t_end of every run (default: the presets' 6 s); the heave decays slowly
               (2D swing over 2 s: 55 mm at 6 s, 28 mm at 16 s, 10 mm at 40 s): its dominant
               period is 1.5 s (the hull's heave with the tank's sloshing), so a 2-s window's
               mean is off by up to about a tenth of the swing (2D at 16 s: +2.8 mm; over the
               last 3 s, two periods: -0.03 mm). The gate is met once the swing has decayed:
               validation/coupled/draft_test.md runs 2D to 60 s (3D passes at 16 s)
  --t-end-3d   shorter 3D run (the mean is then over its last 2 s, and it may not be at rest)
  --jobs       runs at a time (default 1)
  --out        keep the output there (default: a temporary directory, removed)
  --reuse      with --out: take the runs found there (their run.json) instead of running them again
"""
import argparse
import concurrent.futures
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

import h5py
import numpy as np

from run_info import binary, machine

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PRESETS = os.path.join(ROOT, "config", "presets")
TAIL = 2.0        # s: the settled mean is over the last 2 s
SKIP = 1.0        # s: a longer mean, from the first rise on (the heave hardly decays in 6 s: see the .md)
SPREAD = 4.0      # s: the last-2-s mean of the windows ending in the last SPREAD s (its range is a column)
VOL_MAX = 1e-10   # max |volume_error_rel|
RHO_DEFAULT, THESIS = 999.63, {"2d": 0.080, "3d": 0.099}   # thesis 4.1, z_G above the initial water level


def exact(case, v_w):
    """Exact closed-tank equilibrium z_G (internal frame) from the case and the water volume v_w."""
    ve, cn, gr = case["vessel"], case["canal"], case.get("grid", {})
    rho = case.get("fluid", {}).get("rho", RHO_DEFAULT)
    T = ve["m"] / (rho * ve["l_v"] * ve["b_v"])
    if gr.get("nx", 1) == 1:   # 2D: the slab grid.x_lo..x_hi (default -0.5..0.5) of the hull's section
        slab = gr.get("x_hi", 0.5) - gr.get("x_lo", -0.5)
        area, v_hull = slab * cn["b_c"], slab * ve["b_v"] * T
    else:                      # 3D: the tank's ends are the domain's (default x = -l_c/2 .. l_c/2)
        area, v_hull = (gr.get("x_hi", cn["l_c"] / 2) - gr.get("x_lo", -cn["l_c"] / 2)) * cn["b_c"], ve["m"] / rho
    h = (v_w + v_hull) / area
    return -cn["h_lc"] + h - T + ve["KG"], T, h - cn["h_w"]


def run_one(exe, name, preset, sets, gate_mm, work, threads=1, reuse=False, build=""):
    with open(preset, "rb") as f:
        case = tomllib.load(f)
    for s in sets:   # the grid overrides, into the case read here too
        k, v = s.split("=")
        sec, key = k.split(".")
        case[sec][key] = type(case[sec][key])(v)
    out = os.path.join(work, name)
    cmd = [exe, "run", preset, "--out", out] + [a for s in sets for a in ("--set", s)]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")   # the machine is shared
    meta = os.path.join(out, "run.json")
    if reuse and os.path.exists(meta):   # --reuse: the run made before with the same command
        with open(meta) as f:
            done = json.load(f)
        rc, wall, stderr, build = done["rc"], done["wall"], done["stderr"], done.get("binary", "?")
    else:
        t0 = time.time()
        p = subprocess.run(cmd, env=env, capture_output=True, text=True)
        rc, wall, stderr = p.returncode, time.time() - t0, p.stderr
        with open(meta, "w") as f:
            json.dump({"rc": rc, "wall": wall, "stderr": stderr, "cmd": cmd, "binary": build}, f)
    g = case["grid"]
    res = {"name": name, "grid": f"{g['nx']} x {g['ny']} x {g['nz']}", "rc": rc, "wall": wall,
           "gate": gate_mm, "t_end": case["run"]["t_end"], "ok": False, "threads": threads, "binary": build,
           "cmd": " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd[1:3] + cmd[5:])}
    # "sidelaunch: run failed at step N, t = T s: cause; the output ..." (app/run_loop.cpp) on a numerical stop
    stop = re.search(r"run \w+ at step (\d+), t = (\S+) s: (.*?); the output", stderr)
    h5 = os.path.join(out, os.path.splitext(os.path.basename(preset))[0] + ".h5")
    if not os.path.exists(h5):
        res["state"] = "no output: " + ((stderr.strip().splitlines() or [""])[-1])
        return res
    with h5py.File(h5) as f:
        st = f["status"].attrs
        ts = {k: f["timeseries"][k][()] for k in ("t", "z", "coupling_iterations", "volume_error_rel", "water_volume",
                                                   "phi_G_thesis")}
        res.update(state=st["state"].decode(), t=float(st["t_reached"]))
    if stop:
        res["state"] += f" at t = {float(stop.group(2)):.3f} s (step {stop.group(1)}): {stop.group(3)}"
    t, z = ts["t"], ts["z"]
    res["z_eq"], res["T"], res["rise"] = exact(case, ts["water_volume"][0])
    res["z_w"] = case["canal"]["h_w"] - case["canal"]["h_lc"]
    tail = t >= t[-1] - TAIL
    res["z_mean"] = np.trapz(z[tail], t[tail]) / (t[tail][-1] - t[tail][0])   # time-weighted: dt varies
    res["z_swing"] = z[tail].max() - z[tail].min()
    # how much the last-2-s mean depends on where the window ends: the 2-s means of the windows
    # ending every 0.25 s over the last SPREAD s (the tank's sloshing is slower than the heave)
    ends = [te for te in np.arange(t[-1] - SPREAD, t[-1] + 1e-9, 0.25) if te - TAIL >= t[0]]
    means = [np.trapz(z[w], t[w]) / (t[w][-1] - t[w][0]) for te in ends for w in [(t >= te - TAIL) & (t <= te)]]
    res["spread_mm"] = (1e3 * (min(means) - res["z_eq"]), 1e3 * (max(means) - res["z_eq"])) if means else (np.nan, np.nan)
    late = t >= SKIP
    res["dz_long_mm"] = 1e3 * (np.trapz(z[late], t[late]) / (t[late][-1] - t[late][0]) - res["z_eq"]) if late.sum() > 1 else np.nan
    res["heel"] = np.abs(ts["phi_G_thesis"]).max()
    res["dz_mm"] = 1e3 * (res["z_mean"] - res["z_eq"])
    res.update(vol=np.abs(ts["volume_error_rel"]).max(), it_mean=ts["coupling_iterations"].mean(),
               it_max=int(ts["coupling_iterations"].max()), steps=len(t))
    reached = res["state"] == "completed" and res["t"] >= res["t_end"] - 1e-9
    if not reached:   # no settled mean of a run that stopped early (its tail is the blow-up)
        res.update(z_mean=np.nan, dz_mm=np.nan, z_swing=np.nan, dz_long_mm=np.nan, spread_mm=(np.nan, np.nan))
    # the last-2-s mean, which the thesis quotes, and the mean from the first rise on: the tank's
    # slow sloshing (5.6 s in 3D) moves the 2-s mean by millimetres with the window's end (the
    # spread column), the long mean is the one a window cannot flatter
    res["ok"] = reached and abs(res["dz_mm"]) <= gate_mm and abs(res["dz_long_mm"]) <= gate_mm and res["vol"] <= VOL_MAX
    return res


def fmt(v, spec):
    return "–" if np.isnan(v) else format(v, spec)


def table(rows):
    head = ("| run | grid | t_end [s] | state | wall [s] | steps | z_eq exact [m] | z̄_G last 2 s [m] | z̄_G − z_eq [mm] "
            "| gate [mm] | z_G swing last 2 s [mm] | 2-s means, windows ending in the last 4 s [mm] | z̄_G − z_eq, t ≥ 1 s [mm] | z̄_G thesis frame [m] | max abs heel [rad] | max abs vol err "
            "| iter mean | iter max | check |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for x in rows:
        if "z_mean" not in x:
            out.append(f"| {x['name']} | {x['grid']} | {x['t_end']:g} | {x['state']} | {x['wall']:.0f} |" + " – |" * 13 + " FAIL |")
            continue
        out.append(f"| {x['name']} | {x['grid']} | {x['t_end']:g} | {x['state']} | {x['wall']:.0f} | {x['steps']} | "
                   f"{x['z_eq']:.5f} | {fmt(x['z_mean'], '.5f')} | {fmt(x['dz_mm'], '+.2f')} | {x['gate']:g} | "
                   f"{fmt(1e3 * x['z_swing'], '.1f')} | {fmt(x['spread_mm'][0], '+.2f')} .. {fmt(x['spread_mm'][1], '+.2f')} | "
                   f"{fmt(x['dz_long_mm'], '+.2f')} | "
                   f"{fmt(x['z_mean'] - x['z_w'], '.4f')} (thesis {THESIS[x['name'][:2]]:.3f}) | {x['heel']:.1e} | {x['vol']:.1e} | "
                   f"{x['it_mean']:.2f} | {x['it_max']} | {'PASS' if x['ok'] else 'FAIL'} |")
    return "\n".join(out)




def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--3d", dest="three_d", action="store_true", help="also run the 3D preset")
    ap.add_argument("--3d-fine", dest="three_d_fine", action="store_true", help="also run the 3D preset twice finer")
    ap.add_argument("--fine-threads", type=int, default=1, help="OpenMP threads of the 3D fine run (default 1)")
    ap.add_argument("--t-end", type=float, help="run.t_end of every run (default: the presets')")
    ap.add_argument("--t-end-3d", type=float, help="run.t_end of the 3D run (default: --t-end or the preset's)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1: the machine is shared)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--out", help="keep the output here (default: a temporary directory)")
    ap.add_argument("--reuse", action="store_true", help="with --out: read the runs already there instead of running them")
    args = ap.parse_args()
    exe = os.path.join(args.build, "sidelaunch")
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build sidelaunch first")
    work = args.out or tempfile.mkdtemp(prefix="draft_test_")
    os.makedirs(work, exist_ok=True)
    exe = shutil.copy2(exe, os.path.join(work, "sidelaunch"))   # a rebuild during the runs cannot mix builds
    build = binary(exe)
    command = " ".join([os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)] + sys.argv[1:])
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")

    p2, p3 = os.path.join(PRESETS, "draft-2d.toml"), os.path.join(PRESETS, "draft-3d.toml")
    with open(p2, "rb") as f:
        g = tomllib.load(f)["grid"]
    t_all = [f"run.t_end={args.t_end:g}"] if args.t_end else []
    runs = [("2d base", p2, t_all, 1.0),
            ("2d fine", p2, t_all + [f"grid.ny={2 * g['ny']}", f"grid.nz={2 * g['nz']}"], 0.5)]
    with open(p3, "rb") as f:
        g3 = tomllib.load(f)["grid"]
    t_3d = [f"run.t_end={args.t_end_3d:g}"] if args.t_end_3d else t_all
    if args.three_d_fine:   # first: the longest run
        runs.insert(0, ("3d fine", p3, t_3d + [f"grid.{a}={2 * g3[a]}" for a in ("nx", "ny", "nz")], 0.5))
    if args.three_d:
        runs.append(("3d base", p3, t_3d, 1.0))
    def one(r):   # one core each (OMP_NUM_THREADS=1) but the 3D fine run; --jobs of them at a time
        name, preset, sets, gate = r
        x = run_one(exe, name.replace(" ", "_"), preset, sets, gate, work,
                    args.fine_threads if name == "3d fine" else 1, args.reuse and bool(args.out), build)
        x["name"] = name
        print(f"{name}: {x['state']}  {x.get('dz_mm', float('nan')):+.3f} mm  ({x['wall']:.0f} s)  "
              f"{'PASS' if x['ok'] else 'FAIL'}", flush=True)
        return x
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        rows = list(pool.map(one, runs))
    os.remove(exe)
    if not args.out:
        shutil.rmtree(work)

    ok = all(x["ok"] for x in rows)
    md = table(rows)
    print("\n" + md)
    cmds = "\n".join(f"  - {x['name']}: `OMP_NUM_THREADS={x['threads']} sidelaunch {x['cmd']}`" for x in rows)
    with open(os.path.join(HERE, "draft_test.md"), "w") as f:
        f.write(f"# Draft test (thesis 4.1), coupled model, closed tank\n\n"
                f"- date: {started}\n- command: `{command}`\n- machine: {machine(load=True)}\n- binary: {'; '.join(sorted({x['binary'] for x in rows}))}\n"
                f"- runs:\n{cmds}\n"
                f"- z_eq: exact closed-tank equilibrium from the water volume at t = 0 (see the script's docstring); "
                f"z = z_G in the internal frame (z up from the quay top); the thesis frame: z − (h_w − h_lc), "
                f"up from the initial water level; z̄_G: time-weighted mean over the last {TAIL:g} s\n"
                f"- z̄_G − z_eq, t ≥ {SKIP:g} s: the mean from the first rise on, less sensitive to where the window cuts "
                f"the heave, which decays slowly in the closed tank (swing column)\n"
                f"- gate: t_end reached, |z̄_G − z_eq| <= gate for the last-{TAIL:g}-s mean and for the mean over t ≥ {SKIP:g} s, "
                f"max |volume_error_rel| <= {VOL_MAX:g}\n"
                f"- 2-s means, windows ending in the last {SPREAD:g} s: the range of the last-{TAIL:g}-s mean over window ends "
                f"every 0.25 s, i.e. how much of the 2-s figure is where the window happens to end\n"
                f"- result: {'PASS' if ok else 'FAIL'}\n\n{md}\n")
    print(f"\n{'PASS' if ok else 'FAIL'}: wrote {os.path.join(HERE, 'draft_test.md')}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
