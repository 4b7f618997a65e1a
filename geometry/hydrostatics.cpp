// Hydrostatics of a hull by exact clipping of its pieces (geometry/hydrostatics.hpp).
#include "geometry/hydrostatics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace sl::geo {

namespace {

// Area, first and second moments of a polygon in a plane z = const (shoelace sums; any winding).
struct PlaneMoments {
  double A = 0.0, Sx = 0.0, Sy = 0.0, Ixx = 0.0, Iyy = 0.0;  // ∫1, ∫x, ∫y, ∫y², ∫x²
};
void add_polygon(const std::vector<Vec3>& poly, PlaneMoments& m) {
  PlaneMoments p;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[(i + 1) % n];
    const double c = a.x() * b.y() - b.x() * a.y();
    p.A += 0.5 * c;
    p.Sx += (a.x() + b.x()) * c / 6.0;
    p.Sy += (a.y() + b.y()) * c / 6.0;
    p.Ixx += (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) * c / 12.0;
    p.Iyy += (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) * c / 12.0;
  }
  const double s = p.A < 0.0 ? -1.0 : 1.0;
  m.A += s * p.A;
  m.Sx += s * p.Sx;
  m.Sy += s * p.Sy;
  m.Ixx += s * p.Ixx;
  m.Iyy += s * p.Iyy;
}

Aabb hull_bounds(const Hull& hull, const Vec3& g_hull) {
  Aabb b = hull.body_bounds();
  b.lo += g_hull;
  b.hi += g_hull;
  return b;
}

// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n from the Chebyshev guesses).
constexpr int kGauss = 16;
const std::array<std::array<double, 2>, kGauss>& gauss() {
  static const std::array<std::array<double, 2>, kGauss> nw = [] {
    std::array<std::array<double, 2>, kGauss> r{};
    const int n = kGauss;
    for (int i = 0; i < n; ++i) {
      double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      r[static_cast<std::size_t>(i)] = {x, 2.0 / ((1.0 - x * x) * dp * dp)};
    }
    return r;
  }();
  return nw;
}

// Quadrature points (t, w) on [a, b] split at the breaks, `panels` panels between breaks.
std::vector<std::array<double, 2>> rule(double a, double b, std::vector<double> breaks, int panels) {
  breaks.push_back(a);
  breaks.push_back(b);
  std::sort(breaks.begin(), breaks.end());
  std::vector<std::array<double, 2>> pts;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const double lo = std::max(a, breaks[s]), hi = std::min(b, breaks[s + 1]);
    if (!(hi > lo)) continue;
    for (int p = 0; p < panels; ++p) {
      const double p0 = lo + (hi - lo) * p / panels, p1 = lo + (hi - lo) * (p + 1) / panels;
      for (const auto& [x, w] : gauss()) pts.push_back({0.5 * (p0 + p1) + 0.5 * (p1 - p0) * x, 0.5 * (p1 - p0) * w});
    }
  }
  return pts;
}

}  // namespace

Upright upright_at(const Hull& hull, const Vec3& g_hull, double T) {
  std::vector<ConvexPiece> ps;
  hull.pieces_at(g_hull, Quat::Identity(), ps);
  Upright u;
  u.T = T;
  const Plane level{Vec3::UnitZ(), T};
  Vec3 m = Vec3::Zero();
  PlaneMoments wp;
  for (const ConvexPiece& p : ps) {
    const Polyhedron P = clip(p, {level});
    const double v = P.volume();
    u.volume += v;
    m += v * P.centroid();
    // the waterplane: the caps of the clip, or the pieces' faces on z = T where the level is one
    // of the sections' waterlines (as geo::area_on_plane)
    const int cap = static_cast<int>(p.planes.size());
    for (std::size_t f = 0; f < P.faces.size(); ++f) {
      bool on = P.tags[f] == cap;
      if (!on && P.area_vector(f).z() > 0.0) {
        on = true;
        for (const Vec3& w : P.faces[f]) on = on && std::abs(w.z() - T) <= 1e-12 * std::max(1.0, std::abs(T));
      }
      if (on) add_polygon(P.faces[f], wp);
    }
  }
  if (u.volume > 0.0) u.B = m / u.volume;
  u.waterplane_area = wp.A;
  if (wp.A > 0.0) {
    u.LCF = wp.Sx / wp.A;
    const double yc = wp.Sy / wp.A;
    u.I_T = wp.Ixx - wp.A * yc * yc;
    u.I_L = wp.Iyy - wp.A * u.LCF * u.LCF;
  }
  return u;
}

namespace {
// The root of V(s) = volume for a volume V increasing in s on [lo, hi], dV/ds = the waterplane
// area: Newton steps, bisection where a step leaves the bracket (or the waterplane vanishes).
template <class Cut>
double solve_volume(Cut cut, double lo, double hi, double volume) {
  double s = 0.5 * (lo + hi);
  const double tol = 1e-14 * std::max({1.0, std::abs(lo), std::abs(hi)});
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    const auto [v, a] = cut(s);
    if (v == volume) return s;
    (v < volume ? lo : hi) = s;
    const double next = a > 0.0 ? s + (volume - v) / a : 0.5 * (lo + hi);
    const double step = std::abs(next - s);
    s = next > lo && next < hi ? next : 0.5 * (lo + hi);
    if (step < 1e-3 * tol) break;
  }
  return s;
}
}  // namespace

