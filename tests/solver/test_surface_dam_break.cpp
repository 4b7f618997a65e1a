// Dam break of Martin & Moyce (1952) on the free-surface solver (thesis 3.2.1–3.2.3): water
// volume conserved and F_s bounded at every step, the surge front against the measurements at
// the fast grid a/10 (CI), x-invariance of a 3D run, and (Slow) the a/20–a/40 validation bars.
#include "solver/surface/dam_break.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sl {
namespace {

struct Point {
  double T, Z;
};

std::vector<Point> martin_moyce() {
  std::ifstream in(std::string(SIDELAUNCH_SOURCE_DIR) + "/validation/dam_break/martin_moyce_1952_n2.csv");
  std::vector<Point> d;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || !(std::isdigit(static_cast<unsigned char>(line[0])))) continue;
    std::istringstream s(line);
    Point p{};
    char comma;
    s >> p.T >> comma >> p.Z;
    d.push_back(p);
  }
  return d;
}

// FrontRun to T_end; record Z(T); check conservation and bounds at every step.
struct FrontRun {
  std::vector<double> T, Z;
  double vol_err = 0.0, min_Fs = 0.0, max_excess = -1.0;
  int steps = 0;
};

FrontRun run(int cells_per_a, int nx, double T_end, double rel_tol = 1e-10) {
  DamBreakOptions o;
  o.cells_per_a = cells_per_a;
  o.nx = nx;
  o.rel_tol = rel_tol;
  DamBreak db(o);
  FrontRun r;
  r.T.push_back(0.0);
  r.Z.push_back(db.front(0) / o.a);
  const double V0 = db.initial_volume();
  while (r.T.back() < T_end) {
    const DamBreakSample s = db.step();
    r.T.push_back(s.T);
    r.Z.push_back(s.Z);
    r.vol_err = std::max(r.vol_err, std::abs(s.volume - V0) / V0);
    r.min_Fs = std::min(r.min_Fs, s.min_Fs);
    r.max_excess = std::max(r.max_excess, s.max_excess);
    for (int i = 1; i < nx; ++i) EXPECT_NEAR(db.front(i), db.front(0), 1e-12 * o.a);  // x-invariant in 3D
  }
  r.steps = db.steps();
  return r;
}

double interp(const FrontRun& r, double T) {
  for (std::size_t n = 1; n < r.T.size(); ++n)
    if (r.T[n] >= T) {
      const double w = (T - r.T[n - 1]) / (r.T[n] - r.T[n - 1]);
      return (1 - w) * r.Z[n - 1] + w * r.Z[n];
    }
  return r.Z.back();
}

struct Deviation {
  double rms = 0.0, max = 0.0, mean = 0.0;
};

Deviation compare(const FrontRun& r) {
  Deviation d;
  int n = 0;
  for (const Point& p : martin_moyce()) {
    if (p.T > 3.4) continue;
    const double e = interp(r, p.T) - p.Z;
    d.rms += e * e;
    d.mean += e;
    d.max = std::max(d.max, std::abs(e));
    ++n;
  }
  d.rms = std::sqrt(d.rms / n);
  d.mean /= n;
  return d;
}

TEST(SurfaceDamBreak, FastGridConservesAndFollowsData) {
  // Must-show 2 and the CI grid of must-show 3 (a/10, ~100 steps to T = 3.4).
  // Volume: the advection's fluxes are antisymmetric and its divergence terms cancel exactly,
  // so Σ F_s V changes by round-off only (issue bar 1e-10); bounds [−1e-12, F_b + 1e-12].
  // Front: established solvers run 0.25–0.30 a ahead of these data (the experiment's release
  // lags), so the deviation must be positive on average and the RMS ≤ 0.30 a (the a/20, a/40
  // bar of issue 4, applied to a/10 too).
  const FrontRun r = run(10, 1, 3.4);
  const Deviation d = compare(r);
  std::printf("dam break a/10: %d steps, volume error %.3e, min F_s %.3e, max F_s-F_b %.3e; front RMS %.3f a, max %.3f a, mean %+.3f a\n",
              r.steps, r.vol_err, r.min_Fs, r.max_excess, d.rms, d.max, d.mean);
  EXPECT_LE(r.vol_err, 1e-10);
  EXPECT_GE(r.min_Fs, -1e-12);
  EXPECT_LE(r.max_excess, 1e-12);
  EXPECT_GT(d.mean, 0.0);
  EXPECT_LE(d.rms, 0.30);
}

TEST(SurfaceDamBreak, ThreeDimensionalRunEqualsTwoDimensionalHeavy) {
  // Must-show 4: 3 cells in x (free-slip x walls), no x-dependence: the front equals the 2D one
  // to 1e-6 a at every data time (the x sweep moves nothing and the 3D Youngs stencil reduces to
  // the 2D one; only the pressure solver's round-off differs, so the solver tolerance is 1e-12).
  const FrontRun r2 = run(10, 1, 2.0, 1e-12);
  const FrontRun r3 = run(10, 3, 2.0, 1e-12);
  double worst = 0.0;
  for (const Point& p : martin_moyce()) {
    if (p.T > 2.0) continue;
    worst = std::max(worst, std::abs(interp(r3, p.T) - interp(r2, p.T)));
  }
  std::printf("dam break a/10 3D (nx=3) vs 2D: max front difference %.3e a over T <= 2 (%d / %d steps)\n", worst, r3.steps,
              r2.steps);
  EXPECT_EQ(r2.steps, r3.steps);
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(r3.vol_err, 1e-10);
}

TEST(SurfaceDamBreak, SlowValidationBars) {
  // Must-show 3 at a/20 and a/40 (minutes): RMS ≤ 0.30 a each, and |Z_20 − Z_40| < 0.05 a at
  // every data time with T ≤ 3.4. validation/dam_break/run.py does the same with a plot.
  const FrontRun r20 = run(20, 1, 3.4), r40 = run(40, 1, 3.4);
  const Deviation d20 = compare(r20), d40 = compare(r40);
  double diff = 0.0;
  for (const Point& p : martin_moyce())
    if (p.T <= 3.4) diff = std::max(diff, std::abs(interp(r20, p.T) - interp(r40, p.T)));
  std::printf("a/20: RMS %.3f max %.3f; a/40: RMS %.3f max %.3f; max |a/20 - a/40| %.3f a\n", d20.rms, d20.max, d40.rms,
              d40.max, diff);
  EXPECT_LE(d20.rms, 0.30);
  EXPECT_LE(d40.rms, 0.30);
  EXPECT_LT(diff, 0.05);
  EXPECT_LE(r40.vol_err, 1e-10);
}

}  // namespace
}  // namespace sl
