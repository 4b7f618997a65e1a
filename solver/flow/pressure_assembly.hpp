// The one assembly of the pressure system of the projection (thesis (3.16)–(3.18)) that the
// filled and the free-surface flows share: the operator D_h^F G_h over the unknown cells with
// c_f = A_f S_f / Δc_f, the ghost-fluid Dirichlet terms of the free surface, and the
// right-hand side b = −(ρ/δt) D_h ũ + (Dirichlet terms) + (the moving solid's swept volume).
// What differs between the flows is a `Cells` policy:
//   bool unknown(int i, int j, int k)   the cell may be an unknown (it still needs an open face)
//   bool pressure_cell(std::size_t c)    its Dirichlet faces count (a free-surface S cell)
//   double theta(int d, int i, int j, int k)   fraction θ of the centre distance across face
//                                        (d; i,j,k) that lies in the water; 0 for no Dirichlet face
//   double interface_pressure(std::size_t c)   p0 (+ σκ) at the interface of cell c
//   bool has_source()                    whether source is asked at all
//   double source(std::size_t c)         extra term of b_c
//   static constexpr bool dirichlet()    false: pressure_cell, theta and interface_pressure are
//                                        never asked and need not exist (a filled domain)
#pragma once
#include "solver/apertures.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/flow/momentum_kernels.hpp"
#include "solver/plane_shares.hpp"
#include "solver/pressure/poisson_operator.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sl {

// Two passes over the cells. 1: active = unknown cells with an open face (A_f > 0 between two
// cells with F_b > 0). 2: the coefficient of each cell's high faces (A S/Δc between two active
// cells, else 0), and across each Dirichlet face of a pressure cell (always open between two
// open cells) the geometric coefficient over θ on the diagonal. Ghost coefficients and flags are
// 0 or periodic images, so the operator needs no finalize. Returns the number of unknowns and
// counts the Dirichlet faces in n_dirichlet.
template <class Cells>
std::size_t assemble_pressure_operator(const Grid& g, const Comm& comm, const Apertures& ap, const Cells& cells,
                                       PoissonOperator& op, std::size_t& n_dirichlet) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  // the faces that join two cells of this process or its ghosts: [flo, hi] along each axis (a
  // periodic face −1 is wrapped to n−1 first; a slab's face −1 is its west neighbour's)
  const std::array<int, 3> flo{first_joining_face(comm, 0), first_joining_face(comm, 1), first_joining_face(comm, 2)};
  const std::array<int, 3> hi{last_face(comm, 0), last_face(comm, 1), last_face(comm, 2)};
  const Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
  Field* C[3] = {&op.cx, &op.cy, &op.cz};
  const Field& Fb = ap.Fb;
  // face (d; q) with q[d] in [-1, n-1]: faces off the range [flo, hi] (walls) are closed
  auto face_in_range = [&](int d, std::array<int, 3>& q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap_index(q[ds], n[ds], per[ds]);
    return q[ds] >= flo[ds] && q[ds] <= hi[ds];
  };
  auto right_of = [&](int d, std::array<int, 3> q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap_index(q[ds] + 1, n[ds], per[ds]);
    return q;
  };
  auto open_face = [&](int d, std::array<int, 3> q) {
    if (!face_in_range(d, q)) return false;
    const auto r = right_of(d, q);
    return (*A[d])(q[0], q[1], q[2]) > 0.0 && Fb(q[0], q[1], q[2]) > 0.0 && Fb(r[0], r[1], r[2]) > 0.0;
  };
  auto coefficient = [&](int d, const std::array<int, 3>& q) {  // q in range, face open
    const std::size_t e1 = static_cast<std::size_t>((d + 1) % 3), e2 = static_cast<std::size_t>((d + 2) % 3);
    const double S = g.axis(static_cast<int>(e1)).h(q[e1]) * g.axis(static_cast<int>(e2)).h(q[e2]);
    // (x: the whole axis' centre distance, the serial bits across a slab's periodic wrap)
    const double dc = d == 0 ? comm.whole_x_axis().dc(comm.x_global(q[0])) : g.axis(d).dc(q[static_cast<std::size_t>(d)]);
    return (*A[d])(q[0], q[1], q[2]) * S / dc;
  };
  // A walled domain (no periodic direction) takes the same tests and the same arithmetic on
  // storage indices, without wrapping each face's index (the general form was 6 % of a 2D
  // coupled step): the face below cell c along d is c − s_d, its right cell c; the face above is
  // c itself, its right cell c + s_d.
  const bool walled = !per[0] && !per[1] && !per[2];
  const std::ptrdiff_t s[3] = {1, static_cast<std::ptrdiff_t>(g.stride(1)), static_cast<std::ptrdiff_t>(g.stride(2))};
  const double* Ad[3] = {ap.Ax.data(), ap.Ay.data(), ap.Az.data()};
  const double* FB = Fb.data();
  const std::uint8_t* act = op.active.data();
  // open_face(d, q) on a walled domain for the face q_d of cell c's column (q_d in [-1, n−1]);
  // `at` is the face's storage index (its left cell)
  auto open_walled = [&](int d, int qd, std::ptrdiff_t at) {
    return qd >= flo[static_cast<std::size_t>(d)] && qd <= hi[static_cast<std::size_t>(d)] && Ad[d][at] > 0.0 && FB[at] > 0.0 && FB[at + s[d]] > 0.0;
  };
  // 1. active cells
  std::size_t unknowns = 0;
