#!/usr/bin/python3
"""The thesis' sensitivity results (sections 4.5-4.6, Figures C.9 and C.12-C.15), coupled model.

Every variant is case 2a (initial angle: case 8a) with one parameter changed, run with
`--set run.model=coupled` on the presets' 2D grid (1 x 160 x 60) to t_end = 3 s, and compared with
the unchanged case run the same way. Each thesis claim is a validation case with PASS/FAIL; the
default hydrostatic model (the quick estimate) is run too and its numbers are put beside, for
information only (its verdicts do not count). A coupled run ending in numerical failure (exit 4)
fails every claim that uses it. Exit status 0 only if every claim passes.

Usage: validation/coupled/sensitivity.py [--build DIR | --exe PATH] [--out DIR] [--jobs N]
                                         [--t-end T] [--reuse]
Writes validation/coupled/sensitivity.md and plots of phi_G(t) in validation/coupled/figures/.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
B_V, I_X = 0.47, 0.17  # beam and radius of gyration of cases 2a/8a (Appendix A)
M_VESSEL = 47.8        # kg, mass of the 2a/8a hull (Appendix A)
TOL_STEADY = 0.05      # rad: tolerance on "about 0.15 / 0.25 rad" (section 4.5)
Z_WATER = 0.246 - 0.24  # m: depth of the still water below the quay edge in 2a/8a (h_lc - h_w)
MODELS = ("coupled", "hydrostatic")

# name -> (preset, --set overrides). G moved toward the quay: vessel.JG < 0 ("+ toward the water");
# initial.Y0 (the y of G) is moved with it so the hull starts where it does in 2a — the thesis'
# y_G curves are shifted by the 5 % / 10 % (section 4.5: "taking into account the 5% or 10% change
# in the horizontal position y_G, the coordinates stay the same").
RUNS = {
    "2a": ("2a", {}),
    "JG5": ("2a", {"vessel.JG": -0.05 * B_V, "initial.Y0": -0.05 * B_V}),
    "JG10": ("2a", {"vessel.JG": -0.10 * B_V, "initial.Y0": -0.10 * B_V}),
    "wind16": ("2a", {"wind.speed": 16.0, "wind.c_D": 1.0}),  # wind.gamma_a default -pi/2: headwind
    "wind26": ("2a", {"wind.speed": 26.0, "wind.c_D": 1.0}),
    "mu0.07": ("2a", {"sleigh.mu_M": 0.07}),  # mu_M = 0 is 2a itself (preset mu_M = 0.0)
    "mu0.14": ("2a", {"sleigh.mu_M": 0.14}),
    "ix75": ("2a", {"vessel.i_x": 0.75 * I_X}),
    "ix150": ("2a", {"vessel.i_x": 1.50 * I_X}),
    "8a": ("8a", {}),
    "beta0.07": ("8a", {"initial.beta": 0.07}),
    "beta0.14": ("8a", {"initial.beta": 0.14}),
}
RISKS = ("quay_contact", "far_contact", "bottom_contact", "capsize", "heel_limit")


def run(exe, name, model, outdir, t_end, reuse):
    """One sidelaunch run; returns {rc, msg, wall, h5, cmd}, also kept in DIR/run.json (for --reuse)."""
    case, sets = RUNS[name]
    d = os.path.join(outdir, f"{name}_{model}")
    meta = os.path.join(d, "run.json")
    if reuse and os.path.exists(meta):
        with open(meta) as f:
            return json.load(f)
    cmd = [exe, "run", case, "--out", d, "--set", f"run.t_end={t_end}"]
    if model != "hydrostatic":
        cmd += ["--set", f"run.model={model}"]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v:.6g}"]
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    lines = [ln.strip() for ln in (p.stdout + p.stderr).splitlines() if ln.strip()]
    # the verdict line ("launch ok/FAILED ...", "sidelaunch: run failed ..."), else an error line, else the last
    key = lambda w: next((ln for ln in lines if w in ln.lower()), None)
    msg = next((ln for ln in lines if ln.startswith(("launch ", "sidelaunch: run "))), None) or key("error") \
        or (lines[-1] if lines else "")
    res = {"rc": p.returncode, "msg": msg, "wall": time.time() - t0,
           "h5": os.path.join(d, f"{case}.h5"), "cmd": " ".join(cmd)}
    os.makedirs(d, exist_ok=True)
    with open(meta, "w") as f:
        json.dump(res, f)
    print(f"  {name:9s} {model:11s} exit {p.returncode}  {res['wall']:6.1f} s  {msg[:90]}", flush=True)
    return res


def measure(res):
    """Numbers of one run: event times, alternating heel extrema, final mean heel, risks."""
    m = {"rc": res["rc"], "msg": res["msg"], "ok": res["rc"] in (0, 3)}
    if not os.path.exists(res["h5"]):
        m["ok"] = False
        return m
    with h5py.File(res["h5"], "r") as f:
        ts = f["timeseries"]
        t, phi, yg = ts["t"][:], ts["phi_G_thesis"][:], ts["y_G_thesis"][:]
        phase, chy, chz = ts["phase"][:], ts["left_chine_y"][:], ts["left_chine_z"][:]
        wind_fy, vy = ts["wind_Fy"][:], ts["v_y"][:]
        ev4 = []
        if "events" in f:
            e = f["events"]
            ev4 = list(zip(e["t"][:], [k.decode() for k in e["kind"][:]], e["value"][:],
                           [x.decode() for x in e["description"][:]]))
    ev = [x[:3] for x in ev4]
    first = lambda kind: next((float(te) for te, k, _ in ev if k == kind), float("nan"))
    last = lambda kind: next((float(te) for te, k, _ in reversed(ev) if k == kind), float("nan"))
    m.update(t=t, phi=phi, yG=yg, t_reached=float(t[-1]), t_tilt=first("slide_to_tilt"),
             t_lost=last("contact_lost"), phi0=float(phi[0]), max_yG=float(yg.max()),
             min_chine_y=float(chy[phase == 3].min()) if (phase == 3).any() else float("nan"),
             risks=sorted({k for _, k, _ in ev if k in RISKS}))
    # the wind's mean push in phase 3 and the sway speed when contact is lost (W-1's reading)
    free = phase == 3
    m["wind_Fy_free"] = float(wind_fy[free].mean()) if free.any() else float("nan")
    m["vy_lost"] = float(np.interp(m["t_lost"], t, vy)) if m["t_lost"] == m["t_lost"] else float("nan")
    # where the quay-side chine plunges into the water (4.5: "the vessel plunges into the water
    # further away from the quay", Fig. 4.6): its y from the quay edge when its depth below the
    # edge first reaches the still water's, interpolated between samples
    i = int(np.argmax(chz >= Z_WATER)) if (chz >= Z_WATER).any() else 0
    m["chine_entry_y"] = float(chy[i - 1] + (Z_WATER - chz[i - 1]) / (chz[i] - chz[i - 1]) * (chy[i] - chy[i - 1])) \
        if i > 0 else float("nan")
    # heel extrema (the binary's heel_extremum events, "heel maximum/minimum") from the first
    # maximum >= 0.02 rad on, as an alternating max/min sequence: of consecutive ones of a kind the
    # more extreme is kept and a swing of less than 0.02 rad is a wiggle, not an extremum.
    # ext[0] = 1st maximum (toward the water), ext[1] = 2nd (the back-swing), ext[2] = 3rd, ...
    ext, kinds = [], []
    for te, k, v, desc in ev4:
        if k != "heel_extremum" or (not ext and not ("maximum" in desc and v >= 0.02)):
            continue
        kind = 1 if "maximum" in desc else -1
        if kinds and kind == kinds[-1]:
            if kind * v > kind * ext[-1][1]:
                ext[-1] = (float(te), float(v))
        elif not ext or abs(v - ext[-1][1]) >= 0.02:
            ext.append((float(te), float(v)))
            kinds.append(kind)
    m["ext"] = ext
    last = t >= t[-1] - 0.5
    m["mean_last"] = float(np.trapz(phi[last], t[last]) / max(t[last][-1] - t[last][0], 1e-12))
    # width of the first heel maximum: time with phi above 80 % of it ("preserved longer", 4.6)
    if len(ext) > 1:  # (not for a run stopped before the back-swing)
        above = (phi >= 0.8 * ext[0][1]) & (t <= ext[1][0])
        m["w_first"] = float(np.sum(np.diff(t)[above[1:]]))
    return m


def ext_abs(m, i):
    return abs(m["ext"][i][1]) if len(m.get("ext", [])) > i else float("nan")


def ext_t(m, i):
    return m["ext"][i][0] if len(m.get("ext", [])) > i else float("nan")


def lt(*x):  # strictly increasing (False with a nan)
    return all(a < b for a, b in zip(x, x[1:]))


def claims(M):
    """[(id, thesis source, claim, runs used, pass, measured)] from the measures M[name]."""
    out = []
    add = lambda *c: out.append(c)
    f3 = lambda x: "nan" if x != x else f"{x:.3f}"
    b = M["2a"]
    # --- 4.5 "Moved center of gravity", Figures C.13, 4.5, 4.6: G 5 % and 10 % of b_v toward the quay
    g5, g10 = M["JG5"], M["JG10"]
    # 4.5's result: "the tilting starts later and thus the vessel plunges into the water further
    # away from the quay" (the chine of Fig. 4.6 "indeed further away ..., although the effect is
    # very small"). The time contact is lost is printed beside it, for information: the thesis
    # claims nothing about it in its results.
    ent = [x.get("chine_entry_y", np.nan) for x in (b, g5, g10)]
    add("G-1", "4.5 moved G", "tilting starts later and the quay-side chine plunges into the water further from "
        "the quay", ("2a", "JG5", "JG10"),
        lt(b["t_tilt"], g5["t_tilt"], g10["t_tilt"]) and lt(*ent),
        f"slide_to_tilt 2a/5%/10% = {f3(b['t_tilt'])}/{f3(g5['t_tilt'])}/{f3(g10['t_tilt'])} s; "
        f"chine y at the water line {f3(ent[0])}/{f3(ent[1])}/{f3(ent[2])} m; "
        f"(info: contact_lost {f3(b['t_lost'])}/{f3(g5['t_lost'])}/{f3(g10['t_lost'])} s)")
    add("G-2", "4.5 moved G", "the second heel maximum (the back-swing) is larger", ("2a", "JG5", "JG10"),
        ext_abs(g5, 1) > ext_abs(b, 1) and ext_abs(g10, 1) > ext_abs(b, 1),
        f"|2nd extremum| 2a/5%/10% = {f3(ext_abs(b, 1))}/{f3(ext_abs(g5, 1))}/{f3(ext_abs(g10, 1))} rad")
    for key, want, lab in (("JG5", -0.15, "5 %"), ("JG10", -0.25, "10 %")):
        g = M[key]
        add(f"G-3 {lab}", "4.5 moved G", f"G {lab}: stable heel about {want:+.2f} rad (toward the quay; "
            f"+-{TOL_STEADY} rad on the mean of the last 0.5 s)", (key,),
            g["t_reached"] >= 2.999 and abs(g["mean_last"] - want) <= TOL_STEADY,
            f"mean heel {f3(g['mean_last'])} rad over [{f3(g['t_reached'] - 0.5)}, {f3(g['t_reached'])}] s")
    # --- 4.5 "Wind", Figure C.9: headwind, c_D = 1, acting once the hull is free (phase 3) -------
    w16, w26 = M["wind16"], M["wind26"]
    add("W-1", "4.5 wind", "16 m/s (Beaufort 7) headwind: the launch is survived", ("wind16",),
        w16["rc"] == 0 and not w16["risks"], f"exit {w16['rc']}, risk events: {', '.join(w16['risks']) or 'none'}")
    add("W-2", "4.5 wind", "26 m/s (Beaufort 10) headwind: the hull hits the quay again (fails)", ("wind26",),
        "quay_contact" in w26["risks"], f"exit {w26['rc']}, risk events: {', '.join(w26['risks']) or 'none'}")
    tc = min(b["t_reached"], w16["t_reached"], w26["t_reached"])  # y_G compared at a common time
    y = [float(np.interp(tc, x["t"], x["yG"])) if "t" in x else np.nan for x in (b, w16, w26)]
    add("W-3", "4.5 wind", "y_G closer to the quay as the wind speed goes up", ("2a", "wind16", "wind26"),
        lt(y[2], y[1], y[0]), f"y_G(t = {f3(tc)} s) 0/16/26 m/s = {f3(y[0])}/{f3(y[1])}/{f3(y[2])} m")
    # --- 4.6 "Friction coefficient", Figure C.14 (the list of figures calls it C.15) -------------
    m7, m14 = M["mu0.07"], M["mu0.14"]
    add("F-1", "4.6 friction", "the first heel maximum is smaller for larger mu_M (0, 0.07, 0.14)",
        ("2a", "mu0.07", "mu0.14"), lt(ext_abs(m14, 0), ext_abs(m7, 0), ext_abs(b, 0)),
        f"1st max = {f3(ext_abs(b, 0))}/{f3(ext_abs(m7, 0))}/{f3(ext_abs(m14, 0))} rad")
    w = [x.get("w_first", np.nan) for x in (b, m7, m14)]
    add("F-2", "4.6 friction", "... and preserved longer (time with phi >= 0.8 x the 1st maximum)",
        ("2a", "mu0.07", "mu0.14"), lt(*w), f"width = {f3(w[0])}/{f3(w[1])}/{f3(w[2])} s")
    # --- 4.6 "Radius of inertia", Figure C.15 (list of figures: C.16): i_x 75 %, 150 % of 0.17 m ----
    s, L = M["ix75"], M["ix150"]
    ix = ("ix75", "2a", "ix150")
    add("I-1", "4.6 radius of inertia", "2nd and 3rd heel maxima smaller with the smaller radius, larger with "
        "the larger one", ix,
        lt(ext_abs(s, 1), ext_abs(b, 1), ext_abs(L, 1)) and lt(ext_abs(s, 2), ext_abs(b, 2), ext_abs(L, 2)),
        f"|2nd| 75/100/150 % = {f3(ext_abs(s, 1))}/{f3(ext_abs(b, 1))}/{f3(ext_abs(L, 1))} rad; "
        f"|3rd| {f3(ext_abs(s, 2))}/{f3(ext_abs(b, 2))}/{f3(ext_abs(L, 2))} rad")
    add("I-2", "4.6 radius of inertia", "the first heel maximum is not very different (within 20 %)", ix,
        all(abs(ext_abs(x, 0) / ext_abs(b, 0) - 1) <= 0.2 for x in (s, L)),
        f"1st max 75/100/150 % = {f3(ext_abs(s, 0))}/{f3(ext_abs(b, 0))}/{f3(ext_abs(L, 0))} rad")
    # The roll period from the first free swing, 2 (t of the 2nd - t of the 1st extremum): the
    # 3rd extremum comes at the same time in all three runs (about 2.2 s), when the wave sent out
    # at the plunge returns from the far canal wall, so the 3rd - 1st interval measures the wave's
    # travel, not the roll (it is printed for information).
    per = lambda x: 2.0 * (ext_t(x, 1) - ext_t(x, 0))
    per3 = lambda x: ext_t(x, 2) - ext_t(x, 0)
    add("I-3", "4.6 radius of inertia", "the larger radius has a longer period (2 x the first free half-swing, "
        "t of the 2nd - the 1st extremum)", ix, lt(per(s), per(b), per(L)),
        f"period 75/100/150 % = {f3(per(s))}/{f3(per(b))}/{f3(per(L))} s; (info: 3rd - 1st extremum "
        f"{f3(per3(s))}/{f3(per3(b))}/{f3(per3(L))} s, 3rd at {f3(ext_t(s, 2))}/{f3(ext_t(b, 2))}/{f3(ext_t(L, 2))} s)")
    # --- 4.5 "Initial angle", Figure C.12: case 8a with beta = 0.07, 0.14 rad (see-saw start) ----
    for key, beta in (("beta0.07", 0.07), ("beta0.14", 0.14)):
        x = M[key]
        add(f"B-{beta}", "4.5 initial angle", f"8a, beta = {beta}: starts at {beta} rad and reduces to the stable "
            f"0 rad (|mean of the last 0.5 s| <= {TOL_STEADY})", (key,),
            abs(x["phi0"] - beta) < 1e-3 and x["t_reached"] >= 2.999 and abs(x["mean_last"]) <= TOL_STEADY,
            f"phi(0) = {f3(x['phi0'])}, mean heel {f3(x['mean_last'])} rad (8a: {f3(M['8a']['mean_last'])})")
    return out


def why_failing(MC, passed):
    """Lines of the report that read the failing claims W-1, F-1, I-1 from the runs' numbers."""
    out = []
    w16 = MC["wind16"]
    if not passed.get("W-1", True) and w16.get("ok") and w16["wind_Fy_free"] == w16["wind_Fy_free"]:
        a = -w16["wind_Fy_free"] / M_VESSEL
        out.append(f"- W-1: at 16 m/s the wind pushes the free hull toward the quay with {-w16['wind_Fy_free']:.1f} N on "
                   f"average ((2.53)-(2.62), c_D = 1, the dry side 1.76 m x about 0.17 m), {a:.2f} m/s^2 on the "
                   f"{M_VESSEL} kg hull before added mass; the hull leaves the quay at {w16['vy_lost']:.2f} m/s, so the "
                   f"wind alone stops it within v^2 / 2a = {w16['vy_lost'] ** 2 / (2 * a):.3f} m and drives it back. "
                   "The water does not hold it off (the hydrostatic model, without the flow, strikes too). The "
                   "thesis' run survives; (2.53) with these numbers cannot say why.")
    if not passed.get("F-1", True):
        out.append("- F-1: the friction of the tilt, mu_M N along the hull bottom toward the quay, acts below G; "
                   "its moment in the thesis' own (2.27), mu_M N (-cos(kappa) z_G + sin(kappa) y_G) with z_G < 0 "
                   "(z down, G above the edge), heels the hull further toward the water, and both models, which "
                   "follow (2.27), give a larger first maximum for larger mu_M (and hold it longer: F-2). "
                   "Figure C.14's smaller first maximum contradicts the equation it was computed from.")
    if not passed.get("I-1", True):
        fails = [f"|{k + 1}{'nd' if k == 1 else 'rd'}| {lo} {ext_abs(MC[lo], k):.3f} >= {hi} {ext_abs(MC[hi], k):.3f}"
                 for k in (1, 2) for lo, hi in (("ix75", "2a"), ("2a", "ix150"))
                 if not ext_abs(MC[lo], k) < ext_abs(MC[hi], k)]
        out.append("- I-1: the 3rd extremum comes at about the same time in the three runs "
                   f"({'/'.join(f'{ext_t(MC[n], 2):.2f}' for n in ('ix75', '2a', 'ix150'))} s): it is the roll forced "
                   "by the wave returning from the far canal wall, whose size depends on the phase the wave meets, "
                   "not a free swing. Comparisons that fail: " + (", ".join(fails) or "none") + ".")
    return ["", "## Why the failing claims fail", ""] + out if out else []


