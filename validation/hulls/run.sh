#!/usr/bin/env bash
# Real hulls (issue 14): the hull forms' and meshes' exactness, convergence and continuity (the
# tests' printed figures), the hydrostatics of 2a (box) and 2b (the ship estimate), and the 2b
# launch with the ship estimate in the hydrostatic model; with --coupled also the coupled 3D
# 40 x 100 x 40 launch of 2b (about 12 minutes on 2 cores). Usage: validation/hulls/run.sh [BUILD] [--coupled]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
[[ "${1:-}" == --* ]] && BUILD="$ROOT/build/release"
OUT="$ROOT/out/validation/hulls"
mkdir -p "$OUT"
export OMP_WAIT_POLICY=passive
"$BUILD/tests/geometry/test_geometry" --gtest_filter='HullForms*:Hydrostatics*:MeshHull*'
"$BUILD/tests/solver/test_solver" --gtest_filter='SectionHull*:MeshHull*'
"$BUILD/tests/motion/test_motion" --gtest_filter='Wind.AnyHull*'
"$BUILD/sidelaunch" hydrostatics 2a --out "$OUT/2a"
"$BUILD/sidelaunch" hydrostatics 2b --out "$OUT/2b"
"$BUILD/sidelaunch" run 2b --out "$OUT/2b_hydrostatic"
if [[ " $* " == *" --coupled "* ]]; then
  "$BUILD/sidelaunch" run 2b --set run.model=coupled --set grid.nx=40 --set grid.ny=100 --set grid.nz=40 --out "$OUT/2b_coupled_3d"
fi
echo "hulls: PASS"
