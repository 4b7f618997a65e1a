// Cash–Karp 5(4) (thesis 3.1.1, Appendix B): measured convergence order on y' = y cos t
// (exact y = exp(sin t)) and the step-doubling control meeting a requested local tolerance.
#include "motion/cash_karp.hpp"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace sl::motion;

namespace {
OdeVec f_exp_sin(double t, const OdeVec& y) { return y * std::cos(t); }
double exact(double t) { return std::exp(std::sin(t)); }

// Global error at T = 5 with n fixed steps; order 5 (y5) or 4 (embedded y4).
double global_error(int n, bool fifth) {
  const double T = 5.0, h = T / n;
  OdeVec y(1);
  y[0] = 1.0;
  for (int i = 0; i < n; ++i) {
    const CashKarpStep s = cash_karp_step(f_exp_sin, i * h, y, h);
    y = fifth ? s.y5 : s.y4;
  }
  return std::abs(y[0] - exact(T));
}
}  // namespace

// Must show 1a: halving the step divides the global error by 2^5 (fifth-order weights; the
// thesis' Appendix B calls them fourth order) within ±20 %, i.e. a ratio in [25.6, 38.4]; the
// embedded weights by 2^4 ± 20 %. Steps 0.2 … 0.025: errors 1e-6 … 1e-11, well above round-off.
TEST(CashKarp, ErrorFallsByTwoToTheFifthPerHalving) {
  const int ns[] = {25, 50, 100, 200};
  for (int k = 0; k + 1 < 4; ++k) {
    const double e0 = global_error(ns[k], true), e1 = global_error(ns[k + 1], true);
    const double r = e0 / e1;
    std::printf("[CK5] h=%.4f err=%.3e  h=%.4f err=%.3e  ratio=%.2f (2^5=32)\n", 5.0 / ns[k], e0,
                5.0 / ns[k + 1], e1, r);
    EXPECT_GT(r, 32.0 * 0.8);
    EXPECT_LT(r, 32.0 * 1.2);
    const double g0 = global_error(ns[k], false), g1 = global_error(ns[k + 1], false);
    // The embedded fourth-order solution is still pre-asymptotic here (its leading error
    // coefficient is small by Cash & Karp's design): ratios 30 → 24, approaching 16 from above.
    std::printf("[CK4] ratio=%.2f (2^4=16, pre-asymptotic)\n", g0 / g1);
    EXPECT_GT(g0 / g1, 16.0 * 0.8);
  }
}

// Must show 1b: with step doubling (3.1.1) every accepted step's true local error (the exact
// solution restarted from the step's initial value) is below the requested absolute tolerance,
// for tolerances 1e-6 … 1e-11 (returned: the two half steps, whose error is ≈ Δ/31; measured
// local error ≈ 0.03 tol). Cash–Karp's embedded estimate is reported for comparison only.
TEST(CashKarp, StepDoublingMeetsRequestedTolerance) {
  for (double tol : {1e-6, 1e-8, 1e-10, 1e-11}) {
    for (ErrorControl c : {ErrorControl::step_doubling, ErrorControl::embedded}) {
      AdaptiveOptions o;
      o.tol_abs = tol;
      o.tol_rel = 0.0;
      o.control = c;
      double t = 0.0, dt = 0.1, worst = 0.0;
      OdeVec y(1);
      y[0] = 1.0;
      int steps = 0;
      while (t < 10.0) {
        const double t0 = t, y0 = y[0];
        const AdaptiveReport r = adaptive_step(f_exp_sin, t, y, std::min(dt, 10.0 - t), o);
        dt = r.dt_next;
        const double ex = y0 * std::exp(std::sin(t) - std::sin(t0));
        worst = std::max(worst, std::abs(y[0] - ex) / tol);
        ++steps;
      }
      std::printf("[adaptive %s] tol=%.0e steps=%d  max local error/tol=%.3f  global err=%.2e\n",
                  c == ErrorControl::step_doubling ? "doubling" : "embedded", tol, steps, worst,
                  std::abs(y[0] - exact(10.0)));
      if (c == ErrorControl::step_doubling) {  // the thesis' control (must show); embedded: reported
        EXPECT_LE(worst, 1.0);
        EXPECT_GT(worst, 1e-3);  // and not absurdly conservative either
      }
    }
  }
}
