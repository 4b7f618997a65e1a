// Placing a moving solid (thesis 3.2.1, DESIGN.md step 2): the body's pieces at its new pose, the
// apertures of canal ∪ body re-clipped only around the old and the new pose (ApertureBuilder),
// F_bⁿ kept over those cells for the swept-volume continuity and the advection.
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
  region_ = widen(g_, range_union(old_region, builder_->region_of(moving)), 1);
  save_fb_start();  // F_bⁿ where the update can change it
  builder_->update(moving);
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
        const double fb0 = fb_start(i, j, k);
        const double dv = g_.cell_volume(i, j, k) * (ap_.Fb[c] - fb0);
        sum += dv;
        sum_abs += std::abs(dv);
        if (fb0 >= minFb && ap_.Fb[c] < minFb) ++dead;
      }
  st_.swept_volume = sum;
  st_.swept_volume_abs = sum_abs;
  st_.reclipped_cells = builder_->last_recomputed_cells();
  st_.dead_cells = dead;
  body_ = body;
  moved_ = true;
}

void FreeSurfaceFlow::save_fb_start() {
  const CellRange& r = region_;
  fb_start_.clear();
  if (r.empty()) {
    fb_start_lin_ = {1, 0};
    return;
  }
  fb_start_.reserve(r.count());
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i) fb_start_.push_back(ap_.Fb(i, j, k));
  fb_start_lin_ = {g_.idx(r.lo[0], r.lo[1], r.lo[2]), g_.idx(r.hi[0], r.hi[1], r.hi[2])};
}

// F_bⁿ⁺¹ outside region_, the saved F_bⁿ inside, and the periodic images: bitwise F_bⁿ, whose
// ghosts were the same images of its interior (non-periodic ghosts never change).
void FreeSurfaceFlow::fill_fb_start(Field& out) const {
  out.copy_values(ap_.Fb);
  const CellRange& r = region_;
  std::size_t n = 0;
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i) out(i, j, k) = fb_start_[n++];
  comm_.exchange_ghosts(out);
}

}  // namespace sl
