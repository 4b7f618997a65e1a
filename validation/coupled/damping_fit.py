#!/usr/bin/python3
"""The quick estimate, calibrated (issue 12, item 5): `run.damping` of the hydrostatic model fitted
from the coupled model's free decays of the 2a box in the 2D canal, then cases 2a and 8a side by side.

1. Coupled free decays (2D, 1 x 160 x 60 cells, the 2a canal, `initial.start = "free"`, mid-canal):
   heave: upright, G released LIFT above the Archimedes equilibrium z_eq = z_w - T + KG;
   roll:  G at z_eq, heel initial.beta = BETA.
2. For each, the hydrostatic model from the same start, with the default damping vector and one
   coefficient varied: d_vz (heave), d_wx (roll). The fit minimises the RMS difference of the
   normalised motion over [0, t_decay] (heave: zeta = (z - z_settled) / (z(0) - z_settled); roll:
   phi / beta): a coarse log scan, then golden-section search on log d in the best bracket.
   The closed 2D canal's level rises as the hull sinks (rise = b_v LIFT / b_c), the hydrostatic
   model's flat level does not; the normalisation removes that offset (not a damping matter).
3. Sway has no restoring force, and the hydrostatic model has no sway coupling (its buoyancy is
   vertical), so a free decay cannot identify d_vy. It is fitted on what it is for: the drift of the
   launched hull across the canal. d_vy minimises the RMS of y_G(t) of the hydrostatic 2a launch
   (with the fitted d_vz and d_wx) against the coupled 2a launch from the coupled contact loss to
   t_end (a hydrostatic run that stops early at a contact is held at its last y_G). 8a is not used in
   the fit: it is the check.
4. Cases 2a and 8a to t_end: coupled, hydrostatic with the old default, hydrostatic with the fitted
   (rounded) vector: a side-by-side table and PNG plots of y_G, z_G and heel (validation/coupled/figures/).

Writes validation/coupled/damping_fit.md (a hand-written "## Discussion" section at its end is kept).

Usage: validation/coupled/damping_fit.py [--exe PATH] [--work DIR] [--reuse] [--t-decay T] [--t-end T]
  --exe    the sidelaunch binary (default build/release/sidelaunch; a private copy is run)
  --work   keep the runs there (default: a temporary directory, removed)
  --reuse  reuse coupled outputs already in --work (same binary and settings assumed)
Always run with OMP_NUM_THREADS=1 on a shared machine; the script runs one sidelaunch at a time.
"""
import argparse
import datetime
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

from run_info import machine

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
FIG = os.path.join(HERE, "figures")

RHO = 999.63                             # fluid.rho default
M, L, B, H, KG, IX = 47.8, 1.76, 0.47, 0.228, 0.162, 0.17   # the 2a box
B_C, Z_W = 1.5, 0.24 - 0.246             # canal.b_c; still-water level, internal frame (h_w - h_lc)
T_DRAFT = M / (RHO * L * B)
Z_EQ = Z_W - T_DRAFT + KG                # Archimedes equilibrium of z_G
Y_MID = B_C / 2
LIFT = 0.01                              # heave release above z_eq
RISE = B * LIFT / B_C                    # closed canal: the settled z_G is this much above z_eq
BETA = 0.1                               # roll release heel
GM = T_DRAFT / 2 + B**2 / (12 * T_DRAFT) - KG
K_HEAVE = RHO * 9.81 * L * B             # hydrostatic heave stiffness, N/m
I_ROLL = M * IX**2                       # roll inertia about G, kg m^2
OLD = [0.0, 20.0, 20.0, 2.0, 0.0, 2.0]   # config/schema.cpp default (before this study)
NAMES = ["d_vx", "d_vy", "d_vz", "d_wx", "d_wy", "d_wz"]
COLS = ("t", "y_G_thesis", "z_G_thesis", "phi_G_thesis", "z", "y", "phase", "left_chine_y")


