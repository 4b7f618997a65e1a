// Inside test of a union of convex pieces.
#include "geometry/solid.hpp"

namespace sl::geo {
bool Solid::inside(const Vec3& x) const {
  std::vector<ConvexPiece> ps;
  pieces(ps);
  for (const auto& p : ps)
    if (p.inside(x)) return true;
  return false;
}
}  // namespace sl::geo
