// Volume and edge apertures of the cut-cell grid (thesis 3.2.1): F_b is the open (non-solid)
// fraction of each cell's volume, A_x, A_y, A_z the open fractions of its faces (located like
// u, v, w). Geometry labels: F if F_b >= 1/2, B if F_b < 1/2 and a face-neighbour is F, else X.
#pragma once
#include "geometry/convex.hpp"
#include "solver/comm.hpp"
#include "solver/field.hpp"

#include <cstdint>
#include <vector>

namespace sl {

enum GeomLabel : std::uint8_t { kGeomF = 0, kGeomB = 1, kGeomX = 2 };

struct Apertures {
  Field Fb, Ax, Ay, Az;
  LabelField label;
  Apertures() = default;
  explicit Apertures(const Grid& g)
      : Fb(g, Where::Cell, "F_b", 1.0), Ax(g, Where::FaceX, "A_x", 1.0), Ay(g, Where::FaceY, "A_y", 1.0),
        Az(g, Where::FaceZ, "A_z", 1.0), label(g, Where::Cell, "geometry_label", kGeomF) {}
};

// Fill `ap` for the solid made of `pieces` (union; pieces of one solid have disjoint interiors,
// overlaps between solids are clipped so F_b, A >= 0). Faces on a non-periodic domain edge
// are walls (A = 0 there); ghost cells are solid unless periodic.
void compute_apertures(const Grid& g, const Comm& comm, const std::vector<geo::ConvexPiece>& pieces, Apertures& ap);

}  // namespace sl
