// The solid world as a union of convex pieces: the canal (quays, taluses, slopes, bottom) and
// the bodies (hulls). Pieces of one Solid have disjoint interiors, so their clipped volumes add.
#pragma once
#include "geometry/convex.hpp"
#include <memory>
#include <string>
#include <vector>

namespace sl::geo {

class Solid {
 public:
  virtual ~Solid() = default;
  // Append this solid's convex pieces (disjoint interiors) to `out`.
  virtual void pieces(std::vector<ConvexPiece>& out) const = 0;
  virtual std::string name() const = 0;
  bool inside(const Vec3& x) const;
};

}  // namespace sl::geo
