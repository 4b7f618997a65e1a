#include "geometry/prism.hpp"

#include <cmath>

namespace sl::geo {

PrismPiece polygon_prism(int sides, double R, double half_len) {
  PrismPiece out;
  ConvexPiece& p = out.piece;
  const double a = R * std::cos(M_PI / sides);  // apothem
  for (int s = 0; s < sides; ++s) {
    const double th = 2.0 * M_PI * s / sides;
    p.planes.push_back({Vec3(0.0, std::cos(th), std::sin(th)), a});
    const double tv = th + M_PI / sides;
    for (double x : {-half_len, half_len}) out.vertices.emplace_back(x, R * std::cos(tv), R * std::sin(tv));
  }
  p.planes.push_back({Vec3(1.0, 0.0, 0.0), half_len});
  p.planes.push_back({Vec3(-1.0, 0.0, 0.0), half_len});
  for (const Vec3& x : out.vertices) p.bounds.expand(x);
  return out;
}

}  // namespace sl::geo