# the runs of each plot
GROUPS = {"G": ("2a", "JG5", "JG10"), "W": ("2a", "wind16", "wind26"), "F": ("2a", "mu0.07", "mu0.14"),
          "I": ("ix75", "2a", "ix150"), "B": ("8a", "beta0.07", "beta0.14")}


def safe_claims(M):
    try:
        return claims(M)
    except KeyError:  # a run without output: evaluate with the missing numbers as nan
        blank = dict(rc=4, ok=False, t_reached=0, t_tilt=np.nan, t_lost=np.nan, phi0=np.nan, max_yG=np.nan,
                     mean_last=np.nan, risks=[], ext=[])
        return claims({k: {**blank, **v} for k, v in M.items()})


def plots(M, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    for grp, names in GROUPS.items():
        fig, ax = plt.subplots(figsize=(8, 4))
        for i, n in enumerate(names):
            for model, ls in (("coupled", "-"), ("hydrostatic", ":")):
                m = M[model][n]
                if "t" in m:
                    ax.plot(m["t"], m["phi"], ls, color=f"C{i}", label=f"{n} {model}")
        ax.set_xlabel("t [s]"), ax.set_ylabel("phi_G [rad] (+ toward the water)"), ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        p = os.path.join(outdir, f"sensitivity_{grp}.png")
        fig.tight_layout(), fig.savefig(p, dpi=110), plt.close(fig)
        files.append(p)
    return files


def row(name, m):
    if "t" not in m:
        return f"| {name} | exit {m['rc']}: {m['msg']} |" + " |" * 7
    ext = "; ".join(f"{v:+.3f} ({te:.2f})" for te, v in m["ext"][:4])
    f3 = lambda x: "-" if x != x else f"{x:.3f}"
    return (f"| {name} | {m['rc']} | {f3(m['t_reached'])} | {f3(m['t_tilt'])} | {f3(m['t_lost'])} | {ext} | "
            f"{f3(m['mean_last'])} | {f3(m['max_yG'])} | {', '.join(m['risks']) or 'none'} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--exe", help="sidelaunch binary (default: BUILD/sidelaunch)")
    ap.add_argument("--out", default=os.path.join(HERE, "out", "sensitivity"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--t-end", type=float, default=3.0)
    ap.add_argument("--reuse", action="store_true", help="reuse runs found in --out (run.json)")
    a = ap.parse_args()
    exe = a.exe or os.path.join(a.build, "sidelaunch")
    os.makedirs(a.out, exist_ok=True)
    jobs = [(n, model) for model in reversed(MODELS) for n in RUNS]  # the quick ones first
    with ThreadPoolExecutor(a.jobs) as pool:
        res = dict(zip(jobs, pool.map(lambda j: run(exe, j[0], j[1], a.out, a.t_end, a.reuse), jobs)))
    M = {model: {n: measure(res[(n, model)]) for n in RUNS} for model in MODELS}

    C = {model: safe_claims(M[model]) for model in MODELS}
    verdict = []
    for (cid, src, text, uses, ok, meas), (*_, hok, hmeas) in zip(*C.values()):
        bad = [n for n in uses if not M["coupled"][n]["ok"]]  # a numerical failure fails the claim
        if bad:
            ok = False
            meas += "; numerical failure: " + "; ".join(f"{n}: {M['coupled'][n]['msg'].split('; the output')[0]}" for n in bad)
        verdict.append((cid, src, text, bool(ok), meas, bool(hok), hmeas))
        print(f"{'PASS' if ok else 'FAIL'}  {cid:9s} [{src}] {text}\n      coupled: {meas}\n"
              f"      hydrostatic (info: {'pass' if hok else 'fail'}): {hmeas}")

    pngs = plots(M, os.path.join(HERE, "figures"))  # tracked, beside launch_cases' plots
    lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    cpu = next((ln.split(":", 1)[1].strip() for ln in lscpu.splitlines() if ln.startswith("Model name")), "?")
    ncpu = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    npass = sum(v[3] for v in verdict)
    L = ["# Sensitivity results of the thesis (sections 4.5-4.6), coupled model, 2D grid 1 x 160 x 60", "",
         f"- date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC",
         f"- command: `{' '.join(sys.argv)}` (binary `{exe}`)",
         f"- machine: {ncpu} cores ({cpu}), OMP_NUM_THREADS=1, {a.jobs} runs at a time",
         f"- t_end = {a.t_end} s; every variant is 2a (initial angle: 8a) with one change; "
         "mu_M = 0 is 2a itself",
         f"- result: **{npass} of {len(verdict)} claims pass** (coupled); the hydrostatic column is the quick "
         "estimate, for information", "",
         "## Claims", "",
         "| claim | thesis | statement | coupled | measured (coupled) | hydrostatic (info) |",
         "|---|---|---|---|---|---|"]
    esc = lambda x: x.replace("|", "\\|")  # a '|' inside a table cell
    for cid, src, text, ok, meas, hok, hmeas in verdict:
        L.append(f"| {cid} | {src} | {esc(text)} | **{'PASS' if ok else 'FAIL'}** | {esc(meas)} | "
                 f"{'pass' if hok else 'fail'}: {esc(hmeas)} |")
    for model in MODELS:
        L += ["", f"## Runs, {model}", "",
              "| run | exit | t reached [s] | slide_to_tilt [s] | contact_lost [s] | heel extrema [rad] (t [s]) "
              "| mean heel, last 0.5 s [rad] | max y_G [m] | risk events |", "|---|---|---|---|---|---|---|---|---|"]
        L += [row(n, M[model][n]) for n in RUNS]
        L += ["", "wall time [s]: " + ", ".join(f"{n} {res[(n, model)]['wall']:.0f}" for n in RUNS)]
    L += ["", "## Reading the tables", "",
          "- heel phi_G (+ toward the water); heel extrema: the run's heel_extremum events from the first "
          "maximum >= 0.02 rad on, alternating max/min (swings under 0.02 rad dropped): 1st = the first "
          "heel toward the water, 2nd = the back-swing, ...",
          "- moved G: vessel.JG = -5 % / -10 % of b_v and initial.Y0 = JG, so the hull starts where it does "
          "in 2a and G lies behind the quay edge (the thesis' y_G curves are offset by the shift)",
          "- wind: wind.speed with wind.c_D = 1 and the default wind.gamma_a = -pi/2 (headwind, toward the "
          "quay), acting in phase 3 only (wind.on_slope = false, as the thesis)",
          "- a claim that uses a coupled run with exit 4 (numerical failure) fails, whatever its numbers; "
          "the hydrostatic verdicts are for information only"]
    L += why_failing(M["coupled"], {v[0]: v[3] for v in verdict})
    L += ["", "Plots (phi_G(t), coupled solid, hydrostatic dotted): " +
          ", ".join(f"`{os.path.relpath(p, ROOT)}`" for p in pngs), ""]
    with open(os.path.join(HERE, "sensitivity.md"), "w") as f:
        f.write("\n".join(L))
    print(f"{npass} of {len(verdict)} claims pass; wrote {os.path.join(HERE, 'sensitivity.md')}")
    return 0 if npass == len(verdict) else 1


if __name__ == "__main__":
    sys.exit(main())
