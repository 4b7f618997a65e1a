// Cash–Karp Runge–Kutta 5(4) step and the step-doubling control of thesis 3.1.1, eq. (3.2)–(3.3);
// coefficients from Appendix B (= Cash & Karp 1990, Table 5).
#include "motion/cash_karp.hpp"
#include <algorithm>
#include <cmath>

namespace sl::motion {
namespace {
constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 3.0 / 5.0, c5 = 1.0, c6 = 7.0 / 8.0;
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 3.0 / 10.0, a42 = -9.0 / 10.0, a43 = 6.0 / 5.0;
constexpr double a51 = -11.0 / 54.0, a52 = 5.0 / 2.0, a53 = -70.0 / 27.0, a54 = 35.0 / 27.0;
constexpr double a61 = 1631.0 / 55296.0, a62 = 175.0 / 512.0, a63 = 575.0 / 13824.0,
                 a64 = 44275.0 / 110592.0, a65 = 253.0 / 4096.0;
// fifth order
constexpr double b1 = 37.0 / 378.0, b3 = 250.0 / 621.0, b4 = 125.0 / 594.0, b6 = 512.0 / 1771.0;
// embedded fourth order
constexpr double e1 = 2825.0 / 27648.0, e3 = 18575.0 / 48384.0, e4 = 13525.0 / 55296.0,
                 e5 = 277.0 / 14336.0, e6 = 1.0 / 4.0;
}  // namespace

CashKarpStep cash_karp_step(const OdeRhs& f, double t, const OdeVec& y, double dt) {
  const OdeVec k1 = dt * f(t, y);
  const OdeVec k2 = dt * f(t + c2 * dt, y + a21 * k1);
  const OdeVec k3 = dt * f(t + c3 * dt, y + a31 * k1 + a32 * k2);
  const OdeVec k4 = dt * f(t + c4 * dt, y + a41 * k1 + a42 * k2 + a43 * k3);
  const OdeVec k5 = dt * f(t + c5 * dt, y + a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
  const OdeVec k6 = dt * f(t + c6 * dt, y + a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
  CashKarpStep s;
  s.y5 = y + b1 * k1 + b3 * k3 + b4 * k4 + b6 * k6;
  s.y4 = y + e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6;
  return s;
}

double scaled_error(const OdeVec& e, const OdeVec& y0, const OdeVec& y1, const AdaptiveOptions& o) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const double w = o.weights.size() == e.size() ? o.weights[i] : 1.0;
    const double sc = o.tol_abs + o.tol_rel * std::max(std::abs(y0[i]), std::abs(y1[i]));
    m = std::max(m, w * std::abs(e[i]) / sc);
  }
  return m;
}

AdaptiveReport adaptive_step(const OdeRhs& f, double& t, OdeVec& y, double dt_try,
                             const AdaptiveOptions& o, const OdeFixup& fixup) {
  AdaptiveReport r;
  double dt = std::clamp(dt_try, o.dt_min, o.dt_max);
  for (;;) {
    OdeVec y_new;
    double err = 0.0;
    if (o.control == ErrorControl::step_doubling) {
      // 1. one full step and two half steps; 2. Δx = x* − x ≈ O(dt⁵); 3. return x*.
      OdeVec full = cash_karp_step(f, t, y, dt).y5;
      if (fixup) fixup(full);
      OdeVec half = cash_karp_step(f, t, y, 0.5 * dt).y5;
      if (fixup) fixup(half);
      y_new = cash_karp_step(f, t + 0.5 * dt, half, 0.5 * dt).y5;
      if (fixup) fixup(y_new);
      r.evaluations += 18;
      err = scaled_error(y_new - full, y, y_new, o);
    } else {
      const CashKarpStep s = cash_karp_step(f, t, y, dt);
      y_new = s.y5;
      if (fixup) fixup(y_new);
      r.evaluations += 6;
      err = scaled_error(s.err(), y, s.y5, o);
    }
    // (3.3): dt_0 = dt_1 |Δ_0/Δ_1|^{1/5}
    const double factor = err > 0.0 ? o.safety * std::pow(err, -0.2) : o.max_grow;
    if (err <= 1.0 || dt <= o.dt_min || r.rejects >= o.max_rejects || !std::isfinite(err)) {
      if (!std::isfinite(err)) {
        // a non-finite stage: retry smaller unless we cannot
        if (dt > o.dt_min && r.rejects < o.max_rejects) {
          dt = std::max(o.dt_min, dt * o.max_shrink);
          ++r.rejects;
          continue;
        }
      }
      y = y_new;
      t += dt;
      r.dt_taken = dt;
      r.err_norm = err;
      r.dt_next = std::clamp(dt * std::min(o.max_grow, factor), o.dt_min, o.dt_max);
      return r;
    }
    dt = std::max(o.dt_min, dt * std::max(o.max_shrink, factor));
    ++r.rejects;
  }
}

int integrate_adaptive(const OdeRhs& f, double t0, double t1, OdeVec& y, double dt0,
                       const AdaptiveOptions& o, const OdeFixup& fixup) {
  double t = t0, dt = dt0;
  int n = 0;
  while (t < t1 - 1e-14 * std::max(1.0, std::abs(t1))) {
    const double h = std::min(dt, t1 - t);
    const AdaptiveReport r = adaptive_step(f, t, y, h, o, fixup);
    // do not let the final short step shrink the next suggestion
    dt = (h < dt && r.rejects == 0) ? dt : r.dt_next;
    ++n;
  }
  return n;
}

}  // namespace sl::motion
