// Prescribed rigid-body motion (motion/forced_motion.hpp): harmonic, constant-velocity and
// tabulated displacements of the start pose, the Euler-angle rotation R = Rz(ψ) Ry(θ) Rx(φ) and
// its exact angular velocity, a C² ramp, and the not-a-knot cubic spline of the table.
#include "motion/forced_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace sl::motion {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Second derivatives M_i of the not-a-knot cubic spline through (t_i, y_i) (the third derivative
// continuous at t_1 and t_{n-2}, so the first two and the last two intervals are one cubic each).
// Interior rows: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (δ_i − δ_{i-1}), δ_i the
// slope of interval i; M_0 = ((h_0 + h_1) M_1 − h_0 M_2)/h_1 and its mirror at the end eliminated
// into the first and last rows, which keeps the system tridiagonal and diagonally dominant
// (Thomas algorithm, O(n)). Two points: a straight line (M = 0); three: the parabola.
std::vector<double> not_a_knot_second_derivatives(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> M(n, 0.0);
  if (n < 3) return M;
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = t[i + 1] - t[i];
    delta[i] = (y[i + 1] - y[i]) / h[i];
  }
  if (n == 3) {
    const double m = 2.0 * (delta[1] - delta[0]) / (h[0] + h[1]);
    return {m, m, m};
  }
  // Unknowns M_1 .. M_{n-2} (rows i = 1 .. n−2): sub-, main and super-diagonal a, b, c, right
  // side r, indexed like M.
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 0.0), r(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    a[i] = h[i - 1];
    b[i] = 2.0 * (h[i - 1] + h[i]);
    c[i] = h[i];
    r[i] = 6.0 * (delta[i] - delta[i - 1]);
  }
  // Row 1 with M_0 = ((h_0 + h_1) M_1 − h_0 M_2)/h_1 eliminated.
  b[1] = (h[0] + h[1]) * (h[0] + 2.0 * h[1]) / h[1];
  c[1] = (h[1] * h[1] - h[0] * h[0]) / h[1];
  // Row n−2 with M_{n-1} = ((h_{n-3} + h_{n-2}) M_{n-2} − h_{n-2} M_{n-3}) / h_{n-3} eliminated.
  const double hp = h[n - 3], hl = h[n - 2];
  b[n - 2] = (hp + hl) * (hl + 2.0 * hp) / hp;
  a[n - 2] = (hp * hp - hl * hl) / hp;
  // Thomas algorithm over rows 1 .. n−2.
  for (std::size_t i = 2; i + 1 < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  M[n - 2] = r[n - 2] / b[n - 2];
  for (std::size_t i = n - 2; i-- > 1;) M[i] = (r[i] - c[i] * M[i + 1]) / b[i];
  M[0] = ((h[0] + h[1]) * M[1] - h[0] * M[2]) / h[1];
  M[n - 1] = ((hp + hl) * M[n - 2] - hl * M[n - 3]) / hp;
  return M;
}

// R = Rz(ψ) Ry(θ) Rx(φ) as a quaternion, and the internal-frame angular velocity of R(t).
Quat euler_rotation(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY())) *
         Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
}
Vec3 euler_angular_velocity(double pitch, double yaw, double roll_dot, double pitch_dot, double yaw_dot) {
  const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
  // ψ̇ e_z + θ̇ Rz(ψ) e_y + φ̇ Rz(ψ) Ry(θ) e_x
  return Vec3(roll_dot * cy * cp - pitch_dot * sy, roll_dot * sy * cp + pitch_dot * cy, yaw_dot - roll_dot * sp);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sl::motion::ForcedMotion: " + what);
}

}  // namespace

