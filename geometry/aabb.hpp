// Axis-aligned boxes: grid cells, bounding boxes of solid pieces.
#pragma once
#include "geometry/vec.hpp"
#include <algorithm>

namespace sl::geo {
struct Aabb {
  Vec3 lo = Vec3::Constant(1e300);
  Vec3 hi = Vec3::Constant(-1e300);
  bool empty() const { return (hi.array() < lo.array()).any(); }
  bool overlaps(const Aabb& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
  bool contains(const Vec3& p) const { return (lo.array() <= p.array()).all() && (p.array() <= hi.array()).all(); }
  void expand(const Vec3& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  double volume() const { return empty() ? 0.0 : (hi - lo).prod(); }
};
}  // namespace sl::geo
