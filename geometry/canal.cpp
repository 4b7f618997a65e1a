// Canal, quays, taluses and slopes of thesis Appendix A (Figure A.2) as disjoint convex columns
// under a piecewise-linear cross-section; bottom height, quay edge, water level and signed
// distance queries for the launch events (keel on the bottom, chine on the quay).
#include "geometry/canal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sl::geo {

std::vector<ProfilePoint> Canal::profile_from(const CanalParams& p) {
  const double zr = p.h_rc - p.h_lc;
  std::vector<ProfilePoint> pts = {
      {p.y_lo, p.h_lk},
      {-p.b_lk, p.h_lk},
      {0.0, 0.0},
      {0.0, -p.h_lc + p.h_lwt},
      {p.b_lwt, -p.h_lc},
      {p.b_c - p.b_rwt, -p.h_lc},
      {p.b_c, -p.h_lc + p.h_rwt},
      {p.b_c, zr - p.h_rkt},
      {p.b_c + p.b_rkt, zr},
      {p.b_c + p.b_rkt + p.b_rk, zr + p.h_rk},
      {p.y_hi, zr + p.h_rk},
  };
  return pts;
}

Canal::Canal(const CanalParams& p)
    : Canal(profile_from(p), p.x_lo, p.x_hi, p.z_floor, p.h_w - p.h_lc) {
  if (p.b_lwt + p.b_rwt > p.b_c) throw std::invalid_argument("Canal: taluses wider than the canal (b_lwt + b_rwt > b_c)");
  if (p.h_lwt > p.h_lc || p.h_rwt + p.h_rkt > p.h_rc)
    throw std::invalid_argument("Canal: talus higher than its quay wall");
  if (p.y_lo > -p.b_lk || p.y_hi < p.b_c + p.b_rkt + p.b_rk) throw std::invalid_argument("Canal: y_lo/y_hi inside the profile");
  if (p.z_floor >= -p.h_lc) throw std::invalid_argument("Canal: z_floor must lie below the bottom z = -h_lc");
}

Canal::Canal(std::vector<ProfilePoint> profile, double x_lo, double x_hi, double z_floor, double water_level)
    : x_lo_(x_lo), x_hi_(x_hi), z_floor_(z_floor), water_level_(water_level) {
  // Drop repeated points (zero-size segments).
  for (const auto& q : profile) {
    if (!profile_.empty() && std::abs(profile_.back().y - q.y) <= 0.0 && std::abs(profile_.back().z - q.z) <= 0.0) continue;
    profile_.push_back(q);
  }
  if (profile_.size() < 2) throw std::invalid_argument("Canal: profile needs at least two points");
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    if (profile_[i].y < profile_[i - 1].y) throw std::invalid_argument("Canal: profile y must not decrease");
  }
  for (const auto& q : profile_)
    if (q.z <= z_floor_) throw std::invalid_argument("Canal: profile below z_floor");
  if (!(x_hi_ > x_lo_)) throw std::invalid_argument("Canal: x_hi must exceed x_lo");
  build();
}

void Canal::build() {
  pieces_.clear();
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    const ProfilePoint a = profile_[i - 1], b = profile_[i];
    if (!(b.y > a.y)) continue;  // vertical wall: no volume
    ConvexPiece c;
    c.planes.push_back({-Vec3::UnitY(), -a.y});
    c.planes.push_back({Vec3::UnitY(), b.y});
    c.planes.push_back({-Vec3::UnitZ(), -z_floor_});
    if (a.z == b.z) {
      c.planes.push_back({Vec3::UnitZ(), a.z});
    } else {
      const Vec3 n = Vec3(0.0, -(b.z - a.z), b.y - a.y).normalized();  // solid below the line
      c.planes.push_back({n, n.dot(Vec3(0.0, a.y, a.z))});
    }
    c.bounds = Aabb{Vec3(x_lo_, a.y, z_floor_), Vec3(x_hi_, b.y, std::max(a.z, b.z))};
    pieces_.push_back(std::move(c));
  }
}

void Canal::pieces(std::vector<ConvexPiece>& out) const { out.insert(out.end(), pieces_.begin(), pieces_.end()); }

double Canal::bottom_z(double y) const {
  double z = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    const ProfilePoint a = profile_[i - 1], b = profile_[i];
    if (y < a.y || y > b.y) continue;
    if (b.y == a.y) {
      z = std::max({z, a.z, b.z});
    } else {
      const double t = (y - a.y) / (b.y - a.y);
      z = std::max(z, a.z + t * (b.z - a.z));
    }
  }
  return z;
}

double Canal::signed_distance(const Vec3& p, Vec3* normal) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3 dir = Vec3::UnitZ();
  const double py = p.y(), pz = p.z();
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    const ProfilePoint a = profile_[i - 1], b = profile_[i];
    const double ey = b.y - a.y, ez = b.z - a.z;
    const double L2 = ey * ey + ez * ez;
    double t = L2 > 0.0 ? ((py - a.y) * ey + (pz - a.z) * ez) / L2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double cy = a.y + t * ey, cz = a.z + t * ez;
    const double dist = std::hypot(py - cy, pz - cz);
    if (dist < best) {
      best = dist;
      dir = dist > 0.0 ? Vec3(0.0, (py - cy) / dist, (pz - cz) / dist) : Vec3::UnitZ();
    }
  }
  // Inside the solid: below the profile (within its y range) and above the floor.
  const bool inside = py >= profile_.front().y && py <= profile_.back().y && pz < bottom_z(py) && pz > z_floor_;
  if (inside) dir = -dir;
  if (normal) *normal = dir;
  return inside ? -best : best;
}

double Canal::open_area(double y_a, double y_b, double z_top) const {
  // ∫ max(0, z_top − max(bottom, ·)) dy over the columns, exactly (piecewise-linear integrand
  // split where a segment crosses z_top).
  double area = 0.0;
  for (std::size_t i = 1; i < profile_.size(); ++i) {
    ProfilePoint a = profile_[i - 1], b = profile_[i];
    if (!(b.y > a.y)) continue;
    const double lo = std::max(a.y, y_a), hi = std::min(b.y, y_b);
    if (!(hi > lo)) continue;
    auto zat = [&](double y) { return a.z + (y - a.y) / (b.y - a.y) * (b.z - a.z); };
    double y0 = lo, y1 = hi;
    double g0 = z_top - zat(y0), g1 = z_top - zat(y1);  // linear gap
    if (g0 <= 0 && g1 <= 0) continue;
    if (g0 < 0) { y0 = y0 + (y1 - y0) * (-g0) / (g1 - g0); g0 = 0; }
    else if (g1 < 0) { y1 = y0 + (y1 - y0) * g0 / (g0 - g1); g1 = 0; }
    area += 0.5 * (g0 + g1) * (y1 - y0);
  }
  return area;
}

}  // namespace sl::geo