class Runner:
    def __init__(self, exe, work, reuse):
        self.exe, self.work, self.reuse = exe, work, reuse
        self.env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")   # the machine is shared
        self.count = {"coupled": 0, "hydrostatic": 0}
        self.wall = {"coupled": 0.0, "hydrostatic": 0.0}

    def run(self, case, tag, sets, coupled=False):
        out = os.path.join(self.work, tag)
        h5 = os.path.join(out, f"{case}.h5")
        model = "coupled" if coupled else "hydrostatic"
        cmd = [self.exe, "run", case, "--out", out, "--set", f"run.model={model}", "--set", "output.interval=100"]
        for s in sets:
            cmd += ["--set", s]
        wall = 0.0
        if not (coupled and self.reuse and os.path.exists(h5)):
            if os.path.exists(out):
                shutil.rmtree(out)
            t0 = time.time()
            p = subprocess.run(cmd, env=self.env, capture_output=True, text=True)
            wall = time.time() - t0
            self.count[model] += 1
            self.wall[model] += wall
            if p.returncode not in (0, 3):   # 3: a launch verdict (risk event), physics
                sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr[-2000:]}")
        with h5py.File(h5, "r") as f:
            ts = f["timeseries"]
            d = {k: ts[k][()] for k in COLS}
            st = f["status"].attrs
            d["verdict"] = st["verdict"].decode() if "verdict" in st else st["state"].decode()
            e = f["events"]
            d["events"] = [(float(t), k.decode() if isinstance(k, bytes) else str(k))
                           for t, k in zip(e["t"][()], e["kind"][()])]
        d["wall"], d["cmd"] = wall, cmd
        return d


def vec(d):
    return "[" + ",".join(f"{x:g}" for x in d) + "]"


def with_(base, i, v):
    d = list(base)
    d[i] = v
    return d


def rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


def fit_1d(f, lo, hi, n_scan=11, n_golden=14):
    """Minimise f(d) over d in [lo, hi]: a log scan, then golden-section on log d in the best bracket.
    Returns (d_best, f_best, evaluated points sorted by d)."""
    pts = {}

    def g(x):   # x = log10 d
        d = 10.0 ** x
        if d not in pts:
            pts[d] = f(d)
        return pts[d]

    xs = np.linspace(math.log10(lo), math.log10(hi), n_scan)
    vals = [g(x) for x in xs]
    i = int(np.argmin(vals))
    a, b = xs[max(i - 1, 0)], xs[min(i + 1, n_scan - 1)]
    r = (math.sqrt(5) - 1) / 2
    c, e = b - r * (b - a), a + r * (b - a)
    fc, fe = g(c), g(e)
    for _ in range(n_golden):
        if fc < fe:
            b, e, fe = e, c, fc
            c = b - r * (b - a)
            fc = g(c)
        else:
            a, c, fc = c, e, fe
            e = a + r * (b - a)
            fe = g(e)
    d_best = min(pts, key=pts.get)
    return d_best, pts[d_best], sorted(pts.items())


def extrema(t, s):
    """Interior extrema of s (t_i, s_i), with the start value first."""
    i = np.where((np.diff(np.sign(np.diff(s))) != 0))[0] + 1
    keep = [0] + [k for k in i if abs(s[k]) > 1e-3]
    return t[keep], s[keep]


def envelope(t, s):
    """Decay rate alpha of |extrema| ~ exp(-alpha t) (least squares on the log) and the mean period
    from the extrema (two per period)."""
    te, se = extrema(t, s)
    alpha = -np.polyfit(te, np.log(np.abs(se)), 1)[0] if len(te) >= 3 else float("nan")
    period = 2 * np.mean(np.diff(te[1:])) if len(te) >= 3 else float("nan")
    return float(alpha), float(period), te, se


