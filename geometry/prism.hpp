// A right prism along x of a regular polygon (a circular section approximated by a convex
// piece), with the corners the moving-solid machinery wants beside each piece.
#pragma once
#include "geometry/convex.hpp"

#include <vector>

namespace sl::geo {

struct PrismPiece {
  ConvexPiece piece;
  std::vector<Vec3> vertices;  // the prism's corners
};

// `sides` sides around the x axis, radius R to the vertices, |x| <= half_len; rotated so that
// the flats face ±y and ±z when sides % 4 == 0.
PrismPiece polygon_prism(int sides, double R, double half_len);

}  // namespace sl::geo
