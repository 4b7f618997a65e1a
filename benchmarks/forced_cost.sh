#!/usr/bin/env bash
# Cost of a moving hull (issue 11 must-show 7): a forced run (the 2a box heaving at its floating
# draft, amplitude 1 cm, period 1 s) against the fluid run of the same canal with the hull held
# on the slipway, per cell-step, at 2D 160x60 and 3D 40x100x40, with 1 and 2 threads; peak
# resident memory per cell of each run. Usage: benchmarks/forced_cost.sh [build-dir] [t_end]
set -euo pipefail
build=${1:-build/release}
t_end=${2:-0.3}
exe=$(realpath "$build/sidelaunch")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "sidelaunch: $exe, t_end = $t_end s, OMP_WAIT_POLICY=passive"
printf '%-10s %-8s %-7s %8s %6s %9s %12s %10s\n' grid model threads cells steps wall_s ns/cell-step B/cell
for grid in "1 160 60" "40 100 40"; do
  read -r nx ny nz <<<"$grid"
  cells=$((nx * ny * nz))
  for model in fluid forced; do
    cat >"$work/c.toml" <<TOML
[run]
model = "$model"
t_end = $t_end
[canal]
walls = "free_slip"
[grid]
nx = $nx
ny = $ny
nz = $nz
[forced]
amplitude = [0, 0, 0.01, 0, 0, 0]
period = [1, 1, 1, 1, 1, 1]
[output]
interval = $t_end
fields = ["p"]
TOML
    for threads in 1 2; do
      log="$work/log"
      ( cd "$work" && OMP_WAIT_POLICY=passive OMP_NUM_THREADS=$threads /usr/bin/time -v "$exe" run c.toml --out "$work/out" >"$log" 2>&1 )
      wall=$(grep 'Elapsed (wall' "$log" | awk '{print $NF}' | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')
      rss=$(grep 'Maximum resident' "$log" | awk '{print $NF}')
      steps=$(grep -o 'in [0-9]* steps' "$log" | awk '{print $2}')
      awk -v g="${nx}x${ny}x${nz}" -v m="$model" -v th="$threads" -v c="$cells" -v s="$steps" -v w="$wall" -v r="$rss" \
        'BEGIN { printf "%-10s %-8s %-7s %8d %6d %9.2f %12.0f %10.0f\n", g, m, th, c, s, w, w * 1e9 / (c * s), r * 1024 / c }'
    done
  done
done