def launch_summary(d, coupled=None):
    """Side-by-side quantities of a launch run; the RMS differences from the coupled run if given."""
    t, phi = d["t"], d["phi_G_thesis"]
    first = lambda kind: next((te for te, k in d["events"] if k == kind), float("nan"))
    last = lambda kind: next((te for te, k in reversed(d["events"]) if k == kind), float("nan"))
    free = d["phase"] == 3
    i_mx, i_mn = int(np.argmax(phi)), int(np.argmin(phi))
    i1 = int(np.argmax(np.where(t < 1.0, phi, -np.inf)))   # the first heel maximum, off the quay
    s = {"water entry [s]": f"{first('water_entry'):.3f}",
         "contact lost [s]": f"{last('contact_lost'):.3f}",
         "heel max [rad] (t [s])": f"{phi[i_mx]:.3f} ({t[i_mx]:.2f})",
         "heel min [rad] (t [s])": f"{phi[i_mn]:.3f} ({t[i_mn]:.2f})",
         "first heel max, t < 1 s [rad] (t [s])": f"{phi[i1]:.3f} ({t[i1]:.2f})",
         "max y_G [m]": f"{np.max(d['y_G_thesis']):.3f}",
         "least chine-quay distance, free [m]": f"{np.min(d['left_chine_y'][free]):.3f}" if free.any() else "–",
         "reached t [s]": f"{t[-1]:.3f}",
         "verdict": d["verdict"].replace("|", "/")}
    if coupled is not None:
        t0 = next((te for te, k in reversed(coupled["events"]) if k == "contact_lost"), 0.0)
        tg = np.linspace(t0, coupled["t"][-1], 500)
        for k, lab, sc in (("y_G_thesis", "y_G", 1e3), ("z_G_thesis", "z_G", 1e3), ("phi_G_thesis", "heel", 1.0)):
            r = rms(np.interp(tg, d["t"], d[k]), np.interp(tg, coupled["t"], coupled[k])) * sc
            s[f"RMS {lab} − coupled, free [{'mm' if sc > 1 else 'rad'}]"] = f"{r:.0f}" if sc > 1 else f"{r:.3f}"
    return s


def plt_setup():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_decays(dec, path):
    plt = plt_setup()
    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    for row, (mode, lab) in enumerate((("heave", "heave ζ = (z − z_settled)/(z(0) − z_settled)"),
                                        ("roll", "roll φ/β₀"))):
        x = dec[mode]
        a = ax[row, 0]
        a.plot(x["t"], x["coupled"], "k", lw=2, label="coupled 2D 160×60")
        a.plot(x["t"], x["old"], "C0--", label=f"hydrostatic, {x['name']} = {x['d_old']:g} (old)")
        a.plot(x["t"], x["fit"], "C3", label=f"hydrostatic, {x['name']} = {x['d_fit']:.3g} (LS fit)")
        a.set_xlabel("t [s]")
        a.set_ylabel(lab)
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
        a = ax[row, 1]
        dd, rr = zip(*x["curve"])
        a.semilogx(dd, rr, "o-", ms=3)
        a.axvline(x["d_fit"], color="C3", ls=":")
        a.set_xlabel(f"{x['name']} [{'N s/m' if mode == 'heave' else 'N m s'}]")
        a.set_ylabel("RMS residual (normalised)")
        a.grid(alpha=0.3, which="both")
    fig.suptitle("2a box, free decay in the 2D canal: coupled vs hydrostatic with linear damping")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_sway(curve, d_fit, coupled, h_old, h_fit, path):
    plt = plt_setup()
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    dd, rr = zip(*curve)
    ax[0].semilogx(dd, np.array(rr) * 1e3, "o-", ms=3)
    ax[0].axvline(d_fit, color="C3", ls=":")
    ax[0].set_xlabel("d_vy [N s/m]")
    ax[0].set_ylabel("RMS y_G − coupled after contact loss [mm]")
    ax[0].grid(alpha=0.3, which="both")
    for d, st, lab in ((coupled, "k", "coupled"), (h_old, "C0--", "hydrostatic, old default"),
                       (h_fit, "C3", "hydrostatic, fitted")):
        ax[1].plot(d["t"], d["y_G_thesis"], st, label=lab)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("y_G [m]")
    ax[1].grid(alpha=0.3)
    ax[1].legend(fontsize=8)
    fig.suptitle("sway: d_vy fitted on the 2a launch's drift")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_launch(case, runs, path):
    plt = plt_setup()
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for (lab, d), st in zip(runs, ("k", "C0--", "C3")):
        for a, k in zip(ax, ("y_G_thesis", "z_G_thesis", "phi_G_thesis")):
            a.plot(d["t"], d[k], st, label=lab)
    for a, lab in zip(ax, ("y_G [m]", "z_G [m] (thesis frame, down)", "heel φ_G [rad]")):
        a.set_ylabel(lab)
        a.grid(alpha=0.3)
    ax[1].invert_yaxis()
    ax[-1].set_xlabel("t [s]")
    ax[0].legend(fontsize=8)
    fig.suptitle(f"case {case}: coupled (2D 160×60) vs hydrostatic, old and fitted damping")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def round_sig(x, n=2):
    if x <= 0:
        return 0.0
    return float(round(x, -int(math.floor(math.log10(x))) + n - 1))



