// Assembly of the pressure system of a free-surface step (3.18): the operator over the pressure
// cells with the ghost-fluid Dirichlet terms, its right-hand side with the moving solid's
// swept volume, small cut cells merged into a neighbour, and pockets without a free surface made
// regular. One assembly serves the filled and the free-surface flows.
#include "solver/flow/momentum_kernels.hpp"
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <array>

namespace sl {

using fs_detail::wrap;

// Two passes over the cells instead of the filled-flow assembly, two label passes, finalize and
// the right-hand side (about ten passes over the operator's arrays). The coefficient of a face
// is A S/Δc between two active cells, the active cells are the pressure cells with an open face;
// across a Dirichlet face (always open between two open cells) the geometric coefficient over θ
// goes to the diagonal and, times p_interface, to b. Ghost coefficients and flags stay 0 (never
// written) or are periodic images.
std::size_t FreeSurfaceFlow::assemble_system(double dt, std::size_t& n_dirichlet) {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  const std::array<int, 3> hi{last_face(g_, 0), last_face(g_, 1), last_face(g_, 2)};
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  Field* C[3] = {&op_.cx, &op_.cy, &op_.cz};
  const Field& Fb = ap_.Fb;
  // face (d; q) with q in range (q[d] in [-1, n-1]): the open-face test and A S/Δc of the
  // filled operator; faces off the range [0, hi] (walls) are closed
  auto face_in_range = [&](int d, std::array<int, 3>& q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap(q[ds], n[ds], per[ds]);
    return q[ds] >= 0 && q[ds] <= hi[ds];
  };
  auto right_of = [&](int d, std::array<int, 3> q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap(q[ds] + 1, n[ds], per[ds]);
    return q;
  };
  auto open_face = [&](int d, std::array<int, 3> q) {
    if (!face_in_range(d, q)) return false;
    const auto r = right_of(d, q);
    return (*A[d])(q[0], q[1], q[2]) > 0.0 && Fb(q[0], q[1], q[2]) > 0.0 && Fb(r[0], r[1], r[2]) > 0.0;
  };
  auto coefficient = [&](int d, const std::array<int, 3>& q) {  // q in range, face open
    const std::size_t e1 = static_cast<std::size_t>((d + 1) % 3), e2 = static_cast<std::size_t>((d + 2) % 3);
    const double S = g_.axis(static_cast<int>(e1)).h(q[e1]) * g_.axis(static_cast<int>(e2)).h(q[e2]);
    return (*A[d])(q[0], q[1], q[2]) * S / g_.axis(d).dc(q[static_cast<std::size_t>(d)]);
  };
  // small cut cells of a moving solid are merged into a neighbour (merge_small_cells)
  const double small_fb = moved_ ? opt_.small_cell : 0.0;
  auto small = [&](int i, int j, int k) {
    if (!(small_fb > 0.0)) return false;
    const double f = Fb(i, j, k);
    return f < small_fb && f != Fb_old_(i, j, k);
  };
  // 1. active cells: pressure cells that are open with an open face
  std::size_t unknowns = 0;
#pragma omp parallel for collapse(2) reduction(+ : unknowns)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        bool a = pcell_(i, j, k) && Fb(i, j, k) > 0.0 && !small(i, j, k);
        bool any = false;
        for (int d = 0; d < 3 && a && !any; ++d) {
          std::array<int, 3> lo{i, j, k};
          lo[static_cast<std::size_t>(d)] -= 1;
          any = open_face(d, lo) || open_face(d, {i, j, k});
        }
        a = a && any;
        op_.active(i, j, k) = a ? 1 : 0;
        unknowns += a ? 1 : 0;
      }
  comm_.exchange_periodic(op_.active);
  // 2. coefficients of every cell's high faces, Dirichlet coefficient and right-hand side
  const double scale = -fluid_.rho / dt;
  const double* q[3] = {star_.u.data(), star_.v.data(), star_.w.data()};
  const double* Af[3] = {ap_.Ax.data(), ap_.Ay.data(), ap_.Az.data()};
  const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
  std::size_t nd = 0;
#pragma omp parallel for collapse(2) reduction(+ : nd)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g_.idx(i, j, k);
        const bool a = op_.active[c] != 0;
        double dsum = 0.0;
        for (int d = 0; d < 3; ++d) {
          std::array<int, 3> f{i, j, k};
          if (f[static_cast<std::size_t>(d)] <= hi[static_cast<std::size_t>(d)]) {
            const auto r = right_of(d, f);
            (*C[d])[c] = a && op_.active(r[0], r[1], r[2]) && open_face(d, f) ? coefficient(d, f) : 0.0;
          }
          if (!pcell_[c]) continue;
          std::array<int, 3> lo{i, j, k};
          lo[static_cast<std::size_t>(d)] -= 1;
          const double tl = dirichlet_theta(d, lo[0], lo[1], lo[2]), th = dirichlet_theta(d, i, j, k);
          // a Dirichlet face is a wet face, hence open between two open cells (the mask's
          // F_b >= min_Fb > 0); the test keeps that explicit
          if (tl > 0.0) {
            face_in_range(d, lo);  // the periodic image of a face −1
            dsum += open_face(d, lo) ? coefficient(d, lo) / tl : 0.0;
            ++nd;
          }
          if (th > 0.0) {
            dsum += open_face(d, f) ? coefficient(d, f) / th : 0.0;
            ++nd;
          }
        }
        op_.dirichlet[c] = a ? dsum : 0.0;
        double b = 0.0;
        if (a) {
          const double hx = g_.x().h(i), hy = g_.y().h(j), hz = g_.z().h(k);
          b = scale * flow::net_outflow(q, Af, st, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
          b += dsum * interface_pressure(c);
          if (moved_) b += swept_source(c, dt);
        }
        rhs_[c] = b;
      }
  comm_.exchange_periodic(op_.cx);
  comm_.exchange_periodic(op_.cy);
  comm_.exchange_periodic(op_.cz);
  if (per[0] || per[1] || per[2]) {  // rhs_ held the net outflow with its periodic images
    const int ng = Grid::ng;
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int j = -ng; j < ny + ng; ++j)
        for (int i = -ng; i < nx + ng; ++i)
          if (i < 0 || i >= nx || j < 0 || j >= ny || k < 0 || k >= nz) rhs_(i, j, k) = 0.0;
  }
  n_dirichlet = nd;
  if (moved_) st_.merged_cells = merge_small_cells(dt);
  st_.pockets = solve_pockets();
  return unknowns;
}

