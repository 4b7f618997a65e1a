// Boundary conditions of the flow core: ghost velocities for no-slip, free-slip, moving-lid and
// periodic domain sides (thesis 3.2.2, velocities at the domain boundary), and the default
// momentum face mask (faces with a positive edge aperture, thesis 3.2.1).
#include "solver/flow/flow_state.hpp"

#include <algorithm>

namespace sl {

FlowBoundary FlowBoundary::walls(const Grid& g) { return walls(Comm(g)); }

FlowBoundary FlowBoundary::walls(const Comm& comm) {
  const Grid& g = comm.grid();
  FlowBoundary b;
  for (int d = 0; d < 3; ++d) {
    const bool periodic = d == 0 ? comm.x_periodic() : g.axis(d).periodic();
    for (int hi = 0; hi < 2; ++hi) b.at(d, hi).kind = periodic ? SideKind::Periodic : SideKind::NoSlip;
  }
  if (comm.nx_global() == 1 && !comm.x_periodic())  // 2D (one cell in x): no shear across x
    b.at(0, 0).kind = b.at(0, 1).kind = SideKind::FreeSlip;
  return b;
}

FaceMask open_face_mask(const Grid& g, const Comm& comm, const Apertures& ap) {
  FaceMask m(g);
  const Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
  Field Fb = ap.Fb;  // periodic images and the neighbouring slabs' planes for the neighbour test
  comm.exchange_ghosts(Fb);
  for (int d = 0; d < 3; ++d) {
    const std::size_t sd = g.stride(d);
    LabelField& md = m.at(d);
    const Field& Ad = *A[d];
    const int lo[3] = {0, 0, 0};
    int hi[3] = {g.nx() - 1, g.ny() - 1, g.nz() - 1};
    hi[d] = last_face(comm, d);
#pragma omp parallel for collapse(2)
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const std::size_t f = g.idx(i, j, k);
          md[f] = (Ad[f] > 0.0 && Fb[f] > 0.0 && Fb[f + sd] > 0.0) ? 1 : 0;
        }
    comm.exchange_ghosts(md);
  }
  return m;
}

namespace {

// Reference to f at position a along axis d and (b, c) along the two other axes (in x, y, z order).
template <int d>
inline double& at(Field& f, int a, int b, int c) {
  if constexpr (d == 0) return f(a, b, c);
  else if constexpr (d == 1) return f(b, a, c);
  else return f(b, c, a);
}

// The ghosts of f beyond the domain walls of axis d: the low side when lo_wall, the high side
// when hi_wall (a slab's inner ends keep the ghosts the exchange brought).
template <int d>
void wall_ghosts_along(const Grid& g, const SideBc& bc_lo, const SideBc& bc_hi, bool lo_wall, bool hi_wall, int q,
                       Field& f) {
  const int ng = Grid::ng;
  const int n = g.n(d);
  const int o1 = (d == 0) ? 1 : 0, o2 = (d == 2) ? 1 : 2;  // the two other axes
  const int n1 = g.n(o1), n2 = g.n(o2);
  const bool normal = (q == d);
  const SideBc* sides[2] = {&bc_lo, &bc_hi};
  bool slip[2];
  double U[2];
  for (int hi = 0; hi < 2; ++hi) {
    slip[hi] = sides[hi]->kind == SideKind::FreeSlip;
    U[hi] = (sides[hi]->kind == SideKind::MovingLid && !normal) ? sides[hi]->wall_velocity[q] : 0.0;
  }
  // both sides in one pass over the rows (each row's ghosts depend only on that row; the low
  // side first, as the high side may read a low ghost when n < 3)
#pragma omp parallel for collapse(2)
  for (int c = -ng; c < n2 + ng; ++c)
    for (int b = -ng; b < n1 + ng; ++b) {
      if (normal) {
        // wall face: index -1 (lo) or n-1 (hi); ghosts mirrored with opposite sign
        if (lo_wall) {
          at<d>(f, -1, b, c) = 0.0;
          for (int gi = 2; gi <= ng; ++gi) at<d>(f, -gi, b, c) = -at<d>(f, std::min(gi - 2, n - 2), b, c);
        }
        if (hi_wall) {
          at<d>(f, n - 1, b, c) = 0.0;
          for (int gi = 1; gi <= ng; ++gi) at<d>(f, n - 1 + gi, b, c) = -at<d>(f, std::max(n - 1 - gi, -1), b, c);
        }
      } else {
        for (int gi = 1; gi <= ng && lo_wall; ++gi) {
          const int in = std::min(gi - 1, n - 1);  // interior image of ghost -gi (lo side)
          const double ui = at<d>(f, in, b, c);
          at<d>(f, -gi, b, c) = slip[0] ? ui : 2.0 * U[0] - ui;
        }
        for (int gi = 1; gi <= ng && hi_wall; ++gi) {
          const int in = std::min(gi - 1, n - 1);
          const double ui = at<d>(f, n - 1 - in, b, c);
          at<d>(f, n - 1 + gi, b, c) = slip[1] ? ui : 2.0 * U[1] - ui;
        }
      }
    }
}

void wall_ghosts(const Grid& g, const SideBc& lo, const SideBc& hi, bool lo_wall, bool hi_wall, int d, int q, Field& f) {
  if (d == 0) wall_ghosts_along<0>(g, lo, hi, lo_wall, hi_wall, q, f);
  else if (d == 1) wall_ghosts_along<1>(g, lo, hi, lo_wall, hi_wall, q, f);
  else wall_ghosts_along<2>(g, lo, hi, lo_wall, hi_wall, q, f);
}

}  // namespace

void apply_velocity_bc(const Grid& g, const Comm& comm, const FlowBoundary& bc, Field& u, Field& v, Field& w) {
  Field* vel[3] = {&u, &v, &w};
  for (int q = 0; q < 3; ++q) comm.exchange_ghosts(*vel[q]);
  for (int d = 0; d < 3; ++d) {
    const bool lo_wall = comm.domain_edge(d, 0), hi_wall = comm.domain_edge(d, 1);
    if (!lo_wall && !hi_wall) continue;
    for (int q = 0; q < 3; ++q) wall_ghosts(g, bc.at(d, 0), bc.at(d, 1), lo_wall, hi_wall, d, q, *vel[q]);
  }
}

}  // namespace sl
