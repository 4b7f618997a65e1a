// Hull placement and hydrostatic cuts: body-frame convex pieces moved rigidly to the pose
// (x_G, q), submerged/dry parts below/above a flat level by exact clipping (volume and centre
// of buoyancy for the launch model, thesis 2.1; dry shadow areas for the wind, eqs. 2.53–2.62).
#include "geometry/hull.hpp"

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

std::vector<Vec3> Hull::body_vertices() const {
  std::vector<Vec3> all;
  for (const auto& vs : vertices_) all.insert(all.end(), vs.begin(), vs.end());
  return all;
}

void Hull::finish_pieces() {
  vertices_.clear();
  for (const auto& piece : body_pieces()) {
    const Polyhedron P = clip(piece);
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
  for (const auto& piece : body_pieces()) v += clip(piece).volume();
  return v;
}

Aabb Hull::body_bounds() const {
  Aabb b;
  for (const auto& vs : vertices_)
    for (const auto& v : vs) b.expand(v);
  return b;
}

void Hull::pieces_at(const Vec3& x_cog, const Quat& q, std::vector<ConvexPiece>& out) const {
  const auto& bp = body_pieces();
  for (std::size_t i = 0; i < bp.size(); ++i) out.push_back(transform_piece(bp[i], vertices_[i], x_cog, q));
}

HullCut Hull::cut_at(const Vec3& x_cog, const Quat& q, double z_w, bool below) const {
  std::vector<ConvexPiece> ps;
  pieces_at(x_cog, q, ps);
  const Plane level = below ? Plane{Vec3::UnitZ(), z_w} : Plane{-Vec3::UnitZ(), -z_w};
  HullCut c;
  Vec3 m = Vec3::Zero();
  for (const auto& p : ps) {
    const Polyhedron P = clip(p, {level});
    const double v = P.volume();
    c.volume += v;
    m += v * P.centroid();
    c.waterplane_area += area_on_plane(P, level, static_cast<int>(p.planes.size()));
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
  for (const auto& p : ps) {
    const Polyhedron P = clip(p, {Plane{-Vec3::UnitZ(), -z_w}});
    for (std::size_t f = 0; f < P.faces.size(); ++f) {
      const int on = face_plane(p, P.tags[f], P.faces[f]);
      if (on >= 0 && !p.surface(on)) continue;
      a += 0.5 * std::abs(P.area_vector(f).dot(d));
    }
  }
  return a;
}

}  // namespace sl::geo
