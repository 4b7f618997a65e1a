#!/bin/sh
# Lid-driven cavity vs Ghia, Ghia & Shin (1982): Re = 100 (64², stretched 48², 128²) and
# Re = 1000 (128²). Builds test_solver (Release) and runs the four cases; exit 0 iff all pass.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build="$root/build/validation"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target test_solver -j"${JOBS:-2}" >/dev/null
"$build/tests/solver/test_solver" --gtest_also_run_disabled_tests \
  --gtest_filter='FlowCavity.Re100Grid64:FlowCavity.Re100Stretched48:FlowCavity.HeavyRe100Grid128:FlowCavity.SlowRe1000Grid128' \
  | tee "$build/cavity.log" | grep -E 'cavity Re|max \||OK|FAILED'
if grep -q FAILED "$build/cavity.log"; then echo "cavity validation: FAIL"; exit 1; fi
echo "cavity validation: PASS"
