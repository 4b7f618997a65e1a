#!/usr/bin/python3
"""Communication model of MG-PCG across MPI ranks (issue "MPI slab decomposition", must-show 3).

From the grid, the rank count and the multigrid's rules (solver/pressure/mgpcg.cpp: semi-
coarsening with the anisotropy limit, a level stays a slab level while every rank's children
pairs along x are its own and it keeps two planes, the first that cannot is gathered onto rank 0)
this counts, per solve and per rank, the halo messages and their bytes, the collective calls and
the bytes gathered to and scattered from rank 0, exactly as Comm's traffic counters count them
(bench_mpi_poisson prints those: `--check OUTPUT` compares). Then a time model

    T(R) = T_fine / R + T_whole + n_msg * alpha + bytes / beta + n_coll * alpha * ceil(log2 R)

with T_fine and T_whole the measured one-rank time split by the work on the slab levels and on
the gathered ones (their cell visits), predicts strong scaling (the grid fixed) and weak scaling
(x planes per rank fixed) for a stated network.

Usage: benchmarks/mpi_model.py --grid 80x200x80 --h 0.06,0.005,0.005 --iterations 6 --t1 0.267
       [--ranks 1,2,4,...] [--alpha 2e-6] [--beta 10e9] [--check bench_output.txt]
"""
import argparse
import math
import re
import sys