def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "sidelaunch"))
    ap.add_argument("--work", help="keep the runs here (default: a temporary directory, removed)")
    ap.add_argument("--reuse", action="store_true", help="reuse coupled outputs in --work")
    ap.add_argument("--t-decay", type=float, default=3.0, help="end of the free decays and of their fit window")
    ap.add_argument("--t-end", type=float, default=3.0, help="end of the 2a and 8a launches")
    args = ap.parse_args()
    t_start = time.time()
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    work = args.work or tempfile.mkdtemp(prefix="damping_fit_")
    os.makedirs(work, exist_ok=True)
    os.makedirs(FIG, exist_ok=True)
    exe = os.path.join(work, "sidelaunch")
    if os.path.abspath(args.exe) != os.path.abspath(exe):
        shutil.copy2(args.exe, exe)   # a private copy: a rebuild during the runs cannot mix two builds
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
    built = datetime.datetime.fromtimestamp(os.path.getmtime(exe), datetime.timezone.utc)
    R = Runner(exe, work, args.reuse)
    td = args.t_decay
    tg = np.linspace(0.0, td, 601)
    free = ["initial.start=free", f"run.t_end={td:g}"]
    starts = {"heave": [f"initial.G=[{Y_MID:g},{Z_EQ + LIFT!r}]", "initial.beta=0"],
              "roll": [f"initial.G=[{Y_MID:g},{Z_EQ!r}]", f"initial.beta={BETA:g}"]}
    norm = {"heave": (lambda d, c: (np.interp(tg, d["t"], d["z"]) - Z_EQ - (RISE if c else 0.0))
                      / (LIFT - (RISE if c else 0.0))),
            "roll": (lambda d, c: np.interp(tg, d["t"], d["phi_G_thesis"]) / BETA)}
    index = {"heave": 2, "roll": 3}
    bounds = {"heave": (1.0, 1e4), "roll": (0.05, 100.0)}

    # 1-2: free decays
    print(f"coupled free decays (t_end {td:g} s) ...", flush=True)
    dec = {}
    for mode in ("heave", "roll"):
        c = R.run("2a", f"decay_{mode}_coupled", free + starts[mode], coupled=True)
        yc = norm[mode](c, True)
        i = index[mode]
        hyd = lambda d: R.run("2a", f"decay_{mode}_hydro", free + starts[mode] + [f"run.damping={vec(with_(OLD, i, d))}"])
        d_fit, r_fit, curve = fit_1d(lambda d: rms(norm[mode](hyd(d), False), yc), *bounds[mode])
        y_old, y_fit = norm[mode](hyd(OLD[i]), False), norm[mode](hyd(d_fit), False)
        a_c, p_c, _, _ = envelope(tg, yc)
        a_h, p_h, _, _ = envelope(tg, y_old)
        inertia = M if mode == "heave" else I_ROLL
        dec[mode] = dict(t=tg, coupled=yc, old=y_old, fit=y_fit, curve=curve, d_fit=d_fit, r_fit=r_fit,
                         r_old=rms(y_old, yc), r_still=rms(0 * yc, yc), d_old=OLD[i], name=NAMES[i],
                         alpha_c=a_c, period_c=p_c, period_h=p_h, alpha_h_old=a_h,
                         d_env=2 * inertia * a_c, wall_c=c["wall"], at_bound=d_fit >= 0.99 * bounds[mode][1])
        print(f"  {mode}: coupled period {p_c:.3f} s, envelope rate {a_c:.3f} 1/s; hydrostatic period {p_h:.3f} s; "
              f"LS fit {NAMES[i]} = {d_fit:.4g} (RMS {r_fit:.3f}; old {OLD[i]:g}: {dec[mode]['r_old']:.3f}; "
              f"hull at equilibrium: {dec[mode]['r_still']:.3f}); envelope-equivalent {2 * inertia * a_c:.3g}",
              flush=True)
    plot_decays(dec, os.path.join(FIG, "damping_fit_decays.png"))

    # 3: sway, on the 2a launch
    print(f"coupled launches 2a, 8a (t_end {args.t_end:g} s) ...", flush=True)
    launch = [f"run.t_end={args.t_end:g}"]
    c2a = R.run("2a", "launch_2a_coupled", launch, coupled=True)
    c8a = R.run("8a", "launch_8a_coupled", launch, coupled=True)
    t_cl = next(te for te, k in reversed(c2a["events"]) if k == "contact_lost")
    tw = np.linspace(t_cl, c2a["t"][-1], 500)
    yw = np.interp(tw, c2a["t"], c2a["y_G_thesis"])
    base = with_(with_(OLD, 2, dec["heave"]["d_fit"]), 3, dec["roll"]["d_fit"])
    hyd2a = lambda d: R.run("2a", "sway_2a_hydro", launch + [f"run.damping={vec(with_(base, 1, d))}"])
    d_vy, r_vy, curve_vy = fit_1d(lambda d: rms(np.interp(tw, *(lambda h: (h["t"], h["y_G_thesis"]))(hyd2a(d))), yw),
                                  1.0, 3000.0)
    print(f"  sway: LS fit d_vy = {d_vy:.4g} (RMS y_G {r_vy * 1e3:.1f} mm over t = {t_cl:.3f} .. {c2a['t'][-1]:.3f} s)",
          flush=True)
    raw = with_(base, 1, d_vy)
    fitted = [round_sig(x) for x in raw]

    # 4: side by side
    rows, cols, variants = {}, [], []
    for case, c in (("2a", c2a), ("8a", c8a)):
        h_old = R.run(case, f"launch_{case}_hydro_old", launch + [f"run.damping={vec(OLD)}"])
        h_fit = R.run(case, f"launch_{case}_hydro_fit", launch + [f"run.damping={vec(fitted)}"])
        h_raw = R.run(case, f"launch_{case}_hydro_raw", launch + [f"run.damping={vec(raw)}"])
        # each fitted coefficient's share: the fitted vector with one coefficient back at its old value
        for lab, v in ((f"old {vec(OLD)}", OLD), (f"fitted {vec(fitted)}", fitted), ("unrounded fit", raw)) + tuple(
                (f"fitted, {NAMES[i]} old ({OLD[i]:g})", with_(fitted, i, OLD[i])) for i in (1, 2, 3)):
            h = {vec(OLD): h_old, vec(fitted): h_fit, vec(raw): h_raw}.get(vec(v)) or R.run(
                case, f"launch_{case}_hydro_var", launch + [f"run.damping={vec(v)}"])
            s = launch_summary(h, c)
            variants.append(f"| {case} | {lab} | `{vec(v)}` | {s['contact lost [s]']} | {s['heel max [rad] (t [s])']} | "
                            f"{s['heel min [rad] (t [s])']} | {s['max y_G [m]']} | {s['RMS y_G − coupled, free [mm]']} | "
                            f"{s['RMS z_G − coupled, free [mm]']} | {s['RMS heel − coupled, free [rad]']} | "
                            f"{s['verdict'].split(';')[0]} |")
        for lab, d in (("coupled", c), ("hydrostatic old", h_old), ("hydrostatic fitted", h_fit),
                       ("hydrostatic unrounded fit", h_raw)):
            rows[(case, lab)] = launch_summary(d, None if d is c else c)
            cols.append((case, lab))
        rows[(case, "coupled")]["wall [s]"] = f"{c['wall']:.0f}" if c["wall"] else "(reused)"
        plot_launch(case, [("coupled 2D 160×60", c), (f"hydrostatic, old {vec(OLD)}", h_old),
                           (f"hydrostatic, fitted {vec(fitted)}", h_fit)],
                    os.path.join(FIG, f"damping_fit_{case}.png"))
        if case == "2a":
            plot_sway(curve_vy, d_vy, c, h_old, h_fit, os.path.join(FIG, "damping_fit_sway.png"))
    keys = []
    for s in rows.values():
        keys += [k for k in s if k not in keys]
    show = [c for c in cols if c[1] != "hydrostatic unrounded fit"]
    table = ["| quantity | " + " | ".join(f"{c} {m}" for c, m in show) + " |", "|---|" + "---|" * len(show)]
    for k in keys:
        table.append(f"| {k} | " + " | ".join(rows[c].get(k, "") for c in show) + " |")
    table = "\n".join(table)
    raw_line = "; ".join(f"{case}: RMS y_G {rows[(case, 'hydrostatic unrounded fit')]['RMS y_G − coupled, free [mm]']} mm, "
                         f"heel {rows[(case, 'hydrostatic unrounded fit')]['RMS heel − coupled, free [rad]']} rad, "
                         f"{rows[(case, 'hydrostatic unrounded fit')]['verdict']}" for case in ("2a", "8a"))
    total = time.time() - t_start
    print("\n" + table)
    print(f"\nfitted (unrounded): {vec([float(f'{x:.4g}') for x in raw])}\nrecommended run.damping = {vec(fitted)}")
    print(f"total {total:.0f} s: {R.count['coupled']} coupled runs ({R.wall['coupled']:.0f} s), "
          f"{R.count['hydrostatic']} hydrostatic runs ({R.wall['hydrostatic']:.0f} s)")

    # the report
    md_path = os.path.join(HERE, "damping_fit.md")
    keep = ""
    if os.path.exists(md_path):
        old_md = open(md_path).read()
        if "\n## Discussion" in old_md:
            keep = old_md[old_md.index("\n## Discussion"):]
    command = "OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive " + " ".join(
        [os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)] + sys.argv[1:])
    fit_rows = "\n".join(
        f"| {m} | {x['name']} | {x['d_old']:g} | {x['d_fit']:.4g}{' (at the scan bound)' if x['at_bound'] else ''} "
        f"| {x['r_old']:.3f} | {x['r_fit']:.3f} | {x['r_still']:.3f} | {x['period_c']:.3f} | {x['period_h']:.3f} "
        f"| {x['alpha_c']:.3f} | {x['d_env']:.3g} |" for m, x in dec.items())
    md = f"""# The quick estimate, calibrated: `run.damping` from the coupled free decays

- date: {started} (total {total:.0f} s wall: {R.count['coupled']} coupled runs {R.wall['coupled']:.0f} s,
  {R.count['hydrostatic']} hydrostatic runs {R.wall['hydrostatic']:.0f} s)
- command: `{command}`
- machine: {machine()}, OMP_NUM_THREADS=1, one run at a time
- binary: {version}, built {built:%Y-%m-%d %H:%M:%S} UTC
- coupled runs: 2D, the presets' grid 1 x 160 x 60; free decays to t = {td:g} s, launches to t = {args.t_end:g} s
- the box: m {M} kg, draft T = {T_DRAFT:.4f} m, z_eq = {Z_EQ:.4f} m (internal frame), GM = {GM:.3f} m,
  heave stiffness rho g l_v b_v = {K_HEAVE:.0f} N/m (critical heave damping without added mass
  2 sqrt(k m) = {2 * math.sqrt(K_HEAVE * M):.0f} N s/m), roll inertia m i_x^2 = {I_ROLL:.3f} kg m^2

## Result

Recommended default: **`run.damping = {vec(fitted)}`** (old: `{vec(OLD)}`; unrounded fit
`{vec([float(f'{x:.4g}') for x in raw])}`). d_vx, d_wy, d_wz are not identifiable in the 2D coupled
model and keep their old values.

## The fits

Free decays of the 2a box, mid-canal: heave released {LIFT * 1e3:g} mm above z_eq, upright; roll at
z_eq with heel {BETA:g} rad. Residual: RMS over t = 0..{td:g} s of the normalised motion (heave
zeta = (z − z_settled)/(z(0) − z_settled), z_settled = z_eq + {RISE * 1e3:.2f} mm in the closed canal
(coupled), z_eq (hydrostatic, flat level); roll phi/beta). "hull at equilibrium" is the residual of a
hull that does not move at all (zeta = 0), the scale of the residuals. Period and envelope rate from
the extrema of the normalised motion; "envelope-equivalent" = 2 m alpha (heave) or 2 I alpha (roll),
the linear damping that would give the hydrostatic hull the coupled envelope's decay rate (shown, not used).

| mode | coefficient | old | LS fit | RMS old | RMS fit | RMS hull at equilibrium | period coupled [s] | period hydrostatic [s] | envelope rate coupled [1/s] | envelope-equivalent |
|---|---|---|---|---|---|---|---|---|---|---|
{fit_rows}
| sway (2a launch) | d_vy | {OLD[1]:g} | {d_vy:.4g} | {rows[('2a', 'hydrostatic old')]['RMS y_G − coupled, free [mm]']} mm (old vector) | {r_vy * 1e3:.1f} mm | – | – | – | – | – |

Sway: RMS of y_G(t) of the hydrostatic 2a launch against the coupled one over t = {t_cl:.3f} (coupled
contact loss) .. {c2a['t'][-1]:.3f} s, with d_vz and d_wx at their fits above (unrounded), the other
coefficients old.

Figures: `figures/damping_fit_decays.png` (decays and residual curves), `figures/damping_fit_sway.png`,
`figures/damping_fit_2a.png`, `figures/damping_fit_8a.png` (y_G, z_G, heel: coupled, hydrostatic old,
hydrostatic fitted).

## Cases 2a and 8a side by side (t_end {args.t_end:g} s)

Heel and y_G, z_G in the thesis frame (`phi_G_thesis`, `y_G_thesis`); "free" = phase 3 (the least
chine–quay distance is the quay-side chine's y from the quay edge, negative while it is still over the
quay's toe, so it is set at contact loss, as in `launch_cases_2d.md`); the RMS rows
compare with the coupled run from its contact loss to its end (a hydrostatic run that stopped early
is held at its last value). The unrounded fit gives {raw_line}.

{table}

Each coefficient's share (the fitted vector with one coefficient back at its old value; RMS against
the coupled run from its contact loss, as above):

| case | damping | vector | contact lost [s] | heel max (t) | heel min (t) | max y_G [m] | RMS y_G [mm] | RMS z_G [mm] | RMS heel [rad] | verdict |
|---|---|---|---|---|---|---|---|---|---|---|
{chr(10).join(variants)}

## Commands

Coupled free decays (the hydrostatic ones the same with `run.model=hydrostatic` and `--set run.damping=[...]`):

```
sidelaunch run 2a --set run.model=coupled --set initial.start=free --set run.t_end={td:g} --set 'initial.G=[{Y_MID:g},{Z_EQ + LIFT:.6f}]' --set initial.beta=0
sidelaunch run 2a --set run.model=coupled --set initial.start=free --set run.t_end={td:g} --set 'initial.G=[{Y_MID:g},{Z_EQ:.6f}]' --set initial.beta={BETA:g}
sidelaunch run 2a --set run.model=coupled --set run.t_end={args.t_end:g}
sidelaunch run 8a --set run.model=coupled --set run.t_end={args.t_end:g}
sidelaunch run 2a --set 'run.damping={vec(fitted)}' --set run.t_end={args.t_end:g}
sidelaunch run 8a --set 'run.damping={vec(fitted)}' --set run.t_end={args.t_end:g}
```
"""
    with open(md_path, "w") as f:
        f.write(md + keep)
    print(f"wrote {md_path}")
    if not args.work:
        shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
