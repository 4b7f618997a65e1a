#!/usr/bin/env bash
# Issue 11 must-shows 1, 2, 3 and 6 at full size: geometric conservation under 500 random rigid
# steps (2D, 3D), the floating 2a box at rest (2D 160x60, 3D 40x100x40, upright and heeled),
# added mass of a 64-/128-gon and a square (R/h = 10, 20; tank 40 R), volume through a violent
# heave (2D, 3D); then the forced heave of the 2a box through `sidelaunch run` with its force
# plotted raw and median-filtered (out/validation/moving_body/forced_heave.png).
# Usage: validation/moving_body/run.sh [build-dir]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$(realpath "${1:-$ROOT/build/release}")"
OUT="$ROOT/out/validation/moving_body"
mkdir -p "$OUT"
"$BUILD/tests/solver/test_solver" --gtest_filter='MovingBody*' | tee "$OUT/tests.log" | grep -E '^(2D|3D|floating|added|violent)|OK|FAILED'
cd "$OUT"
cat > forced_heave.toml <<TOML
[run]
model = "forced"
t_end = 4.0
[canal]
walls = "free_slip"
[grid]
nx = 1
ny = 150
nz = 48
[forced]
amplitude = [0, 0, 0.01, 0, 0, 0]
period = [1, 1, 1, 1, 1, 1]
ramp = 0.5
fit_skip = 1
[absorb]
y = [0.4, 0.4]
[numerics]
pressure_filter = true
[output]
interval = 0.5
TOML
"$BUILD/sidelaunch" run forced_heave.toml --out "$OUT" | tee forced_heave.log
/usr/bin/python3 "$ROOT/validation/moving_body/plot_forced.py" "$OUT/forced_heave.csv" "$OUT/forced_heave.png"