#pragma omp parallel for collapse(2) reduction(+ : unknowns)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(g.idx(i, j, k));
        const int q[3] = {i, j, k};
        bool a = cells.unknown(i, j, k) && FB[c] > 0.0;
        bool any = false;
        for (int d = 0; d < 3 && a && !any; ++d) {
          if (walled) {
            any = open_walled(d, q[d] - 1, c - s[d]) || open_walled(d, q[d], c);
            continue;
          }
          std::array<int, 3> lo{i, j, k};
          lo[static_cast<std::size_t>(d)] -= 1;
          any = open_face(d, lo) || open_face(d, {i, j, k});
        }
        a = a && any;
        op.active(i, j, k) = a ? 1 : 0;
        unknowns += a ? 1 : 0;
      }
  comm.exchange_ghosts(op.active);
  // 2. coefficients of every cell's high faces and the Dirichlet coefficient, the planes shared
  // by their unknowns (plane_shares.hpp); a tenth of an unknown for each other cell
  const std::vector<double> cum = flagged_work(g, act, last_cells(g).data());
  std::size_t nd = 0;
#pragma omp parallel reduction(+ : nd)
  for_plane_share(cum, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g.idx(i, j, k);
        const bool a = act[c] != 0;
        for (int d = 0; d < 3; ++d) {
          std::array<int, 3> f{i, j, k};
          if (f[static_cast<std::size_t>(d)] > hi[static_cast<std::size_t>(d)]) continue;
          if (walled) {
            const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(c);
            (*C[d])[c] = a && act[at + s[d]] && open_walled(d, f[static_cast<std::size_t>(d)], at) ? coefficient(d, f) : 0.0;
            continue;
          }
          const auto r = right_of(d, f);
          (*C[d])[c] = a && op.active(r[0], r[1], r[2]) && open_face(d, f) ? coefficient(d, f) : 0.0;
        }
        double dsum = 0.0;
        if constexpr (Cells::dirichlet()) {
          for (int d = 0; d < 3 && cells.pressure_cell(c); ++d) {
            std::array<int, 3> f{i, j, k};
            std::array<int, 3> lo{i, j, k};
            lo[static_cast<std::size_t>(d)] -= 1;
            const double tl = cells.theta(d, lo[0], lo[1], lo[2]), th = cells.theta(d, i, j, k);
            // a Dirichlet face is a wet face, hence open between two open cells; the test keeps
            // that explicit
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
        }
        op.dirichlet[c] = a ? dsum : 0.0;
      }
  });
  comm.exchange_ghosts(op.cx);
  comm.exchange_ghosts(op.cy);
  comm.exchange_ghosts(op.cz);
  n_dirichlet = nd;
  return unknowns;
}

// b_c = −(ρ/δt) Σ_f ±A_f S_f ũ_f (the net outflow of ũ through the open faces of active cell c)
// + d_c p_interface + source_c; 0 in inactive cells and ghosts. Call after the operator (d_c is
// its Dirichlet coefficient).
template <class Cells>
void build_pressure_rhs(const PoissonOperator& op, const Apertures& ap, const FlowState& star, double dt, double rho,
                        const Cells& cells, Field& b) {
  const Grid& g = *op.grid;
  const double* q[3] = {star.u.data(), star.v.data(), star.w.data()};
  const double* Af[3] = {ap.Ax.data(), ap.Ay.data(), ap.Az.data()};
  const std::ptrdiff_t s[3] = {1, static_cast<std::ptrdiff_t>(g.stride(1)), static_cast<std::ptrdiff_t>(g.stride(2))};
  const double scale = -rho / dt;
  b.fill(0.0);
  // the planes shared by their unknowns, as the operator's coefficients
  const int ny = g.ny(), nx = g.nx();
  const std::vector<double> cum = flagged_work(g, op.active.data(), last_cells(g).data());
#pragma omp parallel
  for_plane_share(cum, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g.idx(i, j, k);
        if (!op.active[c]) continue;
        const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
        double v = scale * flow::net_outflow(q, Af, s, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
        if constexpr (Cells::dirichlet()) {
          if (op.dirichlet[c] != 0.0) v += op.dirichlet[c] * cells.interface_pressure(c);
        }
        if (cells.has_source()) v += cells.source(c);
        b[c] = v;
      }
  });
}

// The filled domain's policy: every open cell is an unknown, no free surface, an optional
// source field.
struct FilledCells {
  static constexpr bool dirichlet() { return false; }
  const Field* src = nullptr;
  bool unknown(int, int, int) const { return true; }
  bool has_source() const { return src != nullptr; }
  double source(std::size_t c) const { return (*src)[c]; }
};

}  // namespace sl
