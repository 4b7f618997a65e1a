// Hull placement and hydrostatic cuts: body-frame convex pieces moved rigidly to the pose
// (x_G, q), submerged/dry parts below/above a flat level by exact clipping (volume and centre
// of buoyancy for the launch model, thesis 2.1; dry shadow areas for the wind, eqs. 2.53–2.62).
#include "geometry/hull.hpp"

#include <algorithm>

namespace sl::geo {

ConvexPiece transform_piece(const ConvexPiece& body, const std::vector<Vec3>& body_vertices, const Vec3& x_cog,
                            const Quat& q) {
  ConvexPiece w;
  w.interior = body.interior;
  const Mat3 R = q.normalized().toRotationMatrix();
  w.planes.reserve(body.planes.size());
  // n·x_b <= d with x_b = Rᵀ(x − x_G)  ⇔  (R n)·x <= d + (R n)·x_G
  for (const auto& p : body.planes) {
    const Vec3 n = R * p.n;
    w.planes.push_back({n, p.d + n.dot(x_cog)});
  }
  for (const auto& v : body_vertices) w.bounds.expand(x_cog + R * v);
  return w;
}

std::vector<Vec3> lowest_points(const std::vector<Vec3>& pts, double tol) {
  double zmin = 1e300;
  for (const Vec3& v : pts) zmin = std::min(zmin, v.z());
  std::vector<Vec3> low;
  for (const Vec3& v : pts) {
    if (v.z() > zmin + tol) continue;
    bool dup = false;
    for (const Vec3& u : low) dup = dup || (u - v).squaredNorm() < tol * tol;
    if (!dup) low.push_back(v);
  }
  return low;
}

std::vector<Vec3> Hull::body_vertices() const {
  std::vector<Vec3> all;
  for (const auto& vs : vertices_) all.insert(all.end(), vs.begin(), vs.end());
  return all;
}

void Hull::finish_pieces() {
  vertices_.clear();
  piece_volume_.clear();
  piece_centroid_.clear();
  for (const auto& piece : body_pieces()) {
    const Polyhedron P = clip(piece);
    piece_volume_.push_back(P.volume());
    piece_centroid_.push_back(P.centroid());
    piece_poly_.push_back(P);
    std::vector<Vec3> vs;
    for (const auto& f : P.faces)
      for (const auto& v : f) {
        bool dup = false;
        for (const auto& u : vs)
          if ((u - v).squaredNorm() < 1e-24) { dup = true; break; }
        if (!dup) vs.push_back(v);
      }
    vertices_.push_back(std::move(vs));
  }
}

double Hull::volume() const {
  double v = 0.0;
  for (const double pv : piece_volume_) v += pv;
  return v;
}

Aabb Hull::body_bounds() const {
  Aabb b;
  for (const auto& vs : vertices_)
    for (const auto& v : vs) b.expand(v);
  return b;
}

Polyhedron Hull::piece_polyhedron_at(std::size_t i, const Vec3& x_cog, const Mat3& R) const {
  Polyhedron P = piece_poly_[i];
  for (auto& f : P.faces)
    for (Vec3& v : f) v = x_cog + R * v;
  return P;
}

void Hull::pieces_at(const Vec3& x_cog, const Quat& q, std::vector<ConvexPiece>& out) const {
  const auto& bp = body_pieces();
  for (std::size_t i = 0; i < bp.size(); ++i) out.push_back(transform_piece(bp[i], vertices_[i], x_cog, q));
}

HullCut Hull::cut_at(const Vec3& x_cog, const Quat& q, double z_w, bool below) const {
  const auto& bp = body_pieces();
  const Mat3 R = q.normalized().toRotationMatrix();
  const Plane level = below ? Plane{Vec3::UnitZ(), z_w} : Plane{-Vec3::UnitZ(), -z_w};
  HullCut c;
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < bp.size(); ++i) {
    // the piece's z-range at the pose: wholly on the kept side (strictly), on the other, or cut
    double zlo = 1e300, zhi = -1e300;
    for (const Vec3& v : vertices_[i]) {
      const double z = x_cog.z() + R.row(2).dot(v);
      zlo = std::min(zlo, z);
      zhi = std::max(zhi, z);
    }
    const double tol = 1e-9 * (1.0 + std::abs(z_w) + (zhi - zlo));
    const bool kept = below ? zhi < z_w - tol : zlo > z_w + tol;
    const bool gone = below ? zlo > z_w + tol : zhi < z_w - tol;
    if (gone) continue;
    if (kept) {
      c.volume += piece_volume_[i];
      m += piece_volume_[i] * (x_cog + R * piece_centroid_[i]);
      continue;
    }
    const HalfSpaceCut h = cut_by_plane(piece_poly_[i], x_cog, R, level);
    c.volume += h.volume;
    m += h.moment;
    c.waterplane_area += h.cap_area;
  }
  if (c.volume > 0.0) c.centroid = m / c.volume;
  return c;
}

double Hull::dry_projected_area(const Vec3& x_cog, const Quat& q, double z_w, const Vec3& dir) const {
  std::vector<ConvexPiece> ps;
  pieces_at(x_cog, q, ps);
  // Half the sum of |A_f·d| over the dry part's surface faces (the faces two pieces share are
  // inside the hull): exact when every line along d meets that surface at most twice.
  const Vec3 d = dir.normalized();
  double a = 0.0;
  const Mat3 R = q.normalized().toRotationMatrix();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const ConvexPiece& p = ps[i];
    if (p.bounds.hi.z() <= z_w) continue;  // wholly under water
    Polyhedron P = piece_polyhedron_at(i, x_cog, R);
    P.clip(Plane{-Vec3::UnitZ(), -z_w}, static_cast<int>(p.planes.size()));
    for (std::size_t f = 0; f < P.faces.size(); ++f) {
      const int on = face_plane(p, P.tags[f], P.faces[f]);
      if (on >= 0 && !p.surface(on)) continue;
      a += 0.5 * std::abs(P.area_vector(f).dot(d));
    }
  }
  return a;
}

}  // namespace sl::geo
