// Least-squares fit of the first harmonic of a force over whole periods (motion/harmonic_fit.hpp):
// trapezoidal weights over the exact window, 3×3 normal equations for F₀, a, b.
#include "motion/harmonic_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sl::motion {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("sl::motion::fit_harmonic: " + what); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& F, double amplitude, double period,
                         double phase, double restoring, double skip_periods) {
  if (t.size() != F.size())
    fail("t and F differ in length (" + std::to_string(t.size()) + " and " + std::to_string(F.size()) + ")");
  if (t.size() < 2) fail("fewer than 2 samples");
  if (!(std::isfinite(amplitude) && amplitude != 0.0)) fail("the amplitude must be finite and not 0");
  if (!(std::isfinite(period) && period > 0.0)) fail("the period must be finite and > 0, got " + num(period));
  if (!(std::isfinite(skip_periods) && skip_periods >= 0.0)) fail("skip_periods must be finite and >= 0");
  if (!std::isfinite(phase) || !std::isfinite(restoring))
    fail("the phase and the restoring coefficient must be finite");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(F[k])) fail("sample " + std::to_string(k) + " is not finite");
    if (k > 0 && !(t[k] > t[k - 1])) fail("t must increase strictly (sample " + std::to_string(k) + ")");
  }

  // The window: whole periods from the end of the skipped ones (a little round-off in the sample
  // times must not cost a period).
  HarmonicFit fit;
  fit.t_from = std::max(skip_periods * period, t.front());
  const double span = t.back() - fit.t_from;
  const double whole = std::floor(span / period + 1e-9);
  if (!(whole >= 1.0))
    fail("less than one whole period (T = " + num(period) + " s) after the " + num(skip_periods) +
         " skipped periods: the samples end at t = " + num(t.back()) +
         " s, the fit would start at t = " + num(fit.t_from) + " s");
  fit.periods = static_cast<int>(whole);
  fit.t_to = fit.t_from + whole * period;

  // Trapezoidal weights: w_k = ∫ over the window of the hat function of sample k.
  const std::size_t n = t.size();
  std::vector<double> w(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double a = std::max(t[k], fit.t_from), b = std::min(t[k + 1], fit.t_to);
    if (!(b > a)) continue;
    const double h = t[k + 1] - t[k], mid = 0.5 * (a + b);
    w[k] += (b - a) * (t[k + 1] - mid) / h;
    w[k + 1] += (b - a) * (mid - t[k]) / h;
  }

  // Normal equations for (F₀, a, b) with the basis (1, cos θ, sin θ), θ = ωt + φ.
  const double omega = 2.0 * std::numbers::pi / period;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k] <= 0.0) continue;
    ++used;
    const double th = omega * t[k] + phase;
    const Eigen::Vector3d phi(1.0, std::cos(th), std::sin(th));
    N += w[k] * phi * phi.transpose();
    rhs += w[k] * F[k] * phi;
  }
  const double length = fit.t_to - fit.t_from;
  // Over whole periods N ≈ length diag(1, ½, ½); a much smaller eigenvalue means the samples do
  // not resolve a period (fewer than 3, or aliased).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(N, Eigen::EigenvaluesOnly);
  if (used < 3 || !(eig.eigenvalues()(0) > 1e-6 * length))
    fail(std::to_string(used) + " samples in the window t = " + num(fit.t_from) + ".." + num(fit.t_to) +
         " s do not resolve the period T = " + num(period) + " s");
  const Eigen::Vector3d x = N.ldlt().solve(rhs);
  fit.mean = x(0);
  fit.quadrature = x(1);
  fit.in_phase = x(2);
  fit.added_mass = (fit.in_phase / amplitude + restoring) / (omega * omega);
  fit.damping = -fit.quadrature / (amplitude * omega);

  double r2 = 0.0, wsum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (w[k] <= 0.0) continue;
    const double th = omega * t[k] + phase;
    const double r = F[k] - (fit.mean + fit.quadrature * std::cos(th) + fit.in_phase * std::sin(th));
    r2 += w[k] * r * r;
    wsum += w[k];
  }
  fit.rms_residual = std::sqrt(r2 / wsum);
  return fit;
}

}  // namespace sl::motion