double draft_for_volume(const Hull& hull, const Vec3& g_hull, double volume) {
  const Aabb b = hull_bounds(hull, g_hull);
  // the hull placed with its frame on the world's (x = g_hull), the level at z = T: Hull::cut_at
  // (clips only the pieces the level cuts) gives the volume and the waterplane area
  return solve_volume(
      [&](double T) {
        const HullCut c = hull.cut_at(g_hull, Quat::Identity(), T, true);
        return std::pair{c.volume, c.waterplane_area};
      },
      b.lo.z(), b.hi.z(), volume);
}

Floating float_at(const Hull& hull, const Vec3& g_hull, double volume) {
  const Aabb b = hull_bounds(hull, g_hull);
  const double L = b.hi.x() - b.lo.x();
  // G at the world origin's vertical, water at z = 0; residuals: volume, and the x-distance from G
  // to the centre of buoyancy (the pitch moment's lever)
  auto residual = [&](double zG, double th) {
    const Quat q(Eigen::AngleAxisd(th, Vec3::UnitY()));
    const HullCut c = hull.cut_at(Vec3(0.0, 0.0, zG), q, 0.0, true);
    return Eigen::Vector2d(c.volume / volume - 1.0, (c.volume > 0 ? c.centroid.x() : 0.0) / L);
  };
  Floating f;
  f.z_G = g_hull.z() - draft_for_volume(hull, g_hull, volume);
  double th = 0.0;
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector2d r = residual(f.z_G, th);
    f.iterations = it;
    if (std::abs(r[0]) < 1e-13 && std::abs(r[1]) < 1e-13) { f.converged = true; break; }
    const double hz = 1e-7 * L, ht = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (residual(f.z_G + hz, th) - residual(f.z_G - hz, th)) / (2.0 * hz);
    J.col(1) = (residual(f.z_G, th + ht) - residual(f.z_G, th - ht)) / (2.0 * ht);
    const Eigen::Vector2d d = J.fullPivLu().solve(-r);
    f.z_G += std::clamp(d[0], -0.1 * L, 0.1 * L);
    th += std::clamp(d[1], -0.1, 0.1);
  }
  f.trim = th;
  const Mat3 R = Quat(Eigen::AngleAxisd(th, Vec3::UnitY())).toRotationMatrix();
  auto draft_at = [&](double x_hull) { return -(Vec3(0.0, 0.0, f.z_G) + R * (Vec3(x_hull, 0.0, b.lo.z()) - g_hull)).z(); };
  f.T_mid = draft_at(0.5 * (b.lo.x() + b.hi.x()));
  f.T_aft = draft_at(b.lo.x());
  f.T_fore = draft_at(b.hi.x());
  return f;
}

GzPoint gz_at(const Hull& hull, double volume, double trim, double phi) {
  const Quat q = Quat(Eigen::AngleAxisd(phi, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(trim, Vec3::UnitY()));
  const Aabb b = hull.body_bounds();
  const double r = std::max(b.lo.norm(), b.hi.norm());
  // the depth of G below the water, −z_G: from fully dry (−r) to fully submerged (r)
  const double depth = solve_volume(
      [&](double d) {
        const HullCut c = hull.cut_at(Vec3(0.0, 0.0, -d), q, 0.0, true);
        return std::pair{c.volume, c.waterplane_area};
      },
      -r, r, volume);
  GzPoint p;
  p.phi = phi;
  p.z_G = -depth;
  const HullCut c = hull.cut_at(Vec3(0.0, 0.0, p.z_G), q, 0.0, true);
  p.GZ = -c.centroid.y();
  return p;
}

Upright upright_form(const std::function<double(double, double)>& h, double x_lo, double x_hi, double T,
                     std::vector<double> x_breaks, std::vector<double> z_breaks, int panels) {
  const auto xs = rule(x_lo, x_hi, std::move(x_breaks), panels);
  const auto zs = rule(0.0, T, std::move(z_breaks), panels);
  Upright u;
  u.T = T;
  double mx = 0.0, mz = 0.0, sx = 0.0, ix = 0.0, it = 0.0;
  for (const auto& [x, wx] : xs) {
    for (const auto& [z, wz] : zs) {
      const double a = 2.0 * h(x, z) * wx * wz;
      u.volume += a;
      mx += a * x;
      mz += a * z;
    }
    const double hw = h(x, T);
    u.waterplane_area += 2.0 * hw * wx;
    sx += 2.0 * hw * x * wx;
    ix += 2.0 * hw * x * x * wx;
    it += 2.0 / 3.0 * hw * hw * hw * wx;
  }
  if (u.volume > 0) u.B = Vec3(mx / u.volume, 0.0, mz / u.volume);
  if (u.waterplane_area > 0) {
    u.LCF = sx / u.waterplane_area;
    u.I_L = ix - u.waterplane_area * u.LCF * u.LCF;
  }
  u.I_T = it;
  return u;
}

}  // namespace sl::geo
