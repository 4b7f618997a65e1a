#!/usr/bin/env python3
# Writes config/presets/*.toml: Van Hooren cases 1a-12a and 1b-16b (thesis Appendix A: the
# standard values of 2a/2b and the per-case changes of the "Other test cases" table).
# Run it after changing the table below; never edit the generated files by hand.
import os
out = os.path.dirname(os.path.abspath(__file__))
base = {
 'a': dict(l_v=1.76, b_v=0.47, h_v=0.228, IG=0.0, JG=0.0, KG=0.162, m=47.8, i_x=0.170, b_s=0.47, h_s=0.032),
 'b': dict(l_v=2.85, b_v=0.472, h_v=0.228, IG=0.0, JG=0.0, KG=0.164, m=48.8, i_x=0.191, b_s=0.472, h_s=0.032),
}
canal = dict(l_c=8.5, b_c=1.5, h_lc=0.246, h_rc=0.246, b_lwt=0.0, h_lwt=0.0, b_rwt=0.0, h_rwt=0.0, h_w=0.24,
             b_lk=0.3, h_lk=0.021, b_rk=0.0, h_rk=0.0, b_rkt=0.0, h_rkt=0.0)
star = dict(m=58.8, KG=0.156, i_x=0.18)
# The estimate of the Flynderborg model's form for the 'b' cases (see the comment written into them).
SHIP_ESTIMATE = {'T': '0.16', 'C_B': '0.7', 'C_M': '0.98', 'midbody': '0.25', 'lcb': '0.0', 'stations': '31',
                 'section_points': '7'}
