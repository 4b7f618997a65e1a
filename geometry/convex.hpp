// Convex solid pieces as intersections of half-spaces, and their exact intersection with grid
// cells and cell faces (thesis 3.2.1: the volume aperture F_b and edge apertures A_x, A_y, A_z).
// Exact for planar faces; continuous (hence smooth in time) as a piece moves.
#pragma once
#include "geometry/aabb.hpp"
#include <vector>

namespace sl::geo {

// The half-space {x : n·x <= d}; n need not be normalised.
struct Plane {
  Vec3 n;
  double d;
  double eval(const Vec3& x) const { return n.dot(x) - d; }  // <= 0 inside
};

// A bounded convex piece of solid: the intersection of its planes. `bounds` encloses it.
struct ConvexPiece {
  std::vector<Plane> planes;
  Aabb bounds;
  bool inside(const Vec3& x) const {
    for (const auto& p : planes)
      if (p.eval(x) > 0.0) return false;
    return true;
  }
};

// |cell ∩ piece|: volume of an axis-aligned box clipped by a convex piece (m³).
double clipped_volume(const Aabb& cell, const ConvexPiece& piece);

// Area of the axis-aligned rectangle {x_axis = coord, lo <= x <= hi in the two other axes}
// inside the piece (m²). `face` is the rectangle as a degenerate box (lo[axis] == hi[axis]).
double clipped_area(int axis, const Aabb& face, const ConvexPiece& piece);

}  // namespace sl::geo