def slab_bounds(nx, ranks):
    """solver/comm.cpp's slab_bounds: balanced, aligned to 16, 8, 4 or 2 planes when that costs
    no slab more than the plain balance's largest or 10 % over the mean."""
    def split(align):
        units = nx // align
        base, extra = divmod(units, ranks)
        b = [0]
        for r in range(ranks):
            b.append(b[-1] + align * (base + (1 if r < extra else 0)))
        b[-1] = nx
        return b
    limit = max((nx + ranks - 1) // ranks, 1.1 * nx / ranks)
    for align in (16, 8, 4, 2):
        if nx // align < ranks:
            continue
        b = split(align)
        if max(b[r + 1] - b[r] for r in range(ranks)) <= limit:
            return b
    return split(1)


def hierarchy(n, h, ranks, periodic_x=False, coarsest=3000, limit=1.5):
    """Levels as dicts: n (whole counts), bounds (slab levels) or None, kind slab|shell|whole."""
    levels = []
    bounds = slab_bounds(n[0], ranks) if ranks > 1 else None
    n, h = list(n), list(h)
    while True:
        cells = n[0] * n[1] * n[2]
        stop = cells <= coarsest
        coarsen = [0, 0, 0]
        if not stop:
            maxh = max(h[d] for d in range(3) if n[d] >= 2)
            can = [n[d] >= 2 and (d != 0 or not periodic_x or n[d] % 2 == 0) for d in range(3)]
            coarsen = [1 if can[d] and h[d] * limit <= maxh else 0 for d in range(3)]
            if not any(coarsen):
                coarsen = [1 if can[d] else 0 for d in range(3)]
            stop = not any(coarsen)
        lev = {"n": list(n), "bounds": bounds, "kind": "slab" if bounds else "whole"}
        levels.append(lev)
        if bounds:
            own = [bounds[r + 1] - bounds[r] for r in range(ranks)]
            ok = all(o >= 2 for o in own)
            if coarsen[0]:
                ok = all(bounds[r] % 2 == 0 and (own[r] % 2 == 0 or (r == ranks - 1 and not periodic_x))
                         and (own[r] + 1) // 2 >= 2 for r in range(ranks))
            if stop or not ok:
                lev["kind"] = "shell"
                bounds = None
                if stop:
                    levels.append({"n": list(n), "bounds": None, "kind": "whole"})
                    break
                continue  # rank 0 goes on from the gathered level: the next pass is its whole copy
        if stop:
            break
        for d in range(3):
            if coarsen[d]:
                n[d] = (n[d] + 1) // 2
                h[d] *= 2
        if bounds and coarsen[0]:
            bounds = [b // 2 for b in bounds[:-1]] + [n[0]]
    return levels


def count(levels, ranks, iterations, periodic_x=False, gamma=2, pre=2, post=2):
    """Per rank r: halo messages, halo bytes, collectives, gather/scatter bytes (rank 0: scatter)."""
    # the hierarchy as one rank sees it: a shell and its gathered copy are one level (depth)
    seq = []
    for lv in levels:
        if seq and seq[-1]["kind"] == "shell" and lv["kind"] == "whole" and lv["n"] == seq[-1]["n"] and "merged" not in seq[-1]:
            seq[-1]["merged"] = True
            continue
        seq.append(dict(lv))
    nlev = len(seq)
    # visits per cycle (zero-guess, nonzero-guess) of each depth: gamma coarse cycles, 1 to the coarsest
    visits = [(1, 0)]
    for d in range(1, nlev):
        z, nz = visits[-1]
        g = 1 if d == nlev - 1 else gamma
        visits.append((z + nz, (z + nz) * (g - 1)))
    # halo exchanges of a level visit: zero-guess: pre sweeps 1 + 2 (pre - 1), restrict 1, post 2 post
    ex_zero = 1 + 2 * (pre - 1) + 1 + 2 * post
    ex_warm = 2 * pre + 1 + 2 * post
    cycles = iterations  # one preconditioner application per iteration (the last one stops before)
    out = []
    for r in range(ranks):
        msgs = bytes_ = coll = gath = 0
        for d, lv in enumerate(seq):
            if lv["kind"] == "whole" or ranks == 1:
                continue
            b = lv["bounds"]
            own = b[r + 1] - b[r]
            rows = (lv["n"][1] + 2) * (lv["n"][2] + 2)
            neigh = (1 if (r > 0 or periodic_x) else 0) + (1 if (r < ranks - 1 or periodic_x) else 0)
            z, w = visits[d]
            if lv["kind"] == "shell":
                # gather b (and x on a warm visit), scatter x: collectives; rank 0 scatters, the others gather
                coll += cycles * (2 * z + 3 * w)
                if r == 0:
                    gath += cycles * (z + w) * (b[-1] - own) * rows * 8
                else:
                    gath += cycles * (z + 2 * w) * own * rows * 8
                continue
            ex = cycles * (z * ex_zero + w * ex_warm)
            if d == 0:
                ex += 2 + iterations  # CG: p before the first and the true residual, d per iteration
            msgs += ex * neigh
            bytes_ += ex * neigh * rows * 8
        if ranks > 1:
            # CG sums (Comm::sum_planes, an all-gather each): |b|, r0, r.z, then d.Ad and r.r per
            # iteration, r.z per preconditioned iteration, the true residual
            coll += 3 + 2 * iterations + (iterations - 1) + 1
            own0 = seq[0]["bounds"][r + 1] - seq[0]["bounds"][r]
            sums = 3 + 2 * iterations + (iterations - 1) + 1
            bytes_ += 0
            gath += sums * own0 * 8
        out.append({"messages": msgs, "halo_bytes": bytes_, "collectives": coll, "gather_bytes": gath})
    return seq, visits, out


def work(seq, visits, iterations, pre=2, post=2):
    """Cell visits (sweeps, restriction, prolongation) on the slab levels and on the gathered ones."""
    slab = whole = 0.0
    for d, lv in enumerate(seq):
        z, w = visits[d]
        cells = lv["n"][0] * lv["n"][1] * lv["n"][2]
        per = (z + w) * (pre + post + 2) * cells
        if d == 0:
            per += 4 * cells  # the CG passes
        if lv["kind"] == "slab":
            slab += per
        else:
            whole += per
    return slab * iterations, whole * iterations


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grid", default="80x200x80")
    ap.add_argument("--h", default="0.06,0.005,0.005", help="cell sizes hx,hy,hz")
    ap.add_argument("--iterations", type=int, default=6)
    ap.add_argument("--t1", type=float, default=0.267, help="measured one-rank setup + solve time (s)")
    ap.add_argument("--ranks", default="1,2,4,8,16,32,64")
    ap.add_argument("--alpha", type=float, default=2e-6, help="network latency per message (s)")
    ap.add_argument("--beta", type=float, default=10e9, help="network bandwidth per rank (B/s)")
    ap.add_argument("--check", action="append", default=[], help="bench_mpi_poisson output to compare the counts with")
    a = ap.parse_args()
    n = [int(v) for v in a.grid.split("x")]
    h = [float(v) for v in a.h.split(",")]

    for path in a.check:
        text = open(path).read()
        m = re.search(r"ranks (\d+) x", text)
        R = int(m.group(1))
        it = int(re.search(r"(\d+) iterations", text).group(1))
        gm = re.search(r"on the (\d+)x(\d+)x(\d+) ", text)
        gn = [int(gm.group(i)) for i in (1, 2, 3)]
        seq, visits, cnt = count(hierarchy(gn, h, R), R, it)
        for r, c in enumerate(cnt):
            mm = re.search(r"rank %d: (\d+) messages, (\d+) collectives, ([0-9.]+) MB" % r, text)
            meas = (int(mm.group(1)), int(mm.group(2)), float(mm.group(3)))
            model = (c["messages"], c["collectives"], (c["halo_bytes"] + c["gather_bytes"]) * 1e-6)
            ok = meas[0] == model[0] and meas[1] == model[1] and abs(meas[2] - model[2]) < 0.0015
            print("check %s rank %d: measured %d messages, %d collectives, %.3f MB; model %d, %d, %.3f MB: %s"
                  % (path, r, *meas, *model, "agree" if ok else "DIFFER"))
            if not ok:
                sys.exit(1)

    print("network: latency %.1f us, bandwidth %.1f GB/s per rank; one-rank time %.3f s (%s, %d iterations)"
          % (a.alpha * 1e6, a.beta * 1e-9, a.t1, a.grid, a.iterations))
    seq1, vis1, _ = count(hierarchy(n, h, 1), 1, a.iterations)
    slab1, whole1 = work(seq1, vis1, a.iterations)
    t_cell = a.t1 / (slab1 + whole1)

    def predict(nn, R):
        seq, visits, cnt = count(hierarchy(nn, h, R), R, a.iterations)
        slab, whole = work(seq, visits, a.iterations)
        worst = max(cnt, key=lambda c: c["messages"] + c["collectives"])
        comm = ((worst["messages"]) * a.alpha + (worst["halo_bytes"] + worst["gather_bytes"]) / a.beta
                + worst["collectives"] * a.alpha * max(1, math.ceil(math.log2(R))) if R > 1 else 0.0)
        t = t_cell * (slab / R + whole) + comm
        kinds = "".join(lv["kind"][0] for lv in seq)
        return t, comm, kinds

    print("\nstrong scaling, %s (slab levels s, the gathered level g/w):" % a.grid)
    print("%6s %10s %10s %9s %11s  %s" % ("ranks", "time_s", "comm_s", "speedup", "efficiency", "levels"))
    t1 = None
    for R in [int(v) for v in a.ranks.split(",")]:
        if R > n[0]:
            print("%6d  (more ranks than x planes: not possible)" % R)
            continue
        t, c, kinds = predict(n, R)
        t1 = t1 or t
        print("%6d %10.4f %10.4f %9.2f %10.0f%%  %s" % (R, t, c, t1 / t, 100 * t1 / t / R, kinds))
    print("\nweak scaling, %d x planes per rank (%s cells per rank):" % (n[0], "x".join(map(str, n))))
    print("%6s %14s %10s %10s %11s" % ("ranks", "grid", "time_s", "comm_s", "efficiency"))
    tw = None
    for R in [int(v) for v in a.ranks.split(",")]:
        nn = [n[0] * R, n[1], n[2]]
        t, c, _ = predict(nn, R)
        tw = tw or t
        print("%6d %14s %10.4f %10.4f %10.0f%%" % (R, "x".join(map(str, nn)), t, c, 100 * tw / t))


if __name__ == "__main__":
    main()
