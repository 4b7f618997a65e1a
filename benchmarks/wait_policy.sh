#!/usr/bin/env bash
# OpenMP wait policy on a shared machine: wall time of the 2D dam break a/20 to T = 0.93
# (bench_dam_break front mode) with OMP_WAIT_POLICY = passive (sidelaunch's default) and active,
# 1 and 2 threads, on an idle machine and with one other busy process (a shell spin loop) taking a
# core, best of REPS runs each (alternating). Usage: benchmarks/wait_policy.sh [BUILD=build/release] [REPS=3]
#
# Measured 2026-12-15 (AMD EPYC VM, 2 vCPUs), wall s, 2D dam break; "busy" = one spin loop beside:
#   a/20 to T = 0.93   1 thr   2 thr passive   2 thr active   2 thr GOMP_SPINCOUNT=1e4
#     idle             0.48    0.65-0.78       0.37-0.46      0.35
#     busy             0.50    0.63-0.75       0.73-1.03      1.5-1.8
#   a/40 to T = 0.5
#     idle             1.95    1.87            1.26           1.27 (3e4)
#     busy             2.0-2.9 2.9-3.1         4.5-5.1        14.6-20.2 (3e4)
# Spinning threads collapse under load (up to 10x at a/40 with a spin count of 3e4); passive
# waiting never does, and costs the 2-thread gain on an idle machine for these small 2D grids
# (thread wake-up per parallel region). sidelaunch defaults to passive; set
# OMP_WAIT_POLICY=active on a machine of your own.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
REPS="${2:-3}"
BENCH="$BUILD/benchmarks/bench_dam_break"
tmp="$(mktemp -d)"
trap 'kill $spin 2>/dev/null || true; rm -rf "$tmp"' EXIT
spin=""
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
run() {  # policy threads -> wall seconds
  local s e
  s=$(date +%s.%N)
  OMP_WAIT_POLICY="$1" OMP_NUM_THREADS="$2" "$BENCH" front 20 0.93 "$tmp/front.csv" mgpcg >/dev/null
  e=$(date +%s.%N)
  awk -v a="$s" -v b="$e" 'BEGIN { printf "%.3f\n", b - a }'
}
best() { sort -g | head -1; }
for load in idle busy; do
  if [ "$load" = busy ]; then (while :; do :; done) & spin=$!; fi
  for cfg in "passive 1" "passive 2" "active 1" "active 2"; do : > "$tmp/$load-${cfg// /-}"; done
  for r in $(seq "$REPS"); do
    for cfg in "passive 1" "passive 2" "active 1" "active 2"; do
      run $cfg >> "$tmp/$load-${cfg// /-}"
    done
  done
  for cfg in "passive 1" "passive 2" "active 1" "active 2"; do
    f="$tmp/$load-${cfg// /-}"
    printf "%-5s %-8s threads %s  best %6.2f s   runs %s\n" "$load" ${cfg} "$(best < "$f")" "$(tr '\n' ' ' < "$f")"
  done
  if [ -n "$spin" ]; then kill "$spin"; wait "$spin" 2>/dev/null || true; spin=""; fi
done
