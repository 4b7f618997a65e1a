// Box hull of Van Hooren's experiments (thesis Appendix A, Figure A.1): one convex piece of six
// planes in the body frame (origin at G: KG above the keel, IG/JG from the box centre).
#include "geometry/box_hull.hpp"

#include <stdexcept>

namespace sl::geo {

BoxHull::BoxHull(const BoxHullParams& p) : p_(p) {
  if (!(p.l_v > 0 && p.b_v > 0 && p.h_v > 0)) throw std::invalid_argument("BoxHull: l_v, b_v, h_v must be > 0");
  lo_ = Vec3(-0.5 * p.l_v - p.IG, -0.5 * p.b_v - p.JG, -p.KG);
  hi_ = Vec3(0.5 * p.l_v - p.IG, 0.5 * p.b_v - p.JG, p.h_v - p.KG);
  ConvexPiece b;
  for (int a = 0; a < 3; ++a) {
    b.planes.push_back({Vec3::Unit(a), hi_[a]});
    b.planes.push_back({-Vec3::Unit(a), -lo_[a]});
  }
  b.bounds = Aabb{lo_, hi_};
  body_.push_back(std::move(b));
  finish_pieces();
}

ConvexPiece BoxHull::piece_at(const Vec3& x_cog, const Quat& q) const {
  return transform_piece(body_[0], body_piece_vertices()[0], x_cog, q);
}

std::vector<Vec3> BoxHull::keel_points() const {
  return {Vec3(lo_.x(), lo_.y(), lo_.z()), Vec3(hi_.x(), lo_.y(), lo_.z()), Vec3(hi_.x(), hi_.y(), lo_.z()),
          Vec3(lo_.x(), hi_.y(), lo_.z())};
}

}  // namespace sl::geo