double ramp_value(double t, double ramp) {
  if (!(ramp > 0.0)) return 1.0;
  const double s = std::clamp(t / ramp, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

double ramp_rate(double t, double ramp) {
  if (!(ramp > 0.0)) return 0.0;
  const double s = std::clamp(t / ramp, 0.0, 1.0);
  return 30.0 * s * s * (1.0 - s) * (1.0 - s) / ramp;
}

ForcedMotion::ForcedMotion(ForcedMotionSpec spec, const RigidState& start) : spec_(std::move(spec)), start_(start) {
  start_.q.normalize();
  start_.v = Vec3::Zero();
  start_.omega = Vec3::Zero();
  require(std::isfinite(spec_.ramp) && spec_.ramp >= 0.0,
          "the ramp must be finite and >= 0, got " + std::to_string(spec_.ramp));
  require(spec_.velocity.allFinite() && spec_.omega.allFinite(), "the velocity and angular velocity must be finite");
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    require(std::isfinite(spec_.amplitude[k]) && std::isfinite(spec_.phase[k]), "amplitudes and phases must be finite");
    require(std::isfinite(spec_.period[k]) && spec_.period[k] > 0.0,
            "period " + std::to_string(i) + " must be finite and > 0, got " + std::to_string(spec_.period[k]));
  }
  if (spec_.kind != ForcedMotionSpec::Kind::Table) return;
  const auto& tab = spec_.table;
  require(tab.size() >= 2, "the table needs at least 2 rows, got " + std::to_string(tab.size()));
  require(tab.front()[0] == 0.0, "the table's first t must be 0");
  for (std::size_t r = 0; r < tab.size(); ++r) {
    for (double v : tab[r])
      require(std::isfinite(v), "table row " + std::to_string(r) + " holds a value that is not finite");
    if (r > 0)
      require(tab[r][0] > tab[r - 1][0], "the table's t must increase strictly (row " + std::to_string(r) + ")");
  }
  std::vector<double> t(tab.size()), y(tab.size());
  for (std::size_t r = 0; r < tab.size(); ++r) t[r] = tab[r][0];
  for (std::size_t k = 0; k < 6; ++k) {
    for (std::size_t r = 0; r < tab.size(); ++r) y[r] = tab[r][k + 1];
    second_[k] = not_a_knot_second_derivatives(t, y);
  }
}

void ForcedMotion::raw(double t, std::array<double, 6>& d, std::array<double, 6>& d_dot) const {
  switch (spec_.kind) {
    case ForcedMotionSpec::Kind::Harmonic:
      for (std::size_t i = 0; i < 6; ++i) {
        const double w = kTwoPi / spec_.period[i], arg = w * t + spec_.phase[i];
        d[i] = spec_.amplitude[i] * std::sin(arg);
        d_dot[i] = spec_.amplitude[i] * w * std::cos(arg);
      }
      return;
    case ForcedMotionSpec::Kind::Constant:
      // Only the translation is a displacement of this form; the rotation is handled in at().
      for (std::size_t i = 0; i < 3; ++i) {
        d[i] = spec_.velocity[static_cast<Eigen::Index>(i)] * t;
        d_dot[i] = spec_.velocity[static_cast<Eigen::Index>(i)];
        d[i + 3] = d_dot[i + 3] = 0.0;
      }
      return;
    case ForcedMotionSpec::Kind::Table: {
      const auto& tab = spec_.table;
      if (t <= tab.front()[0] || t >= tab.back()[0]) {  // held, at rest
        const auto& row = t <= tab.front()[0] ? tab.front() : tab.back();
        for (std::size_t i = 0; i < 6; ++i) {
          d[i] = row[i + 1];
          d_dot[i] = 0.0;
        }
        return;
      }
      // The interval [t_j, t_{j+1}) holding t.
      const auto it = std::upper_bound(tab.begin(), tab.end(), t,
                                       [](double v, const std::array<double, 7>& row) { return v < row[0]; });
      const std::size_t j = static_cast<std::size_t>(it - tab.begin()) - 1;
      const double h = tab[j + 1][0] - tab[j][0];
      const double A = (tab[j + 1][0] - t) / h, B = 1.0 - A;
      for (std::size_t i = 0; i < 6; ++i) {
        const double y0 = tab[j][i + 1], y1 = tab[j + 1][i + 1];
        const double M0 = second_[i][j], M1 = second_[i][j + 1];
        d[i] = A * y0 + B * y1 + ((A * A * A - A) * M0 + (B * B * B - B) * M1) * h * h / 6.0;
        d_dot[i] = (y1 - y0) / h - (3.0 * A * A - 1.0) * h * M0 / 6.0 + (3.0 * B * B - 1.0) * h * M1 / 6.0;
      }
      return;
    }
  }
}

std::array<double, 6> ForcedMotion::displacement(double t) const {
  std::array<double, 6> d{}, d_dot{};
  raw(t, d, d_dot);
  const double r = ramp_value(t, spec_.ramp);
  for (double& v : d) v *= r;
  if (spec_.kind == ForcedMotionSpec::Kind::Constant) {
    // The rotation vector r ω t, as (roll, pitch, yaw) only for small angles; reported as is.
    for (int i = 0; i < 3; ++i) d[static_cast<std::size_t>(i + 3)] = r * spec_.omega[i] * t;
  }
  return d;
}

RigidState ForcedMotion::at(double t) const {
  std::array<double, 6> d{}, d_dot{};
  raw(t, d, d_dot);
  const double r = ramp_value(t, spec_.ramp), r_dot = ramp_rate(t, spec_.ramp);
  // The ramped displacement r d and its rate ṙ d + r ḋ.
  std::array<double, 6> e{}, e_dot{};
  for (std::size_t i = 0; i < 6; ++i) {
    e[i] = r * d[i];
    e_dot[i] = r_dot * d[i] + r * d_dot[i];
  }
  RigidState s = start_;
  s.x = start_.x + Vec3(e[0], e[1], e[2]);
  s.v = Vec3(e_dot[0], e_dot[1], e_dot[2]);
  if (spec_.kind == ForcedMotionSpec::Kind::Constant) {
    // exp(θ n) with θ = r |ω| t: rate (ṙ t + r) |ω| about the fixed axis n.
    const double w = spec_.omega.norm();
    if (w > 0.0) {
      s.q = Quat(Eigen::AngleAxisd(r * w * t, spec_.omega / w)) * start_.q;
      s.omega = (r_dot * t + r) * spec_.omega;
    }
  } else {
    s.q = euler_rotation(e[3], e[4], e[5]) * start_.q;
    s.omega = euler_angular_velocity(e[4], e[5], e_dot[3], e_dot[4], e_dot[5]);
  }
  s.q.normalize();
  return s;
}

}  // namespace sl::motion
