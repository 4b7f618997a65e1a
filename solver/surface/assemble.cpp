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

// Components of the pressure unknowns joined by non-zero coefficients that have no Dirichlet
// coefficient (water trapped between hull, sleigh and quay, or a closed tank) have a pressure
// defined up to a constant and a right-hand side that a squeezed pocket can make incompatible.
// Each gets its mean of b removed (the continuity defect spread evenly) and one cell pinned to
// its current pressure with the weight of its largest coefficient: regular, no spike, and the
// pressure level continuous in time. Returns the number of such components.
int FreeSurfaceFlow::solve_pockets() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  // Visited flags in the extrapolation's state (dead until the extrapolation resets it): 1 seen
  // by the search of its component, 2 seen again by the pass that corrects a pocket.
  if (known_.size() != g_.size()) known_ = LabelField(g_, Where::Cell, "known", 0);
  known_.fill(0);
  std::uint8_t* seen = known_.data();
  const Field* C[3] = {&op_.cx, &op_.cy, &op_.cz};
  // Depth-first search from c0 over the cells joined by a non-zero coefficient that carry the
  // mark `from`, marking them `to`; visit(c) for each in the order they leave the stack. The
  // stack lives in s_.u (dead from the right-hand side to the correction): each cell is pushed
  // at most once, and storage indices are exact as doubles.
  double* stack = s_.u.data();
  // Without a periodic direction the neighbours are c ± stride: a ghost cell is then never
  // active (the assembly marks interior cells only and exchanges the flags of periodic images
  // alone), so the search does not leave the domain, and it visits the cells in the same order
  // as by (i, j, k).
  const bool by_stride = !per[0] && !per[1] && !per[2];
  const double* CF[3] = {op_.cx.data(), op_.cy.data(), op_.cz.data()};
  const std::uint8_t* act = op_.active.data();
  auto search = [&](std::size_t c0, std::uint8_t from, std::uint8_t to, auto&& visit) {
    std::size_t top = 0;
    stack[top++] = static_cast<double>(c0);
    seen[c0] = to;
    while (top > 0) {
      const std::size_t c = static_cast<std::size_t>(stack[--top]);
      visit(c);
      if (by_stride) {
        for (int d = 0; d < 3; ++d) {
          if (n[static_cast<std::size_t>(d)] == 1) continue;
          const std::size_t sd = g_.stride(d);
          for (int o = -1; o <= 1; o += 2) {
            const std::size_t nb = o < 0 ? c - sd : c + sd;
            const double cf = CF[d][o < 0 ? nb : c];  // the face between them has the lower index
            if (!(cf > 0.0) || !act[nb] || seen[nb] != from) continue;
            seen[nb] = to;
            stack[top++] = static_cast<double>(nb);
          }
        }
        continue;
      }
      const std::array<int, 3> id = g_.ijk(c);
      for (int d = 0; d < 3; ++d) {
        const std::size_t ds = static_cast<std::size_t>(d);
        if (n[ds] == 1) continue;
        for (int o = -1; o <= 1; o += 2) {
          std::array<int, 3> q = id;
          q[ds] = wrap_index(q[ds] + o, n[ds], per[ds]);
          if (q[ds] < 0 || q[ds] >= n[ds]) continue;
          std::array<int, 3> f = o < 0 ? q : id;  // the face between them has the lower index
          const double cf = (*C[d])(f[0], f[1], f[2]);
          const std::size_t nb = g_.idx(q[0], q[1], q[2]);
          if (!(cf > 0.0) || !op_.active[nb] || seen[nb] != from) continue;
          seen[nb] = to;
          stack[top++] = static_cast<double>(nb);
        }
      }
    }
  };
  int pockets = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c0 = g_.idx(i, j, k);
        if (!act[c0] || seen[c0]) continue;
        // one search: is there a Dirichlet coefficient, and (for a pocket) Σ b in search order,
        // the cell count and the lowest index
        bool dirichlet = false;
        double sum = 0.0;
        std::size_t count = 0, pin = c0;
        search(c0, 0, 1, [&](std::size_t c) {
          dirichlet = dirichlet || op_.dirichlet[c] > 0.0;
          sum += rhs_[c];
          ++count;
          pin = std::min(pin, c);
        });
        if (dirichlet) continue;
        ++pockets;
        const double mean = sum / static_cast<double>(count);
        search(c0, 1, 2, [&](std::size_t c) { rhs_[c] -= mean; });
        const auto [pi, pj, pk] = g_.ijk(pin);
        const double w = std::max({op_.cx(pi - 1, pj, pk), op_.cx(pi, pj, pk), op_.cy(pi, pj - 1, pk), op_.cy(pi, pj, pk),
                                   op_.cz(pi, pj, pk - 1), op_.cz(pi, pj, pk)});
        op_.dirichlet[pin] += w;
        rhs_[pin] += w * s_.p[pin];
      }
  return pockets;
}

}  // namespace sl
