// Placing a moving solid (thesis 3.2.1, DESIGN.md step 2): the body's pieces at its new pose, the
// apertures of canal ∪ body re-clipped only around the old and the new pose (ApertureBuilder),
// F_bⁿ kept for the swept-volume continuity and the advection.
#include "geometry/hull.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <cmath>

namespace sl {

std::vector<geo::ConvexPiece> FreeSurfaceFlow::body_pieces() const {
  std::vector<geo::ConvexPiece> out;
  if (!builder_) return out;
  for (std::size_t p = builder_->static_pieces().size(); p < pieces_now_.size(); ++p) out.push_back(pieces_now_[p]);
  return out;
}

void FreeSurfaceFlow::place_body(const RigidState& body) {
  phase(FreeSurfacePhase::Place);
  const CellRange old_region = builder_->last_region();
  pieces_old_.swap(pieces_now_);
  pieces_now_ = builder_->static_pieces();
  std::vector<geo::ConvexPiece> moving;
  moving.reserve(body_geom_.pieces.size());
  for (std::size_t p = 0; p < body_geom_.pieces.size(); ++p)
    moving.push_back(geo::transform_piece(body_geom_.pieces[p], body_geom_.vertices[p], body.x, body.q));
  pieces_now_.insert(pieces_now_.end(), moving.begin(), moving.end());
  Fb_old_ = ap_.Fb;  // F_bⁿ (a copy: 8 B per cell, cheaper than tracking the changed cells)
  builder_->update(moving);
  region_ = widen(g_, range_union(old_region, builder_->last_region()), 1);
  // Σ V (F_bⁿ⁺¹ − F_bⁿ): zero for a rigid motion (the clipped volumes of the body add to its
  // volume exactly); serial in index order, so the same for any thread count. The same pass
  // counts the cells the body covered.
  double sum = 0.0, sum_abs = 0.0;
  int dead = 0;
  const double minFb = vof_.opt.min_Fb;
  const CellRange& r = region_;
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
        const std::size_t c = g_.idx(i, j, k);
        const double dv = g_.cell_volume(i, j, k) * (ap_.Fb[c] - Fb_old_[c]);
        sum += dv;
        sum_abs += std::abs(dv);
        if (Fb_old_[c] >= minFb && ap_.Fb[c] < minFb) ++dead;
      }
  st_.swept_volume = sum;
  st_.swept_volume_abs = sum_abs;
  st_.reclipped_cells = builder_->last_recomputed_cells();
  st_.dead_cells = dead;
  body_ = body;
  moved_ = true;
}

}  // namespace sl
