// Aerodynamic force and moment (thesis (2.53)–(2.62)), generalised by the shadow of the dry hull:
// the windward faces of the dry hull's surface tile the shadow, so its area and centroid are the
// sums over those faces of |A_f·e| and |A_f·e| c_f (exact when every line along e meets the
// surface at most twice: a convex piece, or a sectioned hull whose sections and waterlines are
// convex toward the air along that axis).
#include "motion/wind.hpp"
#include <cmath>

namespace sl::motion {
namespace {
// Area vector and centroid of a planar polygon (triangle fan).
void polygon_props(const std::vector<Vec3>& poly, Vec3& area_vec, Vec3& centroid) {
  area_vec.setZero();
  centroid.setZero();
  if (poly.size() < 3) return;
  double total = 0.0;
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    const Vec3 c = (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]);
    area_vec += 0.5 * c;
    const double a = 0.5 * c.norm();
    total += a;
    m += a * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
  }
  centroid = total > 0.0 ? Vec3(m / total) : poly[0];
}
}  // namespace

Vec3 wind_velocity(const WindParams& w) {
  const double sa = std::sin(w.gamma_a);
  return w.speed * Vec3(std::cos(w.gamma_a), sa * std::cos(w.gamma_b), sa * std::sin(w.gamma_b));
}

WindLoad wind_load(const geo::Hull& hull, const RigidState& s, double z_water, const WindParams& w) {
  WindLoad L;
  if (w.speed == 0.0 && s.v.squaredNorm() == 0.0) return L;
  const Mat3 R = s.q.toRotationMatrix();
  const Vec3 rel = wind_velocity(w) - s.v;  // (2.54)–(2.55)
  std::vector<geo::ConvexPiece> ps;
  hull.pieces_at(s.x, s.q, ps);
  // The dry parts' faces on the hull's surface: a face a sectioned hull's pieces share (an
  // interior plane, geo::ConvexPiece::interior) is no surface the air meets.
  std::vector<std::vector<Vec3>> faces;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const geo::ConvexPiece& p = ps[i];
    if (p.bounds.hi.z() <= z_water) continue;  // wholly under water
    geo::Polyhedron P = hull.piece_polyhedron_at(i, s.x, R);
    P.clip(geo::Plane{-Vec3::UnitZ(), -z_water}, static_cast<int>(p.planes.size()));
    for (std::size_t f = 0; f < P.faces.size(); ++f) {
      const int on = geo::face_plane(p, P.tags[f], P.faces[f]);
      if (on >= 0 && !p.surface(on)) continue;
      faces.push_back(P.faces[f]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = R.col(i);
    const double Vi = rel.dot(e);  // (2.56)–(2.57)
    L.v_rel[i] = Vi;
    if (Vi == 0.0) continue;
    const Vec3 u = Vi > 0.0 ? e : Vec3(-e);  // direction the air moves along e
    double area = 0.0;
    Vec3 m = Vec3::Zero();
    for (const auto& f : faces) {
      Vec3 av, c;
      polygon_props(f, av, c);
      const double proj = av.dot(u);
      if (proj < 0.0) {  // faces the incoming air
        area -= proj;
        m -= proj * c;
      }
    }
    L.area[i] = area;
    if (area <= 0.0) continue;
    L.centre[static_cast<std::size_t>(i)] = m / area;
    const Vec3 F = 0.5 * w.c_D * w.rho_air * area * Vi * std::abs(Vi) * e;  // (2.58)–(2.59)
    L.wrench.force += F;                                                      // (2.60)–(2.61)
    L.wrench.torque += (m / area - s.x).cross(F);                             // (2.62)
  }
  return L;
}

}  // namespace sl::motion