// The moving solid's term of b: the discrete continuity V_c (F_bⁿ⁺¹ − F_bⁿ)/δt + Σ_f A_f S_f u_f
// = 0 with uⁿ⁺¹ = ũ − (δt/ρ) G p gives b = −(ρ/δt)(D ũ + V_c (F_bⁿ⁺¹ − F_bⁿ)/δt).
double FreeSurfaceFlow::swept_source(std::size_t c, double dt) const {
  const double dF = ap_.Fb[c] - Fb_old_[c];
  if (dF == 0.0) return 0.0;
  const std::array<int, 3> id = g_.ijk(c);
  return -fluid_.rho / dt * g_.cell_volume(id[0], id[1], id[2]) * dF / dt;
}

// Cells the moving solid covers this step (F_bⁿ >= min_Fb > F_bⁿ⁺¹, every face closed) and, when
// FreeSurfaceOptions::small_cell > 0, pressure cells with F_bⁿ⁺¹ < small_cell whose F_b changed,
// are not unknowns: the volume they lose or gain, V (F_bⁿ⁺¹ − F_bⁿ), and for a small cell the net
// outflow of ũ through its faces (which keep ũ), go to the right-hand side of the active
// face-neighbour with the largest open face (for a covered cell, the largest open volume), so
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
        const bool covered = Fb_old_[c] >= minFb && f < minFb;
        const bool small = opt_.small_cell > 0.0 && pcell_[c] && f >= minFb && f < opt_.small_cell && f != Fb_old_[c];
        if (!covered && !small) continue;
        const int id[3] = {i, j, k};
        std::size_t best = c;
        double best_w = 0.0;
        for (int d = 0; d < 3; ++d) {
          if (g_.n(d) == 1) continue;
          const std::size_t sd = g_.stride(d);
          const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
          const double S = g_.axis(e1).h(id[e1]) * g_.axis(e2).h(id[e2]);
          for (int side = 0; side < 2; ++side) {
            if (side == 0 ? id[d] == 0 : id[d] == g_.n(d) - 1) continue;
            const std::size_t nb = side ? c + sd : c - sd;
            if (!op_.active[nb]) continue;
            const double w = covered ? ap_.Fb[nb] : (*A[d])[side ? c : c - sd] * S;
            if (w > best_w) {
              best_w = w;
              best = nb;
            }
          }
        }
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
  if (seen_.size() != g_.size()) seen_.assign(g_.size(), 0);
  std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
  const Field* C[3] = {&op_.cx, &op_.cy, &op_.cz};
  std::vector<std::size_t> stack, comp;
  int pockets = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c0 = g_.idx(i, j, k);
        if (!op_.active[c0] || seen_[c0]) continue;
        comp.clear();
        stack.assign(1, c0);
        seen_[c0] = 1;
        bool dirichlet = false;
        while (!stack.empty()) {
          const std::size_t c = stack.back();
          stack.pop_back();
          comp.push_back(c);
          dirichlet = dirichlet || op_.dirichlet[c] > 0.0;
          const std::array<int, 3> id = g_.ijk(c);
          for (int d = 0; d < 3; ++d) {
            const std::size_t ds = static_cast<std::size_t>(d);
            if (n[ds] == 1) continue;
            for (int o = -1; o <= 1; o += 2) {
              std::array<int, 3> q = id;
              q[ds] = wrap(q[ds] + o, n[ds], per[ds]);
              if (q[ds] < 0 || q[ds] >= n[ds]) continue;
              std::array<int, 3> f = o < 0 ? q : id;  // the face between them has the lower index
              const double cf = (*C[d])(f[0], f[1], f[2]);
              const std::size_t nb = g_.idx(q[0], q[1], q[2]);
              if (!(cf > 0.0) || !op_.active[nb] || seen_[nb]) continue;
              seen_[nb] = 1;
              stack.push_back(nb);
            }
          }
        }
        if (dirichlet) continue;
        ++pockets;
        double sum = 0.0;
        for (std::size_t c : comp) sum += rhs_[c];
        const double mean = sum / static_cast<double>(comp.size());
        for (std::size_t c : comp) rhs_[c] -= mean;
        const std::size_t pin = *std::min_element(comp.begin(), comp.end());
        const auto [pi, pj, pk] = g_.ijk(pin);
        const double w = std::max({op_.cx(pi - 1, pj, pk), op_.cx(pi, pj, pk), op_.cy(pi, pj - 1, pk), op_.cy(pi, pj, pk),
                                   op_.cz(pi, pj, pk - 1), op_.cz(pi, pj, pk)});
        op_.dirichlet[pin] += w;
        rhs_[pin] += w * s_.p[pin];
      }
  return pockets;
}

}  // namespace sl
