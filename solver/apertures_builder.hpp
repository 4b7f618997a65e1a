// Apertures of a static solid (canal, quays) plus moving solids (the hull) placed every time
// step: only the cells and faces within the moving pieces' bounding boxes (at the previous and
// the new pose) are recomputed (thesis 3.2.1; DESIGN.md step 2). No second whole-grid copy of
// the static apertures is kept: the previous pose's cells get their static values back by
// clipping them with the static pieces alone.
#pragma once
#include "solver/apertures.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace sl {

// Index range of cells [lo, hi] (inclusive) per axis; empty if any hi < lo.
struct CellRange {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
  std::size_t count() const {
    return empty() ? 0 : static_cast<std::size_t>(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
  }
};

// The smallest range holding a and b (either may be empty).
CellRange range_union(const CellRange& a, const CellRange& b);
// r widened by `pad` cells, clamped to the interior of g.
CellRange widen(const Grid& g, const CellRange& r, int pad);

// Cells (interior only) whose boxes overlap `b`, widened by `pad` cells.
CellRange cells_overlapping(const Grid& g, const geo::Aabb& b, int pad = 0);

// Recompute F_b, A_x, A_y, A_z in the cells/faces of `region` (interior cells; faces attached to
// them) and the labels of `region` widened by one cell, for the solid `pieces`; the rest of `ap`
// is left as it is. Ghosts of periodic directions are refreshed. compute_apertures is this on
// the whole grid after resetting ghosts and walls.
void compute_apertures_in(const Grid& g, const Comm& comm, const std::vector<geo::ConvexPiece>& pieces,
                          const CellRange& region, Apertures& ap);

struct PreparedPieces;  // apertures.cpp: the pieces' cell ranges and overlapping pairs

// Owns the apertures it updates (so that it knows which cells the previous pose touched).
class ApertureBuilder {
 public:
  ApertureBuilder(const Grid& g, const Comm& comm, std::vector<geo::ConvexPiece> static_pieces);
  // Apertures of static ∪ moving: the neighbourhoods of the previous and the new moving pieces
  // are recomputed, everything else keeps the static values. Returns apertures().
  const Apertures& update(const std::vector<geo::ConvexPiece>& moving);
  const Apertures& apertures() const { return current_; }
  const std::vector<geo::ConvexPiece>& static_pieces() const { return static_pieces_; }
  // Open fraction of face `axis` with index idx (−1 … n−1 along axis, interior across it) for
  // the static pieces alone: bitwise the value compute_apertures gives for them (0 on a wall).
  double static_face_aperture(int axis, std::array<int, 3> idx) const;
  // The cells update(moving) recomputes: those of this grid overlapping the moving pieces' bounds.
  CellRange region_of(const std::vector<geo::ConvexPiece>& moving) const;
  std::size_t last_recomputed_cells() const { return last_cells_; }
  // Cells of this grid overlapping the moving pieces' bounds at the last update.
  CellRange last_region() const;

 private:
  // The whole grid's cells overlapping the moving pieces' bounds, in this grid's indices: on an
  // x slab the x range may extend beyond its ends (the faces and labels at a slab end depend on
  // the neighbour's cells).
  CellRange reach_of(const std::vector<geo::ConvexPiece>& moving) const;
  // The ranges of old_r outside new_r (whole-grid ranges as reach_of's), to be given back their
  // static values with their faces and labels.
  using RestoreJob = CellRange;
  void restore(const CellRange& old_r, const CellRange& new_r, std::vector<RestoreJob>& jobs) const;
  const Grid* g_;
  const Comm* comm_;
  Axis whole_x_;  // the whole grid's x axis (the slab's own on one rank)
  std::vector<geo::ConvexPiece> static_pieces_;
  std::shared_ptr<const PreparedPieces> static_prep_;  // immutable, shared by copies
  Apertures current_;
  CellRange last_reach_;
  std::size_t last_cells_ = 0;
};

}  // namespace sl
