// One polygon-prism piece as a Hull (geometry/prism_hull.hpp).
#include "geometry/prism_hull.hpp"

#include "geometry/prism.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sl::geo {

PrismHull::PrismHull(int sides, double R, double half_len) {
  if (sides < 3 || !(R > 0.0) || !(half_len > 0.0)) throw std::invalid_argument("PrismHull: sides >= 3, R, half_len > 0");
  PrismPiece p = polygon_prism(sides, R, half_len);
  corners_ = std::move(p.vertices);
  for (const Vec3& v : corners_) half_width_ = std::max(half_width_, std::abs(v.y()));
  body_.push_back(std::move(p.piece));
  finish_pieces();
}

std::vector<Vec3> PrismHull::keel_points() const {
  double zmin = 1e300;
  for (const Vec3& v : corners_) zmin = std::min(zmin, v.z());
  return lowest_points(corners_, 1e-12 * (1.0 + std::abs(zmin)));
}

}  // namespace sl::geo
