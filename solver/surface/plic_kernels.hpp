// PLIC kernels: the volume cut from the unit cube by the half-space {n·ξ <= α} and its analytic
// inverse α(c) (Scardovelli & Zaleski 2000, J. Comput. Phys. 164; used for F_s of thesis 3.2.1),
// and the fluid volume inside an axis-aligned slab of the cube (the swept region of a face flux).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

namespace sl::vof {

// Below this normalised component a normal is treated as lying in the plane of the other two
// (the 3D formulas divide by m1 m2 m3; at m1 = 1e-7 their cancellation error is ~1e-10 while the
// volume error of dropping m1 is <= m1/2 = 5e-8 of the cell).
inline constexpr double kDegenerate = 1e-7;

// Volume fraction of the unit cube below the plane m·ξ = a for sorted m1 <= m2 <= m3,
// m1 + m2 + m3 = 1, 0 <= a <= 1 (SZ 2000, eq. (8) with the symmetry V(1 - a) = 1 - V(a)).
inline double cube_volume_sorted(double m1, double m2, double m3, double a) {
  a = std::clamp(a, 0.0, 1.0);
  const bool flip = a > 0.5;
  if (flip) a = 1.0 - a;
  double v;
  if (m1 < kDegenerate) {
    if (m2 < kDegenerate) {
      v = a;  // plane normal to one axis
    } else {
      const double s = m2 + m3;  // renormalise the 2D normal
      const double b2 = m2 / s, b3 = m3 / s, aa = a / s;
      if (aa >= 0.5 * (b2 + b3)) {
        v = 0.5;  // cannot happen for a <= 1/2 except by round-off
      } else if (aa < b2) {
        v = aa * aa / (2.0 * b2 * b3);
      } else {
        v = (aa - 0.5 * b2) / b3;
      }
    }
  } else {
    const double m12 = m1 + m2;
    if (a < m1) {
      v = a * a * a / (6.0 * m1 * m2 * m3);
    } else if (a < m2) {
      v = a * (a - m1) / (2.0 * m2 * m3) + m1 * m1 / (6.0 * m2 * m3);
    } else if (a < std::min(m12, m3)) {
      v = (a * a * (3.0 * m12 - a) + m1 * m1 * (m1 - 3.0 * a) + m2 * m2 * (m2 - 3.0 * a)) / (6.0 * m1 * m2 * m3);
    } else if (m3 < m12) {
      v = (a * a * (3.0 - 2.0 * a) + m1 * m1 * (m1 - 3.0 * a) + m2 * m2 * (m2 - 3.0 * a) + m3 * m3 * (m3 - 3.0 * a)) /
          (6.0 * m1 * m2 * m3);
    } else {
      v = (a - 0.5 * m12) / m3;
    }
  }
  v = std::clamp(v, 0.0, 0.5);
  return flip ? 1.0 - v : v;
}

// Inverse of cube_volume_sorted: the plane constant a for the volume fraction c in [0, 1].
// Closed form (SZ 2000, eqs. (10)–(13)) in the 2D case and in the 3D regions bounded by a < m2
// and the prism region; in the two cubic regions a safeguarded Newton iteration on the cubic
// (bracketed by the region's ends, converged to 1e-15).
inline double cube_alpha_sorted(double m1, double m2, double m3, double c) {
  c = std::clamp(c, 0.0, 1.0);
  const bool flip = c > 0.5;
  if (flip) c = 1.0 - c;
  double a;
  if (m1 < kDegenerate) {
    if (m2 < kDegenerate) {
      a = c;
    } else {
      const double s = m2 + m3;
      const double b2 = m2 / s, b3 = m3 / s;
      const double c1 = 0.5 * b2 / b3;  // volume at aa = b2
      const double aa = c < c1 ? std::sqrt(2.0 * b2 * b3 * c) : b3 * c + 0.5 * b2;
      a = aa * s;
    }
  } else {
    const double m12 = m1 + m2;
    const double v1 = m1 * m1 / (6.0 * m2 * m3);
    const double v2 = v1 + (m2 - m1) / (2.0 * m3);
    const double amax = std::min(m12, m3);
    const double v3 = m3 < m12 ? (m3 * m3 * (3.0 * m12 - m3) + m1 * m1 * (m1 - 3.0 * m3) + m2 * m2 * (m2 - 3.0 * m3)) /
                                     (6.0 * m1 * m2 * m3)
                               : 0.5 * m12 / m3;
    if (c <= v1) {
      a = std::cbrt(6.0 * m1 * m2 * m3 * c);
    } else if (c <= v2) {
      // from a (a − m1) = 2 m2 m3 c − m1²/3: a = (m1 + sqrt(8 m2 m3 c − m1²/3)) / 2
      a = 0.5 * (m1 + std::sqrt(std::max(0.0, 8.0 * m2 * m3 * c - m1 * m1 / 3.0)));
    } else if (c > v3 && !(m3 < m12)) {
      a = m3 * c + 0.5 * m12;
    } else {
      // cubic regions: [m2, amax] if c <= v3, else [m3, 1/2]
      double lo = c <= v3 ? m2 : m3, hi = c <= v3 ? amax : 0.5;
      a = 0.5 * (lo + hi);
      for (int it = 0; it < 60; ++it) {
        const double f = cube_volume_sorted(m1, m2, m3, a) - c;
        if (f > 0) hi = a; else lo = a;
        // derivative dV/da = cut area / (m1 m2 m3)·…: use the exact piecewise quadratic
        double dv;
        if (a < std::min(m12, m3)) {
          dv = (a * (2.0 * m12 - a) - m1 * m1 - m2 * m2) / (2.0 * m1 * m2 * m3);
        } else {
          dv = (a * (1.0 - a) * 2.0 - m1 * m1 - m2 * m2 - m3 * m3) / (2.0 * m1 * m2 * m3);
        }
        double an = dv > 0 ? a - f / dv : 0.5 * (lo + hi);
        if (!(an > lo && an < hi)) an = 0.5 * (lo + hi);
        if (std::abs(an - a) < 1e-15) { a = an; break; }
        a = an;
      }
    }
  }
  return flip ? 1.0 - a : a;
}

// A plane in cell-index coordinates ξ ∈ [0,1]³: fluid where n·ξ <= alpha.
struct PlicPlane {
  std::array<double, 3> n{0.0, 0.0, 1.0};
  double alpha = 0.0;
};

// Axis of the largest |n_d| (the height-function column direction); x is skipped in 2D, ties
// go to the lower axis.
inline int dominant_axis(const std::array<double, 3>& n, bool two_d) {
  int dd = 2;
  double best = -1.0;
  for (int d = two_d ? 1 : 0; d < 3; ++d)
    if (std::abs(n[static_cast<std::size_t>(d)]) > best) {
      best = std::abs(n[static_cast<std::size_t>(d)]);
      dd = d;
    }
  return dd;
}

namespace detail {
// Reduce (n, alpha) to sorted positive components summing to 1 and a in [0,1]-scale.
inline bool normalise(const std::array<double, 3>& n, double alpha, double& m1, double& m2, double& m3, double& a,
                      double& sum, double& shift) {
  std::array<double, 3> m{std::abs(n[0]), std::abs(n[1]), std::abs(n[2])};
  shift = 0.0;
  for (int d = 0; d < 3; ++d)
    if (n[static_cast<std::size_t>(d)] < 0.0) shift += n[static_cast<std::size_t>(d)];
  sum = m[0] + m[1] + m[2];
  if (!(sum > 0.0)) return false;
  for (double& x : m) x /= sum;
  std::sort(m.begin(), m.end());
  m1 = m[0];
  m2 = m[1];
  m3 = m[2];
  a = (alpha - shift) / sum;
  return true;
}
}  // namespace detail

// Volume fraction of the unit cube with n·ξ <= alpha (any signs of n).
inline double plane_volume(const std::array<double, 3>& n, double alpha) {
  double m1, m2, m3, a, sum, shift;
  if (!detail::normalise(n, alpha, m1, m2, m3, a, sum, shift)) return alpha >= 0.0 ? 1.0 : 0.0;
  if (a <= 0.0) return 0.0;
  if (a >= 1.0) return 1.0;
  return cube_volume_sorted(m1, m2, m3, a);
}

// The alpha with plane_volume(n, alpha) = c.
inline double plane_alpha(const std::array<double, 3>& n, double c) {
  double m1, m2, m3, a, sum, shift;
  if (!detail::normalise(n, 0.0, m1, m2, m3, a, sum, shift)) return 0.0;
  return cube_alpha_sorted(m1, m2, m3, c) * sum + shift;
}

// Fluid volume (as a fraction of the whole cube) inside the slab ξ_d ∈ [lo, hi] ⊂ [0, 1].
inline double slab_volume(const PlicPlane& p, int d, double lo, double hi) {
  const double w = hi - lo;
  if (!(w > 0.0)) return 0.0;
  std::array<double, 3> n = p.n;
  const std::size_t dd = static_cast<std::size_t>(d);
  const double alpha = p.alpha - n[dd] * lo;  // ξ_d = lo + w η
  n[dd] *= w;
  return w * plane_volume(n, alpha);
}

}  // namespace sl::vof