# The table's "hlc" of 7a (0.042 m), 5b (0.032 m) and 6b (0.042 m) is read as the slope height
# h_lk (standard 0.021 m), not the quay height h_lc (standard 0.246 m): as h_lc these would put the
# quay top 0.2 m below the 0.24 m water, so the hull would float off the submerged slipway at
# t = 0 and launch with no heel; every other "hlc" of the table (0.257-0.297 m) is a quay a few
# centimetres above the water. As h_lk they make the slipway steeper (0.032-0.042 m over
# b_lk = 0.3 m: 6-8 deg instead of 4; sleigh.alpha follows, derived from h_lk/b_lk); in all three
# the sleigh is raised to h_s = 0.042 m too, as in 4b and 8a where that is the only change.
SLOPE_NOT_QUAY = {'7a', '5b', '6b'}
cases = {
 'a': {1: dict(V=0.3), 2: {}, 3: dict(V=0.889), 4: dict(h_lc=0.288), 5: dict(h_lc=0.257), 6: dict(h_w=0.28, h_lc=0.297),
       7: dict(h_lc=0.042, h_s=0.042), 8: dict(h_s=0.042), 9: dict(KG=0.194, V=0.3), 10: dict(KG=0.194),
       11: dict(m=37.8, V=0.3), 12: dict(m=37.8)},
 'b': {1: dict(V=0.3), 2: {}, 3: dict(V=0.889), 4: dict(h_s=0.042), 5: dict(h_lc=0.032, h_s=0.042),
       6: dict(h_lc=0.042, h_s=0.042), 7: dict(h_lc=0.257), 8: dict(h_lc=0.288), 9: dict(h_lc=0.267),
       10: dict(h_w=0.28, h_lc=0.297), 11: dict(KG=0.194, V=0.3), 12: dict(KG=0.194, V=0.889), 13: dict(KG=0.194),
       14: dict(V=0.3, **star), 15: dict(V=0.6, **star), 16: dict(V=0.889, **star)},
}
def f(x): return repr(float(x))
for letter, table in cases.items():
    for num, ch in table.items():
        name = f"{num}{letter}"
        if name in SLOPE_NOT_QUAY:
            ch = {('h_lk' if k == 'h_lc' else k): x for k, x in ch.items()}
        v = dict(base[letter]); v.update({k: ch[k] for k in ch if k in v})
        c = dict(canal); c.update({k: ch[k] for k in ch if k in c})
        V = ch.get('V', 0.6)
        vessel = "box" if letter == 'a' else "Flynderborg model"
        changes = ", ".join(f"{k} = {ch[k]}" for k in ch) or "the standard case"
        L = []
        L.append(f"# Van Hooren case {name}: {vessel}, {changes} (thesis Appendix A)")
        L.append(f"# Standard values of case 2{letter} (Tables A.1/A.2, Figure A.2), changed: {changes}.")
        if letter == 'b':
            L.append("# The hull is an ESTIMATE: the thesis used a form SASTECH supplied (section 4.4), of which only the")
            L.append("# main dimensions l_v, b_v, h_v, m, KG, i_x are known (Table A.1). vessel.hull = \"ship\" builds a")
            L.append("# coaster-like form on them (geometry/hull_forms.hpp); estimated: the design draft T = 0.16 m (4 m")
            L.append("# at 1:25, draft/depth 0.7), C_B = 0.70 and C_M = 0.98 (a general-cargo coaster), a parallel middle")
            L.append("# body of 0.25 l_v and the LCB at midship. 31 sections keep the volume within 0.4 % of the form's.")
            L.append("# The flow models need a 3D grid for it, e.g. --set grid.nx=40 --set grid.ny=100 --set grid.nz=40.")
        L.append("# sleigh.h_s: the table prints 0.32 m; 0.032 m is used, since Z0 = KG + h_s = 0.194 m (2a)")
        L.append("# and 0.196 m (2b) are printed too. initial.Z0 is left to its derived default KG + h_s.")
        if name in SLOPE_NOT_QUAY:
            L.append(f"# canal.h_lk = {c['h_lk']} m: the table prints it as hlc, the quay height, but below the")
            L.append(f"# {c['h_w']} m water that quay would be submerged and the launch lose contact at t = 0; it is")
            L.append("# the slope height h_lk (standard 0.021 m) raised with the sleigh (see generate.py).")
        if c['h_lc'] < c['h_w']:
            L.append(f"# canal.h_lc = {c['h_lc']} m as printed in the thesis' table: it lies below the water")
            L.append("# (h_w = %s m), so the left quay is submerged; probably a transcription error." % c['h_w'])
        if c['h_rc'] < c['h_w']:
            L.append(f"# The raised water (h_w = {c['h_w']} m) stands above the right quay (h_rc = {c['h_rc']} m, not")
            L.append("# changed in the table); with the default domain (grid.y_hi = canal.b_c) that side is the domain wall.")
        if set(star) <= set(ch):
            L.append("# Cases 14b-16b: m = 58.8 kg, KG = 0.156 m and i_x = 0.18 m.")
        L.append("")
        L.append("[run]")
        L.append('model = "hydrostatic"')
        L.append("t_end = 3.0")
        L.append(f'title = "Van Hooren {name}"')
        L.append("")
        L.append("[vessel]")
        L.append('hull = "box"' if letter == 'a' else 'hull = "ship"')
        for k in ['l_v', 'b_v', 'h_v', 'm', 'KG', 'IG', 'JG', 'i_x']:
            L.append(f"{k} = {f(v[k])}")
        if letter == 'b':
            for k, x in SHIP_ESTIMATE.items():
                L.append(f"{k} = {x}")
        L.append("")
        L.append("[sleigh]")
        L.append(f"b_s = {f(v['b_s'])}")
        L.append(f"h_s = {f(v['h_s'])}")
        L.append(f"V = {f(V)}")
        L.append('mode = "constant-speed"')
        L.append("mu_M = 0.0")
        L.append("")
        L.append("[canal]")
        for k in ['l_c','b_c','h_lc','h_rc','b_lwt','h_lwt','b_rwt','h_rwt','h_w','b_lk','h_lk','b_rk','h_rk','b_rkt','h_rkt']:
            L.append(f"{k} = {f(c[k])}")
        L.append("")
        L.append("[initial]")
        L.append("Y0 = 0.0")
        L.append("beta = 0.0")
        L.append("")
        L.append("[grid]  # the thesis' 2D grid (section 4.2): 160 x 60 cells")
        L.append("nx = 1")
        L.append("ny = 160")
        L.append("nz = 60")
        L.append("")
        L.append("[output]")
        L.append("interval = 0.05")
        open(os.path.join(out, name + ".toml"), "w").write("\n".join(L) + "\n")
print("ok")
