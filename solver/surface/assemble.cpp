// Assembly of the pressure system of a free-surface step (3.18): the operator over the pressure
// cells with the ghost-fluid Dirichlet terms, its right-hand side with the moving solid's
// swept volume, small cut cells merged into a neighbour, and pockets without a free surface made
// regular. The operator and b come from the assembly the filled flow uses too.
#include "solver/flow/momentum_kernels.hpp"
#include "solver/flow/pressure_assembly.hpp"
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace sl {

using fs_detail::wrap_index;

// The shared assembly (solver/flow/pressure_assembly.hpp) with this flow's cells: the unknowns
// are the pressure cells (small cut cells of a moving solid left out when merging is on), the
// Dirichlet faces are the ghost-fluid faces toward empty cells, and the moving solid adds its
// swept volume to b; then the small cells are merged and the pockets made regular.
std::size_t FreeSurfaceFlow::assemble_system(double dt, std::size_t& n_dirichlet) {
  struct Cells {
    const FreeSurfaceFlow& f;
    double dt;
    double small_fb;
    static constexpr bool dirichlet() { return true; }
    bool unknown(int i, int j, int k) const {
      if (!f.pcell_(i, j, k)) return false;
      if (!(small_fb > 0.0)) return true;
      const double fb = f.ap_.Fb(i, j, k);
      return !(fb < small_fb && fb != f.fb_start(i, j, k));
    }
    bool pressure_cell(std::size_t c) const { return f.pcell_[c] != 0; }
    double theta(int d, int i, int j, int k) const { return f.dirichlet_theta(d, i, j, k); }
    double interface_pressure(std::size_t c) const { return f.interface_pressure(c); }
    bool has_source() const { return f.moved_; }
    double source(std::size_t c) const { return f.swept_source(c, dt); }
  };
  // small cut cells of a moving solid are merged into a neighbour (merge_small_cells)
  const Cells cells{*this, dt, moved_ ? opt_.small_cell : 0.0};
  const std::size_t unknowns = assemble_pressure_operator(g_, comm_, ap_, cells, op_, n_dirichlet);
  build_pressure_rhs(op_, ap_, star_, dt, fluid_.rho, cells, rhs_);
  add_carried_volume(dt);  // the coupled step's last offset (coupled_step.cpp); none otherwise
  if (moved_) st_.merged_cells = merge_small_cells(dt);
  st_.pockets = solve_pockets();
  return unknowns;
}

// The moving solid's term of b: the discrete continuity V_c (F_bⁿ⁺¹ − F_bⁿ)/δt + Σ_f A_f S_f u_f
// = 0 with uⁿ⁺¹ = ũ − (δt/ρ) G p gives b = −(ρ/δt)(D ũ + V_c (F_bⁿ⁺¹ − F_bⁿ)/δt).
double FreeSurfaceFlow::swept_source(std::size_t c, double dt) const {
  const double dF = ap_.Fb[c] - fb_start(c);
  if (dF == 0.0) return 0.0;
  const std::array<int, 3> id = g_.ijk(c);
  return -fluid_.rho / dt * g_.cell_volume(id[0], id[1], id[2]) * dF / dt;
}

// Cells the moving solid covers this step (F_bⁿ >= min_Fb > F_bⁿ⁺¹, every face closed) and, when
// FreeSurfaceOptions::small_cell > 0, pressure cells with F_bⁿ⁺¹ < small_cell whose F_b changed,
// are not unknowns: the volume they lose or gain, V (F_bⁿ⁺¹ − F_bⁿ), and for a small cell the net
// outflow of ũ through its faces (which keep ũ), go to the right-hand side of the active
// face-neighbour with the largest open face (for a covered cell, the one the hull moves toward), so
// the pressure cells still balance the whole swept volume (Σ b = 0 over a closed pocket) and the
// water of a covered cell, handed to its neighbours by the advection's bound repair, leaves
// through them. A small cell's pressure is its target's. Returns the number of cells handed over.
int FreeSurfaceFlow::merge_small_cells(double dt) {
  merged_.clear();
  merged_into_.clear();
  if (region_.empty()) return 0;
  const double minFb = vof_.opt.min_Fb;
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  const double* q[3] = {star_.u.data(), star_.v.data(), star_.w.data()};
  const double* Af[3] = {ap_.Ax.data(), ap_.Ay.data(), ap_.Az.data()};
  const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
  const CellRange& r = region_;
  for (int k = r.lo[2]; k <= r.hi[2]; ++k)
    for (int j = r.lo[1]; j <= r.hi[1]; ++j)
      for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
        const std::size_t c = g_.idx(i, j, k);
        const double f = ap_.Fb[c];
        const double f0 = fb_start(i, j, k);
        const bool covered = f0 >= minFb && f < minFb;
        const bool small = opt_.small_cell > 0.0 && pcell_[c] && f >= minFb && f < opt_.small_cell && f != f0;
        if (!covered && !small) continue;
        const int id[3] = {i, j, k};
        // the hull's velocity at the cell: a covered cell's water is pushed ahead of the hull,
        // so its volume goes to the open neighbour the hull moves toward (weighted by that
        // neighbour's open volume); the largest open volume when the hull does not move toward any
        const Vec3 xc(g_.x().centre(i), g_.y().centre(j), g_.z().centre(k));
        const Vec3 vb = body_.v + body_.omega.cross(xc - body_.x);
        std::size_t best = c, best_any = c;
        double best_w = 0.0, best_any_w = 0.0;
        for (int d = 0; d < 3; ++d) {
          if (g_.n(d) == 1) continue;
          const std::size_t sd = g_.stride(d);
          const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
          const double S = g_.axis(e1).h(id[e1]) * g_.axis(e2).h(id[e2]);
          for (int side = 0; side < 2; ++side) {
            if (side == 0 ? id[d] == 0 : id[d] == g_.n(d) - 1) continue;
            const std::size_t nb = side ? c + sd : c - sd;
            if (!op_.active[nb]) continue;
            const double toward = covered ? std::max(0.0, (side ? 1.0 : -1.0) * vb[d]) : 1.0;
            const double w = covered ? ap_.Fb[nb] : (*A[d])[side ? c : c - sd] * S;
            if (toward * w > best_w) {
              best_w = toward * w;
              best = nb;
            }
            if (w > best_any_w) {
              best_any_w = w;
              best_any = nb;
            }
          }
        }
        if (best == c) best = best_any;
        if (best == c) continue;  // no active neighbour: the advection's bound repair alone
        double b = swept_source(c, dt);
        if (small) {
          // the face shared with `best` cancels against best's own term
          const double hx = g_.x().h(i), hy = g_.y().h(j), hz = g_.z().h(k);
          b += -fluid_.rho / dt * flow::net_outflow(q, Af, st, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
        }
        rhs_[best] += b;
        if (small) {
          merged_.push_back(c);
          merged_into_.push_back(best);
        }
      }
  return static_cast<int>(merged_.size());
}

}  // namespace sl
