#!/usr/bin/env bash
# Cost of the coupled model (issue 12 must-show 6): case 2a with run.model = "coupled" on the
# thesis' grids (2D 160x60; 3D 30x80x30, 40x100x40, 50x120x50) with 1 and 2 threads, to t_end.
# Per run: steps, wall time, time per step, ns per cell-step, coupling iterations and pressure
# solves and iterations per step (mean, from the time series), the peak resident memory per cell,
# the part of that peak which is code and libraries mapped from files (code_MB) and the rest per
# cell, and under each run the flow's time per step and its phases' shares (the CLI's end line).
# Usage: benchmarks/coupled_cost.sh [build-dir] [t_end] [grids...]   grids as nx:ny:nz
#   e.g. benchmarks/coupled_cost.sh build/release 3.0 1:160:60 40:100:40
#
# Memory measured 2026-12-24 23:35-00:05 UTC at f7fcee5 (0.4 s) and 88b064d (3 s, 2 threads), same VM.
# This day the VM ran about 1.7x slower than in the tables below with the same code (2D 2a
# coupled to 3 s, 1 thread: 8.2 s against 4.8 s), and the 0.4-s run shared it with a build: its
# times are not comparable and are not given; iterations per step are those below to the digit.
#   grid        B/cell 0.4 s  B/cell 3 s  code MB  B/cell less code (3 s)
#   30x80x30    397           400         10.7     244
#   40x100x40   283           287         10.8     217
#   50x120x50   238           240         10.8     203
#   peak memory fit over the 3D runs: 15.2 MB fixed (11.0 MB of it code and libraries) + 188 B per
#   cell at 0.4 s; 15.4 MB + 190 B per cell at 3 s: within 250 B per cell from about 250000 cells on.
# f7fcee5: wrench_sensitivity keeps p0 only on the unknowns and the ghost layer (a whole-grid copy,
# 1.44 MB at 40x100x40, had been the peak's largest temporary): 40x100x40 to 3 s 298 -> 293 B/cell.
# b90a687, 88b064d: the launch's samples, the checkpoint's time-series rows and the probes' series
# are no longer kept for the whole run (293 -> 287), so the peak no longer grows with the steps
# (0.4 s and 3 s within 4 B/cell). What remains per cell (heaptrack at 40x100x40, 34.4 MB of heap at
# the peak): FlowState 7 fields (u, v, w, p, and the predicted u, v, w) 10.1 MB, PoissonOperator
# (cx, cy, cz, d, active) 5.9, Apertures (F_b, A_x, A_y, A_z, label) 5.9, Vof (F_s, c, plane index,
# label) 3.8, right-hand side and pressure-cell labels 1.6, multigrid levels 2.1, face masks 0.5;
# fixed: HDF5 1.1, CHOLMOD 0.6, the final snapshot's deflate buffers 0.7. The 30x80x30 grid
# cannot meet 250 B/cell in total: its budget, 18.0 MB, is less than the 11 MB of mapped code and
# libraries plus the 13.5 MB its 188 B/cell of fields take.
#
# Measured 2026-12-24 20:55 UTC at 6f8fab9 (AMD EPYC VM, 2 vCPUs, otherwise idle, passive wait), to 0.4 s:
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell  code MB  B/cell less code
#   1x160x60    1    197    4.26     444           2.39      3.66       12.1        2045    10.6     884
#   1x160x60    2    197    6.04     629                                             2058    10.7     894
#   30x80x30    1    138    29.35    408           2.61      4.43       11.9        418     10.7     261
#   30x80x30    2    138    27.90    387                                             416     10.7     260
#   40x100x40   1    176    62.95    393           2.48      4.18       12.7        294     10.7     224
#   40x100x40   2    176    56.08    350                                             294     10.7     224
#   50x120x50   1    191    123.46   412           2.46      4.05       13.1        245     10.7     208
#   50x120x50   2    191    100.52   335                                             245     10.6     208
# Flow phases of a 3D step (40x100x40, 1 thread): solve 46 %, advect 18 %, momentum 10 %,
# operator 9 %, setup 3 %, labels 3 %, place 2 %, correct 4 %, extrapolate 4 %, wrench 2 %.
# 6f8fab9: HDF5 evicts a closed object's metadata (its chunk B-tree nodes are 17.7 KiB in memory
# each): 40x100x40 304 -> 294, 30x80x30 442 -> 418 B/cell here, and a run's memory no longer grows
# with its snapshots. The numerics are those of bc04429 (same iterations). 1-thread cost per
# cell-step within -2.8 %/+2.0 % of the mean over the three 3D grids. Still over 250 B/cell:
# 30x80x30 and 40x100x40, from the 10.7 MB of code and libraries resident (code_MB: 149 and 70
# B/cell of them) and ~4 MB of fixed heap (HDF5 1.1 MB, the snapshot's chunk buffers 1.8 MB).
#
# Measured 2026-12-24 17:54-18:10 UTC at bc04429 (AMD EPYC VM, 2 vCPUs, otherwise idle, passive wait):
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    197    4.21     439           2.39      3.66       12.1        2235   (t_end 0.4)
#   1x160x60    2    197    4.62     481                                             2229
#   30x80x30    1    138    29.3     407           2.61      4.43       11.9        444
#   30x80x30    2    138    25.4     352                                             442
#   40x100x40   1    176    62.6     391           2.48      4.18       12.7        304
#   40x100x40   2    176    55.3     346                                             306
#   50x120x50   1    191    119.3    398           2.46      4.05       13.1        251
#   50x120x50   2    191    99.0     330                                             250
#   1x160x60    1    999    4.82                                                    (t_end 3: 4.80-4.88 s, five runs)
#   1x160x60    2    999    5.92                                                    (t_end 3: 5.92 s)
#   40x100x40   1    798    80.3-83.5                    2.98      4.30       17.9    309-310  (t_end 3: 64.1 and 66.6 s)
#   40x100x40   2    798    66.5-74.9                                              310-315  (t_end 3: 53.1, 57.1, 59.8 s)
# 9ac813d, bc04429, bitwise the same (the 2a coupled CSVs cmp-equal in 2D, also with the pressure
# filter, and in 3D with 1 and 2 threads): the multigrid's kernels skip the rows (3D) and planes
# without an active cell (the air above the canal is over half of the cells) and take the
# smoother's work slabs (round-robin planes moved cache lines between the cores); a level goes to
# a team by its work, not its cells (the 40000-cell second level of 40x100x40 is serial: its
# 2-thread sweeps took as long as one thread's); in 2D the x terms of the stencil, 0 * x, are left
# out. Against a051ab1 in the same hour, best of alternating pairs: 40x100x40 to 0.25 s 7.05 ->
# 6.10 s (1 thread), 6.52 -> 5.27 s (2 threads); 2D to 3 s 5.45 -> 4.80 s. Goals met: 2D 160x60
# in <= 5 s; 40x100x40 to 3 s in <= 60 s on 2 cores (three runs 53-60 s: the margin is this VM's
# hour-to-hour drift); cost per cell-step within 15 % of the mean over the three 3D grids
# (1 thread; -1.9 %/+2.1 %). Not met: 250 B/cell on 30x80x30 and 40x100x40: a fixed ~15 MB (11 MB of mapped code
# and libraries, 3 MB of HDF5's own blocks) over 72000 and 160000 cells; the per-cell part is
# about 210 B (50x120x50: 251).
# In the late, free-floating part of the 3D run (perf, 2 threads) the second thread is busy 35 %
# of the samples to the first's 65 %: serial are the multigrid levels below the second (12 %),
# the hull's clipping and wrench (4 %), solve_pockets (1 %); the futex wake-ups of the passive
# wait take 10 % (219 parallel regions and 282 barriers a step).
#
# Measured 2026-12-24 15:00 UTC at 004599c (AMD EPYC VM, 2 vCPUs, otherwise idle, passive wait):
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    999    5.57     580           2.84      3.95       16.8        2265   (t_end 3: 5.56 s)
#   1x160x60    2    999    7.45     776                                             (t_end 3: 7.44 s)
#   30x80x30    1    138    34.8     483           2.61      4.43       11.9        443    (t_end 0.4)
#   30x80x30    2    138    36.5     506                                             443
#   40x100x40   1    176    78.1     488           2.48      4.18       12.7        304
#   40x100x40   2    176    72.3     452                                             304
#   50x120x50   1    191    154.9    516           2.46      4.05       13.1        251
#   50x120x50   2    191    125.5    418                                             250
#   40x100x40   1    798    97.7     611           2.98      4.30       17.9        310    (t_end 3: 78.0 s)
#   40x100x40   2    798    98.0     612                                             308    (t_end 3: 78.2 s)
#   40x100x40   2    798    85.8     536     (a second run at 16:07 UTC; 1 thread 79.5 s)  313    (t_end 3: 68.5 s)
# 6ab0ddb..004599c, every change bitwise the same (the 2a coupled CSVs cmp-equal in 2D and 3D):
# the VOF kernels reach their stencils by strides (reconstruct 5.5 -> 2.7 % of a 3D step),
# solve_pockets searches by strides, the coupled step's later hull wrenches integrate the wet
# polygons of its first instead of clipping the cells again, and the momentum predictor, the
# pressure assembly and to_advective_form share the k-planes by their wet faces or unknowns (a
# static split gave the first thread all of the water). Against 71da34c in the same hour, best
# of alternating pairs: 2D to 3 s 5.93 -> 5.56 s; 40x100x40 to 0.4 s 14.69 -> 13.04 s (1 thread),
# 14.09 -> 12.67 s (2 threads). 1-thread cost per cell-step within -2.6 %/+4.1 % of the mean over
# the three 3D grids. Goals not met: 2D 5 s; 3D 40x100x40 to 3 s 60 s (two threads gain 7-19 %
# to 0.4 s and 0-14 % over the whole run on this VM, whose second vCPU's speed varies: the same
# binary took 7.0 and 8.9 s for one 2-thread run to 0.3 s within the hour); 250 B/cell on the
# two smaller grids (the fixed 19 MB of code, libraries and HDF5).
#
# Measured 2026-12-24 12:00 UTC at 76aeb30 (AMD EPYC VM, 2 vCPUs, otherwise idle, passive wait):
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    999    5.88     612           2.84      3.95       16.8        2280   (t_end 3: 5.87 s)
#   1x160x60    2    999    7.34     764                                             (t_end 3: 7.33 s)
#   30x80x30    1    138    37.3     518           2.61      4.43       11.9        444    (t_end 0.4)
#   30x80x30    2    138    40.3     560                                             443
#   40x100x40   1    176    83.6     523           2.48      4.18       12.7        304
#   40x100x40   2    176    79.5     497                                             303
#   50x120x50   1    191    165.2    551           2.46      4.05       13.1        250
#   50x120x50   2    191    139.2    464                                             249
#   40x100x40   1    799    103.1    644           2.98      4.30                    302    (t_end 3: 82.4 s)
#   40x100x40   2    799    99.2     (passive, the default)                          302    (t_end 3: 79.3 s)
# ff9b2a1: the added-mass estimate takes Broyden's secant update from each step's evaluations
# (2D coupling iterations 3.18 -> 2.84 per step, MG iterations 18.1 -> 16.8; 3D to 3 s 3.33 ->
# 2.98, and 843 -> 799 steps on the changed path). 7dc1dc0, 76aeb30: the multigrid keeps levels
# under 32768 cells (was 4096) on one thread, which the passive wait's ~15 us a region made
# slower on two (2D with 2 threads 11.6 -> 7.3 s, 50x120x50 2 threads 8.4 -> 7.8 s to 0.2 s),
# and a run takes one thread per 100000 cells by default (was 150000).
# One thread: cost per cell-step within -2.4 %/+3.8 % of the mean over the three 3D grids (to
# 0.4 s). Goals not met: 2D 5 s (5.87), 3D 40x100x40 to 3 s 60 s (79.3 s with two threads).
# In that run a perf profile by thread (perf record -D 35000 to t = 2 s) had the second thread
# asleep 38 % of the time and 13 % of all samples in the kernel (the futex wake-ups of the
# passive wait); serial on the first thread: the MG levels under 32768 cells, the hull wrench's
# clipping, solve_pockets and the momentum predictor (its wet faces are in the first thread's
# rows; round-robin rows moved them but did not shorten the run, nor advection's).
#
# Measured 2026-12-24 09:13 UTC at cb0d7f9 (AMD EPYC VM, 2 vCPUs, otherwise idle, passive wait):
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    1014   6.11     637           3.18      4.29       18.1        2293   (t_end 3: 6.20 s)
#   1x160x60    2    1014   11.41    1189                                             (t_end 3: 11.6 s)
#   30x80x30    1    138    38.3     532           2.70      4.51       12.3        444    (t_end 0.4)
#   30x80x30    2    138    36.4     505                                             440
#   40x100x40   1    176    82.4     515           2.53      4.23       12.8        301
#   40x100x40   2    176    83.9     525                                             303
#   50x120x50   1    191    164.6    549           2.64      4.25       13.9        250
#   50x120x50   2    191    167.8    559                                             250
#   40x100x40   1    843    110.5    691           3.33      4.65                    302    (t_end 3: 93.2 s)
#   40x100x40   2    843    97.8     (OMP_WAIT_POLICY=active)                        304    (t_end 3: 82.5 s)
# 84afa4e on the same machine the same hour: 2D to 3 s 7.10 s; 30x80x30 6.06 s, 40x100x40 16.35 s,
# 50x120x50 35.8 s (to 0.4 s, 438/302/249 B/cell); 40x100x40 to 3 s, 2 threads active, 85.5 s.
# e5e2041..cb0d7f9: the multigrid enters no OpenMP region for work it does on one thread (libgomp
# ends every region, a team of one included, with a futex system call: 450 a step in 2D, 7 % of
# the run), the coarsest level's factorisation keeps its CHOLMOD analysis while the water stays in
# the same 2x2x2 blocks (316 -> 118 analyses in 462 2D steps), singular() once per setup, and the
# pressure assembly, advection fluxes, extrapolation and Dirichlet tests walk storage indices or
# skip what cannot change (bitwise the same results). 1-thread cost per cell-step on the three
# 3D grids within -3.2 %/+3.2 % of the mean (to 0.4 s). Two threads: no gain on this VM (its
# second vCPU's speed varies by 25 % between runs; the same binary took 8.3 and 10.6 s for the
# same 3D run), and the goals (2D 5 s, 3D 40x100x40 60 s) are not met.
#
# The run before, 2026-12-24 05:40 UTC at 6d464dc:
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    1002   7.22     752           3.28      4.39       18.4        2194   (t_end 3: 7.2 s)
#   1x160x60    2    1002   12.14    1264                                             (t_end 3: 12.2 s)
#   30x80x30    1    143    45.5     632           2.71      4.55       13.1        426    (t_end 0.4)
#   30x80x30    2    143    52.4     727                                             428
#   40x100x40   1    193    97.0     606           2.65      4.33       14.0        295
#   40x100x40   2    193    79.3     495                                             297
#   50x120x50   1    191    187.1    624           2.57      4.17       13.6        247
#   50x120x50   2    191    175.1    584                                             246
# 6d464dc: the MG coarse levels hold their coefficients in float (16 B a coarse cell less), HDF5's
# string-conversion buffer is 64 KiB and its raw-data chunk cache off; the 2D CG passes walk a
# plane as one row (2D 8.0 -> 7.2 s). 1-thread cost per cell-step within -2.4 %/+1.8 % of the mean
# over the three 3D grids. 50x120x50 is within the 250 B/cell budget; 30x80x30 and 40x100x40 are
# not (about 19 MB are fixed: code and libraries 10 MB). 40x100x40 to 3 s with 2 threads and
# OMP_WAIT_POLICY=active (the fastest setting on an idle machine of one's own): 69.2 s.
#
# The run before, 2026-12-24 02:00 UTC at 7d0851d:
#   grid        thr  steps  ms/step  ns/cell-step  coupl/st  solves/st  MG it/step  B/cell
#   1x160x60    1    1003   7.95     828           3.29      4.40       18.5        2460   (t_end 3: 8.0 s)
#   1x160x60    2    1003   12.73    1326                                             (t_end 3: 12.8 s)
#   30x80x30    1    143    43.9     610           2.71      4.55       13.1        452    (t_end 0.4)
#   30x80x30    2    143    53.5     743
#   40x100x40   1    193    94.0     587           2.65      4.33       14.0        315
#   40x100x40   2    193    96.8     605
#   50x120x50   1    191    177.4    591           2.57      4.17       13.6        256
#   50x120x50   2    191    174.1    580
#   40x100x40   1    813    118.5    741           3.06      4.39       18.1        320    (t_end 3: 96.3 s, at 261970c)
#   40x100x40   2    813    117.2    733                                                   (t_end 3: 95.3 s)
# The day before (23ad27c, 2026-12-23 23:10 UTC): 3D 40x100x40 to 3 s 95.5 s (1 thread, 813 steps,
# 734 ns/cell-step, 361 B/cell), 94.5 s with 2 threads.
# One thread: cost per cell-step within -1.5 %/+2.3 % of the mean over the three 3D grids (to
# 0.4 s). Against 312c4b2 (2026-12-15): 2D 13.3 -> 8.0 s to 3 s, 3D 40x100x40 170 -> 95.5 s, from
# fewer MG-PCG iterations per step (the coupling loop's solves and the added-mass columns stop at
# a tolerance scaled to their change of b: 18.7 -> 14.0 in 3D to 0.4 s) and the simplicial
# factorisation of the MG coarsest level (2D setup 18 % -> 6 % of a step). Two threads gain
# at most 2 % here and lose on the small grids (60 % in 2D): passive waiting wakes the threads at
# every parallel region (benchmarks/wait_policy.sh), and on this VM the second vCPU's speed varies
# from run to run. So a run without --threads or OMP_NUM_THREADS takes one thread per 150000 cells
# (app/run_case.cpp); this script sets OMP_NUM_THREADS.
# B/cell is the CLI process's peak RSS (KiB x 1024) over the cells. At 7d0851d HDF5 is linked
# static (Debian's libhdf5.so pulls in libcurl and a TLS stack: 6.3 MB) and the snapshot fields are
# staged slab by slab: 40x100x40 361 -> 315, 50x120x50 283 -> 256, 30x80x30 553 -> 452 B/cell. The
# slope between 30x80x30 and 50x120x50 is 193 B per cell over 19 MB fixed (a 12.8k-cell run holds
# 23 MB: binary and libraries 10 MB, the rest heap), so the budget of 250 B/cell holds from about
# 330k cells on, not on the thesis' grids.
set -euo pipefail
build=${1:-build/release}
t_end=${2:-0.6}
shift $(( $# > 2 ? 2 : $# )) || true
grids=("$@")
[ ${#grids[@]} -eq 0 ] && grids=(1:160:60 30:80:30 40:100:40 50:120:50)
exe=$(realpath "$build/sidelaunch")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "sidelaunch: $exe, case 2a coupled, t_end = $t_end s, OMP_WAIT_POLICY=passive"
printf '%-11s %-7s %8s %6s %8s %9s %12s %8s %8s %8s %8s %8s %10s\n' grid threads cells steps wall_s ms/step ns/cell-step coupl/st solves/st pit/step B/cell code_MB B/cell-code
for grid in "${grids[@]}"; do
  IFS=: read -r nx ny nz <<<"$grid"
  cells=$((nx * ny * nz))
  for threads in 1 2; do
    log="$work/log"
    out="$work/out_${nx}_${threads}"
    ( cd "$work" && OMP_WAIT_POLICY=passive OMP_NUM_THREADS=$threads /usr/bin/time -v "$exe" run 2a --set run.model=coupled \
        --set run.t_end="$t_end" --set output.interval="$t_end" --set 'output.fields=["p"]' \
        --set grid.nx="$nx" --set grid.ny="$ny" --set grid.nz="$nz" --out "$out" >"$log" 2>&1 ) || true
    wall=$(grep 'Elapsed (wall' "$log" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
    rss=$(grep 'Maximum resident' "$log" | awk '{print $NF}')
    read -r steps ci ps pi < <(/usr/bin/python3 - "$out/2a.h5" <<'PY'
import sys, h5py
ts = h5py.File(sys.argv[1], "r")["timeseries"]
n = len(ts["t"]) - 1
m = lambda k: ts[k][1:].mean()
print(n, f"{m('coupling_iterations'):.2f}", f"{m('pressure_solves'):.2f}", f"{m('pressure_iterations'):.1f}")
PY
)
    # the code and libraries mapped from files (the run's summary: RssFile at its end), in the peak
    code=$(grep '^code_memory,' "$out/2a.summary.csv" | cut -d, -f2)
    awk -v g="${nx}x${ny}x${nz}" -v th="$threads" -v c="$cells" -v s="$steps" -v w="$wall" -v r="$rss" -v ci="$ci" -v ps="$ps" -v pi="$pi" -v code="${code:-0}" \
      'BEGIN { printf "%-11s %-7s %8d %6d %8.2f %9.2f %12.0f %8s %8s %8s %8.0f %8.1f %10.0f\n", g, th, c, s, w, 1e3 * w / s, w * 1e9 / (c * s), ci, ps, pi, r * 1024 / c, code / 1048576, (r * 1024 - code) / c }'
    [ "$nx" -gt 1 ] && [ -n "$rss" ] && echo "$cells $((rss * 1024)) ${code:-0}" >>"$work/memory"
    grep -q "run failed" "$log" && echo "  (run failed: $(grep -o 'run failed.*' "$log" | head -c 200))"
    grep -o 'per step [0-9.]* ms in the flow.*' "$log" | sed 's/^/    /' || true
  done
done
# Peak memory = fixed + per-cell x cells, least squares over the 3D runs: the per-cell part is what
# the grid costs, the fixed part the code and libraries mapped (code_MB) and the heap that does not
# grow with the grid; the cells from which the peak is within 250 B per cell.
if [ -s "$work/memory" ]; then
  awk '{ n++; x += $1; y += $2; xx += $1 * $1; xy += $1 * $2; code += $3 }
       END { if (n < 2) exit; b = (n * xy - x * y) / (n * xx - x * x); a = (y - b * x) / n;
             printf "peak memory fit over the 3D runs: %.1f MB fixed (%.1f MB of it code and libraries) + %.0f B per cell", a / 1e6, code / n / 1e6, b;
             if (b < 250) printf "; within 250 B per cell from %.0f cells on", a / (250 - b);
             printf "\n" }' "$work/memory"
fi
