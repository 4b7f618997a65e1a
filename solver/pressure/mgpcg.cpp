// Multigrid-preconditioned CG for (3.18) (thesis 3.2.3 solves it by SOR; this is the fast
// replacement). Cycle: ν red-black Gauss–Seidel sweeps (red, black) from a zero guess; residual
// restricted by R = Pᵀ, P piecewise constant over the 2, 4 or 8 children (semi-coarsening:
// direction d is halved only while 1.5 h_d ≤ max h, so dx/dy = 12 cells first coarsen in y, z);
// coarse operator = P0 Galerkin face sums (A_c = PᵀAP: a coarse face sums the fine faces crossing
// it, the Dirichlet terms add) with each halved direction's coefficients (and the Dirichlet
// terms) scaled by 1/2, the rediscretisation factor h_f/h_c that P0 Galerkin misses; γ coarse
// cycles (γ = 2, a W-cycle, keeps P0's convergence level-independent); coarsest level by
// CHOLMOD; ν black-red sweeps after (the adjoint), so the cycle is a symmetric preconditioner.
#include "solver/pressure/mgpcg.hpp"

#include "solver/plane_shares.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

// The coarse levels are float and level 0 is double (Level::single); their kernels are templates
// over the level's precision, and the promotions of float values to double in them are the
// intent (sums and residuals in double), not an accident: -Wdouble-promotion is off here.
#pragma GCC diagnostic ignored "-Wdouble-promotion"

namespace sl {

namespace {

// Levels with less work than this (kw.back(): active cells plus a fraction of the others, see
// compute_plane_work_t; cells for the passes over every cell, such as the setup's) run their
// loops on one thread: a fork/join costs more than the work, and on a loaded machine each
// barrier can cost a scheduler time slice. With the passive wait (app/main.cpp) a parallel
// region costs about 15 us and a barrier 7 us on a 2-vCPU VM, against some 60 us of one
// thread's pass over 32k cells. Counted by work, a coarse level that is mostly air (the canal's
// water fills under half of the box) stays on one thread. The results do not depend on it: the
// sums are per plane in plane order.
constexpr double kParallelWork = 32768.0;
double cells_of(const std::array<int, 3>& n) { return static_cast<double>(n[0]) * n[1] * n[2]; }

// A thread's planes [k0, k1) of a level: plane_share(L.kw, t, nt), contiguous slabs of about
// equal work (kw: prefix sums of the per-plane work). Every kernel of a level uses the same
// slabs, so each thread keeps working
// on the planes it touched last (in its own cache): with round-robin planes for some kernels and
// slabs for others, small levels spent more time moving cache lines between the cores than
// computing (2D, 21k cells: the 2-thread solve was slower than the 1-thread one).

// Every kernel of a level, the restriction, the prolongation and the CG passes included, takes
// the smoother's work slabs, so that each thread keeps working on the planes it touched last (in
// its own cache): planes dealt round-robin to the kernels that stream the cells would move their
// cache lines between the cores. The kernels skip the rows and planes without an active cell
// (Level::rows, Level::planes), so the streaming kernels' work lies where the smoother's does.

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
inline int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// Inside a parallel region: f(k) for this thread's planes (its work slab) of a level with work
// prefix kw.
template <class Fn>
void for_my_planes(const std::vector<double>& kw, Fn&& f) {
  const auto [k0, k1] = plane_share(kw, thread_id(), thread_count());
  for (int k = k0; k < k1; ++k) f(k);
}

// f() on a team of threads when `par` and more than one thread is available, else directly on
// this thread (thread_id() 0 of thread_count() 1; an orphaned barrier is then a no-op). libgomp
// ends every parallel region, a team of one included, with a futex wake of the region's barrier:
// a system call (1-3 us on the VMs measured), and a W-cycle enters several regions per level
// visit: 2D 2a coupled 160x60 made 450 such calls per step, 7 % of a one-thread run.
template <class F>
void region(bool par, F&& f) {
#ifdef _OPENMP
  if (par && omp_get_max_threads() > 1) {
#pragma omp parallel
    f();
    return;
  }
#endif
  f();
}

// Deterministic reduction over the interior of a level-0 field: row(k, part) adds plane k's
// terms into part[i] per x plane i (nx of them; one in the 2D layout), summed by
// Comm::sum_partials: independent of the thread and the rank count, as Comm::sum_cells.
template <class RowFn>
double plane_sum(const Comm& comm, const std::vector<double>& kw, int nx, int nz, RowFn&& row) {
  thread_local std::vector<double> part;  // this caller's partials, kept: no allocation per sum
  const std::size_t snx = static_cast<std::size_t>(nx);
  part.assign(snx * static_cast<std::size_t>(nz), 0.0);
  double* pk = part.data();  // (the team's threads write the caller's partials)
  region(kw.back() > kParallelWork, [&] { for_my_planes(kw, [&](int k) { row(k, pk + snx * static_cast<std::size_t>(k)); }); });
  return comm.sum_partials(part);
}

// 1/diagonal of cell c if it is active with a positive diagonal, else 0 (the smoother leaves such
// cells alone). The smoother computes it from the coefficients it streams anyway (plus the
// Dirichlet term) instead of reading a stored inverse: 8 bytes per cell and level less, and the
// sweeps are bound by memory traffic, not by the division.
// T: the precision of the level's coefficients (summed in double).
template <class T>
inline double inverse_diagonal(const T* CX, const T* CY, const T* CZ, const T* D, const std::uint8_t* act, std::ptrdiff_t c,
                               std::ptrdiff_t sy, std::ptrdiff_t sz) {
  const double dg = static_cast<double>(CX[c - 1]) + CX[c] + CY[c - sy] + CY[c] + CZ[c - sz] + CZ[c] + D[c];
  return (act[c] && dg > 0.0) ? 1.0 / dg : 0.0;
}

// The same without the x terms (Level::no_x): they are +0 + +0 at the head of the sum.
template <class T>
inline double inverse_diagonal_yz(const T* CY, const T* CZ, const T* D, const std::uint8_t* act, std::ptrdiff_t c,
                                  std::ptrdiff_t sy, std::ptrdiff_t sz) {
  const double dg = static_cast<double>(CY[c - sy]) + CY[c] + CZ[c - sz] + CZ[c] + D[c];
  return (act[c] && dg > 0.0) ? 1.0 / dg : 0.0;
}

// (A x)_c of a level with coefficients of precision T, in double: for T = double the expression
// of stencil_apply (poisson_operator.hpp), term for term.
template <class T>
inline double level_stencil(const T* cx, const T* cy, const T* cz, const T* dd, const double* x, std::ptrdiff_t c, std::ptrdiff_t sy,
                            std::ptrdiff_t sz) {
  const double xc = x[c];
  return cx[c - 1] * (xc - x[c - 1]) + cx[c] * (xc - x[c + 1]) + cy[c - sy] * (xc - x[c - sy]) + cy[c] * (xc - x[c + sy]) +
         cz[c - sz] * (xc - x[c - sz]) + cz[c] * (xc - x[c + sz]) + dd[c] * xc;
}

// The same without the x terms, for a level whose x coefficients are all 0 (Level::no_x): those
// terms are 0 · (x_c − x_n) = ±0 at the head of the sum, so a non-zero result is bitwise that of
// level_stencil.
template <class T>
inline double level_stencil_yz(const T* cy, const T* cz, const T* dd, const double* x, std::ptrdiff_t c, std::ptrdiff_t sy,
                               std::ptrdiff_t sz) {
  const double xc = x[c];
  return cy[c - sy] * (xc - x[c - sy]) + cy[c] * (xc - x[c + sy]) + cz[c - sz] * (xc - x[c - sz]) + cz[c] * (xc - x[c + sz]) +
         dd[c] * xc;
}

template <class T>
void wrap_level(const std::array<int, 3>& n, const std::array<bool, 3>& per, std::ptrdiff_t sy, std::ptrdiff_t sz,
                std::ptrdiff_t off, T* a) {
  auto at = [&](int i, int j, int k) -> T& { return a[off + i + sy * j + sz * k]; };
  if (per[0])
    for (int k = -1; k <= n[2]; ++k)
      for (int j = -1; j <= n[1]; ++j) {
        at(-1, j, k) = at(n[0] - 1, j, k);
        at(n[0], j, k) = at(0, j, k);
      }
  if (per[1])
    for (int k = -1; k <= n[2]; ++k)
      for (int i = -1; i <= n[0]; ++i) {
        at(i, -1, k) = at(i, n[1] - 1, k);
        at(i, n[1], k) = at(i, 0, k);
      }
  if (per[2])
    for (int j = -1; j <= n[1]; ++j)
      for (int i = -1; i <= n[0]; ++i) {
        at(i, j, -1) = at(i, j, n[2] - 1);
        at(i, j, n[2]) = at(i, j, 0);
      }
}

}  // namespace

// The 2D layout without x ghosts applies to grids of one x cell with no periodic direction
// whose x coefficients all vanish (walls on both x sides).
bool MgPcg::compact_layout_possible(const PoissonOperator& A) const {
  if (!mo_.compact_2d || A.comm->size() > 1) return false;
  const Grid& g = *A.grid;
  if (g.nx() != 1 || g.x().periodic() || g.y().periodic() || g.z().periodic()) return false;
  if (sing_) return false;  // make_compatible works on grid fields
  const double* CX = A.cx.data();
  for (std::size_t c = 0; c < g.size(); ++c)
    if (CX[c] != 0.0) return false;
  return true;
}

void MgPcg::exchange(const Level& L, double* a) const {
  if (L.fx) {  // level 0's x is a grid field: the Comm's exchange (slabs and wraps)
    if (a == L.fx->data() && (L.dist || L.periodic[0] || L.periodic[1] || L.periodic[2])) op_->comm->exchange_ghosts(*L.fx);
    return;
  }
  exchange_level(L, a);
}

// The ghosts of a level array: the x neighbours' planes on a slab level, then the periodic wraps
// (x only on a whole level: across slabs the exchange wraps it).
template <class T>
void MgPcg::exchange_level(const Level& L, T* a) const {
  std::array<bool, 3> per = L.periodic;
  if (L.dist) {
    op_->comm->exchange_x_planes(a, sizeof(T), L.n[0], static_cast<std::size_t>(L.sy), L.size / static_cast<std::size_t>(L.sy));
    per[0] = false;
  }
  if (per[0] || per[1] || per[2]) wrap_level(L.n, per, L.sy, L.sz, L.off, a);
}

// A slab level whose next level (coarsened as F.coarsen says) stays a slab level: every rank's
// children pairs along x are its own (its first x cell even, an even count but at the last
// rank's domain edge) and keep at least two planes. Collective.
bool MgPcg::slab_can_coarsen(const Level& F) const {
  const Comm& comm = *op_->comm;
  bool ok = F.n[0] >= 2;
  if (F.coarsen[0]) {
    const bool last = comm.rank() == comm.size() - 1;
    ok = F.x0 % 2 == 0 && (F.n[0] % 2 == 0 || (last && !F.periodic[0])) && (F.n[0] + 1) / 2 >= 2;
  }
  return comm.min(ok ? 1.0 : 0.0) > 0.5;
}

// Level l, a slab level, becomes a shell: its whole (coefficients and flags; x and b are gathered
// per cycle) goes to rank 0 as level l + 1, in the layout a single rank's level has, from which
// rank 0 builds the rest of the hierarchy. Collective.
void MgPcg::gather_level(std::size_t l) {
  const Comm& comm = *op_->comm;
  const bool root = comm.rank() == 0;
  Level G;
  {
    Level& F = lv_[l];
    F.shell = true;
    G.single = F.single;
    G.n = {F.nx_all, F.n[1], F.n[2]};
    G.h = F.h;
    G.periodic = F.periodic;
    G.nx_all = F.nx_all;
    G.bounds = {0, F.nx_all};
    G.depth = F.depth;
    G.sy = G.n[0] + 2;
    G.sz = G.sy * (G.n[1] + 2);
    G.off = 1 + G.sy + G.sz;
    G.size = static_cast<std::size_t>(G.sz) * static_cast<std::size_t>(G.n[2] + 2);
    if (root) {
      if (G.single)
        G.f_cx.assign(G.size, 0.0f), G.f_cy.assign(G.size, 0.0f), G.f_cz.assign(G.size, 0.0f), G.f_dd.assign(G.size, 0.0f);
      else
        G.s_cx.assign(G.size, 0.0), G.s_cy.assign(G.size, 0.0), G.s_cz.assign(G.size, 0.0), G.s_dd.assign(G.size, 0.0);
      G.s_x.assign(G.size, 0.0), G.s_b.assign(G.size, 0.0);
      G.s_act.assign(G.size, 0);
    }
    const std::size_t rows = F.size / static_cast<std::size_t>(F.sy), fsx = static_cast<std::size_t>(F.sy),
                      gsx = static_cast<std::size_t>(G.sy);
    auto gather = [&](const auto* from, auto& to) {
      comm.gather_planes(from, sizeof(*from), fsx, rows, F.bounds, root ? static_cast<void*>(to.data()) : nullptr, gsx);
    };
    if (G.single) {
      gather(F.cx32, G.f_cx), gather(F.cy32, G.f_cy), gather(F.cz32, G.f_cz), gather(F.dd32, G.f_dd);
    } else {
      gather(F.cx, G.s_cx), gather(F.cy, G.s_cy), gather(F.cz, G.s_cz), gather(F.dd, G.s_dd);
    }
    gather(F.act, G.s_act);
  }
  if (!root) return;
  G.bind_storage();
  // Ghosts as a single rank's level has them: zero toward walls (as allocated), wrapped otherwise.
  if (G.single) {
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.f_cx.data());
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.f_cy.data());
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.f_cz.data());
  } else {
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.s_cx.data());
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.s_cy.data());
    wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.s_cz.data());
  }
  wrap_level(G.n, G.periodic, G.sy, G.sz, G.off, G.s_act.data());
  lv_.push_back(std::move(G));
  lv_.back().bind_storage();  // after the move
}

void MgPcg::Level::bind_storage() {
  if (single)
    cx32 = f_cx.data(), cy32 = f_cy.data(), cz32 = f_cz.data(), dd32 = f_dd.data();
  else
    cx = s_cx.data(), cy = s_cy.data(), cz = s_cz.data(), dd = s_dd.data();
  x = s_x.data(), b = s_b.data(), act = s_act.data();
}

void MgPcg::setup(const PoissonOperator& A) {
  op_ = &A;
  const Grid& g = *A.grid;
  const Comm& comm = *A.comm;
  // Keep the previous hierarchy's buffers: a setup per time step then reuses them (no page
  // faults and kernel zeroing of fresh mmap'd memory each step).
  spare_ = std::move(lv_);
  lv_.clear();
  lv_.reserve(32);
  Level L0;
  for (int d = 0; d < 3; ++d) {
    L0.n[static_cast<std::size_t>(d)] = g.n(d);
    L0.periodic[static_cast<std::size_t>(d)] = g.axis(d).periodic();
    L0.h[static_cast<std::size_t>(d)] = (g.axis(d).hi() - g.axis(d).lo()) / g.n(d);
  }
  // The decomposition: level 0 is the operator's slab; its mean x spacing is the whole axis'.
  L0.dist = comm.size() > 1;
  L0.x0 = comm.x_offset();
  L0.nx_all = comm.nx_global();
  L0.bounds = comm.bounds();
  L0.periodic[0] = comm.x_periodic();
  if (L0.dist) L0.h[0] = (comm.max(g.x().hi()) - comm.min(g.x().lo())) / L0.nx_all;
  if (!spare_.empty()) {
    Level& S = spare_[0];
    L0.s_cx = std::move(S.s_cx), L0.s_cy = std::move(S.s_cy), L0.s_cz = std::move(S.s_cz), L0.s_dd = std::move(S.s_dd);
    L0.s_x = std::move(S.s_x), L0.s_b = std::move(S.s_b), L0.s_act = std::move(S.s_act);
  }
  sing_ = A.singular();
  compact_ = compact_layout_possible(A);
  if (compact_) {
    // 2D: the grid stores a ghost cell on either side of the single x cell (3 values a row of
    // 1); the hierarchy keeps its own copy without x ghosts (row stride 1 in y), a third of the
    // memory traffic per sweep. The x coefficients are 0 (walls), so the kernels' x terms read
    // y neighbours times 0.
    const int n1 = g.ny(), n2 = g.nz();
    L0.sy = 1;
    L0.sz = n1 + 2;
    L0.off = L0.sy + L0.sz;
    L0.size = static_cast<std::size_t>(L0.sz) * static_cast<std::size_t>(n2 + 2);
    L0.s_cx.assign(L0.size, 0.0), L0.s_cy.assign(L0.size, 0.0), L0.s_cz.assign(L0.size, 0.0), L0.s_dd.assign(L0.size, 0.0);
    L0.s_x.assign(L0.size, 0.0), L0.s_b.assign(L0.size, 0.0);
    L0.s_act.assign(L0.size, 0);
    const double *CY = A.cy.data(), *CZ = A.cz.data(), *DD = A.dirichlet.data();
    const std::uint8_t* ACT = A.active.data();
    const bool par = static_cast<double>(n1) * n2 > kParallelWork;
#pragma omp parallel for schedule(static) if (par)
    for (int k = -1; k <= n2; ++k)
      for (int j = -1; j <= n1; ++j) {
        const std::size_t c = L0.idx(0, j, k);
        const std::size_t f = g.idx(0, j, k);
        L0.s_cy[c] = CY[f], L0.s_cz[c] = CZ[f], L0.s_dd[c] = DD[f], L0.s_act[c] = ACT[f];
      }
    L0.cx = L0.s_cx.data(), L0.cy = L0.s_cy.data(), L0.cz = L0.s_cz.data(), L0.dd = L0.s_dd.data(), L0.act = L0.s_act.data();
    L0.x = L0.s_x.data(), L0.b = L0.s_b.data();
  } else {
    L0.sy = static_cast<std::ptrdiff_t>(g.stride(1));
    L0.sz = static_cast<std::ptrdiff_t>(g.stride(2));
    L0.off = static_cast<std::ptrdiff_t>(g.idx(0, 0, 0));
    L0.size = g.size();
    L0.cx = A.cx.data(), L0.cy = A.cy.data(), L0.cz = A.cz.data(), L0.dd = A.dirichlet.data(), L0.act = A.active.data();
  }
  lv_.push_back(std::move(L0));
  if (compact_) {  // vector moves keep their buffers, but re-point to be safe
    Level& B = lv_.back();
    B.cx = B.s_cx.data(), B.cy = B.s_cy.data(), B.cz = B.s_cz.data(), B.dd = B.s_dd.data(), B.act = B.s_act.data();
    B.x = B.s_x.data(), B.b = B.s_b.data();
  }
  for (;;) {
    Level& F = lv_.back();
    // The whole level's cell counts (a slab level holds n[0] of its nx_all x cells).
    const std::array<int, 3> N{F.nx_all, F.n[1], F.n[2]};
    const std::size_t cells = static_cast<std::size_t>(N[0]) * static_cast<std::size_t>(N[1]) * static_cast<std::size_t>(N[2]);
    bool stop = cells <= mo_.coarsest_cells;
    if (!stop) {
      double maxh = 0.0;
      for (std::size_t d = 0; d < 3; ++d)
        if (N[d] >= 2) maxh = std::max(maxh, F.h[d]);
      // Semi-coarsening: halve only the directions clearly finer than the coarsest one; when all
      // are within the limit of each other, halve all (full coarsening).
      auto can = [&](std::size_t d) { return N[d] >= 2 && (!F.periodic[d] || N[d] % 2 == 0); };
      bool any = false;
      for (std::size_t d = 0; d < 3; ++d) {
        F.coarsen[d] = (can(d) && F.h[d] * mo_.anisotropy_limit <= maxh) ? 1 : 0;
        any = any || F.coarsen[d];
      }
      if (!any)
        for (std::size_t d = 0; d < 3; ++d) {
          F.coarsen[d] = can(d) ? 1 : 0;
          any = any || F.coarsen[d];
        }
      stop = !any;
    }
    // A slab level that is the coarsest, or whose next level would not be one, is gathered onto
    // rank 0, which goes on alone (the coarsest level is factored by CHOLMOD on one rank).
    if (F.dist && (stop || !slab_can_coarsen(F))) {
      gather_level(lv_.size() - 1);
      if (comm.rank() != 0) break;
      continue;
    }
    if (stop) break;
    build_coarse(lv_.size() - 1);
  }
  for (Level& L : lv_) compute_plane_work(L);
  spare_.clear();
  // across ranks the coarsest level is rank 0's alone (the others end at the shell)
  comm.on_root([&] { setup_coarsest(); }, "mgpcg: rank 0 failed to factor the coarsest level");
  levels_ = comm.broadcast(lv_.back().depth + 1);
  bind_work_vectors(g);
}

void MgPcg::lend_workspace(const std::vector<Field*>& fields) {
  lent_ = fields;
  if (op_ != nullptr && !lv_.empty()) bind_work_vectors(*op_->grid);  // after setup: rebind now
}

// The grid CG vectors: lent fields of this grid first, own storage for the rest; none in the
// 2D layout (its CG vectors live in level 0's layout).
void MgPcg::bind_work_vectors(const Grid& g) {
  static const char* names[3] = {"mg_r", "mg_z", "mg_d"};
  Field** use[3] = {&r_, &z_, &d_};
  std::size_t next_lent = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    Field*& w = *use[i];
    w = nullptr;
    if (compact_) {
      own_[i] = Field();
      continue;
    }
    while (next_lent < lent_.size() && w == nullptr) {
      Field* f = lent_[next_lent++];
      if (f != nullptr && f->size() == g.size() && &f->grid() == &g) w = f;
    }
    if (w == nullptr) {
      if (own_[i].size() != g.size() || &own_[i].grid() != &g) own_[i] = Field(g, Where::Cell, names[i]);
      w = &own_[i];
    } else {
      own_[i] = Field();
    }
  }
}

// The prefix sums of a level's work per plane, from which every kernel takes its slabs.
void MgPcg::compute_plane_work(Level& L) {
  if (L.single)
    compute_plane_work_t<float>(L);
  else
    compute_plane_work_t<double>(L);
}

template <class T>
void MgPcg::compute_plane_work_t(Level& L) {
  const auto A = L.arrays<T>();
  const T *CX = A.cx, *CY = A.cy, *CZ = A.cz, *D = A.dd;
  const std::uint8_t* act = L.act;
  const std::ptrdiff_t sy = L.sy, sz = L.sz;
  const bool par = cells_of(L.n) > kParallelWork;
  // Work per plane: the free surface leaves the upper planes mostly inactive, so equal plane
  // counts per thread would be badly unbalanced. An inactive cell in a row with active ones still
  // costs a little (the smoother computes its inverse diagonal, the restriction its residual); a
  // row (3D) or plane without active cells is skipped by every kernel but the smoother's zero
  // initial guess: it costs its check and that pass. The same rows and planes flags drive the
  // skipping (setup() follows every change of the operator, PressureSolver); the air above the
  // canal is over half of the cells.
  L.kw.assign(static_cast<std::size_t>(L.n[2]) + 1, 0.0);
  L.rows.assign(static_cast<std::size_t>(L.n[1]) * static_cast<std::size_t>(L.n[2]), 0);
  L.planes.assign(static_cast<std::size_t>(L.n[2]), 0);
#pragma omp parallel for schedule(static) if (par)
  for (int k = 0; k < L.n[2]; ++k) {
    double w = 0.0;
    bool plane_any = false;
    for (int j = 0; j < L.n[1]; ++j) {
      const std::ptrdiff_t row = L.off + sy * j + sz * k;
      int relaxed = 0, any = 0;
      for (int i = 0; i < L.n[0]; ++i) {
        relaxed += inverse_diagonal(CX, CY, CZ, D, act, row + i, sy, sz) != 0.0 ? 1 : 0;
        any |= act[row + i];
      }
      L.rows[static_cast<std::size_t>(j) + static_cast<std::size_t>(L.n[1]) * static_cast<std::size_t>(k)] = any ? 1 : 0;
      plane_any = plane_any || any;
      w += any ? relaxed + 0.2 * (L.n[0] - relaxed) : 0.05 * L.n[0];
    }
    L.kw[static_cast<std::size_t>(k) + 1] = w;
    L.planes[static_cast<std::size_t>(k)] = plane_any ? 1 : 0;
  }
  for (std::size_t k = 1; k < L.kw.size(); ++k) L.kw[k] += L.kw[k - 1];
  L.no_x = L.n[0] == 1 && std::all_of(CX, CX + L.size, [](T v) { return v == T(0); });
}

void MgPcg::build_coarse(std::size_t l) {
  if (lv_[l].single)
    build_coarse_t<float>(l);
  else
    build_coarse_t<double>(l);
}

// Level l + 1 (float) from level l (of precision T): face sums in double, stored in float.
template <class T>
void MgPcg::build_coarse_t(std::size_t l) {
  Level C;
  C.single = true;
  if (l + 1 < spare_.size()) {  // reuse the previous setup's buffers (assign keeps capacity)
    Level& S = spare_[l + 1];
    C.f_cx = std::move(S.f_cx), C.f_cy = std::move(S.f_cy), C.f_cz = std::move(S.f_cz), C.f_dd = std::move(S.f_dd);
    C.s_x = std::move(S.s_x), C.s_b = std::move(S.s_b), C.s_act = std::move(S.s_act);
  }
  {
    const Level& F = lv_[l];
    const auto FA = F.arrays<T>();
    for (std::size_t d = 0; d < 3; ++d) {
      C.n[d] = F.coarsen[d] ? (F.n[d] + 1) / 2 : F.n[d];
      C.h[d] = F.h[d] * (F.coarsen[d] ? 2.0 : 1.0);
      C.periodic[d] = F.periodic[d];
    }
    // A slab level's children are its own (slab_can_coarsen): the coarse slab starts at x0 / 2.
    C.dist = F.dist;
    C.depth = F.depth + 1;
    C.x0 = F.coarsen[0] ? F.x0 / 2 : F.x0;
    C.nx_all = F.coarsen[0] ? (F.nx_all + 1) / 2 : F.nx_all;
    C.bounds = F.bounds;
    if (F.coarsen[0]) {
      for (int& b : C.bounds) b /= 2;
      C.bounds.back() = C.nx_all;  // (bounds is never empty: {0, n} on a whole level)
    }
    if (compact_) {  // no x ghosts (see setup)
      C.sy = 1;
      C.sz = C.n[1] + 2;
      C.off = C.sy + C.sz;
    } else {
      C.sy = C.n[0] + 2;
      C.sz = C.sy * (C.n[1] + 2);
      C.off = 1 + C.sy + C.sz;
    }
    C.size = static_cast<std::size_t>(C.sz) * static_cast<std::size_t>(C.n[2] + 2);
    C.f_cx.assign(C.size, 0.0f), C.f_cy.assign(C.size, 0.0f), C.f_cz.assign(C.size, 0.0f), C.f_dd.assign(C.size, 0.0f);
    C.s_x.assign(C.size, 0.0), C.s_b.assign(C.size, 0.0);
    C.s_act.assign(C.size, 0);
    const int c0 = F.coarsen[0], c1 = F.coarsen[1], c2 = F.coarsen[2];
    const double w0 = c0 ? 0.5 : 1.0, w1 = c1 ? 0.5 : 1.0, w2 = c2 ? 0.5 : 1.0, wd = (c0 || c1 || c2) ? 0.5 : 1.0;
    const int N0 = C.n[0], N1 = C.n[1], N2 = C.n[2];
    const bool par = cells_of(F.n) > kParallelWork;
#pragma omp parallel for collapse(2) schedule(static) if (par)
    for (int K = 0; K < N2; ++K)
      for (int J = 0; J < N1; ++J)
        for (int I = 0; I < N0; ++I) {
          const int i0 = I << c0, i1 = std::min(i0 + c0, F.n[0] - 1);
          const int j0 = J << c1, j1 = std::min(j0 + c1, F.n[1] - 1);
          const int k0 = K << c2, k1 = std::min(k0 + c2, F.n[2] - 1);
          std::uint8_t a = 0;
          double sx = 0, sy = 0, sz = 0, sd = 0;
          for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j)
              for (int i = i0; i <= i1; ++i) {
                const std::size_t f = F.idx(i, j, k);
                a = static_cast<std::uint8_t>(a | F.act[f]);
                sd += FA.dd[f];
                if (i == i1) sx += FA.cx[f];
                if (j == j1) sy += FA.cy[f];
                if (k == k1) sz += FA.cz[f];
              }
          const std::size_t c = C.idx(I, J, K);
          C.s_act[c] = a;
          C.f_cx[c] = static_cast<float>(w0 * sx), C.f_cy[c] = static_cast<float>(w1 * sy);
          C.f_cz[c] = static_cast<float>(w2 * sz), C.f_dd[c] = a ? static_cast<float>(wd * sd) : 0.0f;
        }
  }
  // Ghost faces: zero toward non-periodic edges (already), from the x neighbours on a slab level,
  // wrapped otherwise.
  exchange_level(C, C.f_cx.data());
  exchange_level(C, C.f_cy.data());
  exchange_level(C, C.f_cz.data());
  exchange_level(C, C.s_act.data());
  lv_.push_back(std::move(C));
  lv_.back().bind_storage();  // after the move (vector moves keep their buffers, but re-point to be safe)
}

void MgPcg::setup_coarsest() {
  if (lv_.back().single)
    setup_coarsest_t<float>();
  else
    setup_coarsest_t<double>();
}

template <class T>
void MgPcg::setup_coarsest_t() {
  const Level& L = lv_.back();
  const auto A = L.arrays<T>();
  auto wrap = [&](std::array<int, 3> q) {  // q wrapped for periodic directions; false if outside
    for (std::size_t d = 0; d < 3; ++d) {
      if (q[d] >= 0 && q[d] < L.n[d]) continue;
      if (!L.periodic[d]) return std::pair{false, q};
      q[d] = (q[d] + L.n[d]) % L.n[d];
    }
    return std::pair{true, q};
  };
  // The unknowns of the factorisation are the cells of a mask that holds every active cell, and
  // its pattern is every 7-point link between them, a zero entry where the link is closed, a cell
  // inactive or pinned (inactive and pinned cells: identity rows). While the mask stays the same
  // so does the pattern, and CHOLMOD keeps its symbolic analysis (AMD ordering and elimination
  // tree), which cost more than the numeric factorisation itself: with a moving hull and free
  // surface the active cells and closed faces of the coarsest level changed at two thirds of the
  // steps (2D 2a coupled, 160x60). The mask is every block of kBlock cells (per direction of more
  // than one cell) that holds an active cell: it changes only when the water enters or leaves a
  // block, and it is a function of the current operator alone (a run restarted from a checkpoint
  // factors the same pattern as the run it continues, so it stays bitwise the same). The whole
  // level as the mask cost more (the fill through the air above the water: 2D setup 5 -> 10 %);
  // blocks of 4 analysed 41 times in 462 steps (2D 2a coupled to 1 s) but their factor held
  // 1.3 MB more (50x120x50: 254 B/cell); blocks of 2: 118 analyses (316 with the active cells
  // alone), 250 B/cell (249 before).
  constexpr int kBlock = 2;
  const std::array<std::ptrdiff_t, 6> layout{L.n[0], L.n[1], L.n[2], L.sy, L.sz, L.off};
  std::array<int, 3> bs{}, nb{};
  for (std::size_t d = 0; d < 3; ++d) {
    bs[d] = L.n[d] > 1 ? kBlock : 1;
    nb[d] = (L.n[d] + bs[d] - 1) / bs[d];
  }
  const auto block = [&](int i, int j, int k) {  // the block that holds cell (i,j,k)
    return static_cast<std::size_t>(i / bs[0] + nb[0] * (j / bs[1] + nb[1] * (k / bs[2])));
  };
  coarse_block_new_.assign(static_cast<std::size_t>(nb[0]) * nb[1] * nb[2], 0);
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j)
      for (int i = 0; i < L.n[0]; ++i)
        if (L.act[L.idx(i, j, k)])
          coarse_block_new_[block(i, j, k)] = 1;
  const bool keep = coarse_layout_ == layout && coarse_index_.size() == L.size && coarse_block_new_ == coarse_block_;
  if (!keep) {
    coarse_layout_ = layout;
    coarse_block_ = coarse_block_new_;
    coarse_index_.assign(L.size, -1);
    coarse_cell_.clear();
    coarse_ijk_.clear();
    for (int k = 0; k < L.n[2]; ++k)
      for (int j = 0; j < L.n[1]; ++j)
        for (int i = 0; i < L.n[0]; ++i) {
          if (!coarse_block_[block(i, j, k)]) continue;
          const std::size_t c = L.idx(i, j, k);
          coarse_index_[c] = static_cast<std::int32_t>(coarse_cell_.size());
          coarse_cell_.push_back(c);
          coarse_ijk_.push_back({i, j, k});
        }
  }
  const std::size_t n = coarse_cell_.size();
  auto dg = [&](std::size_t c) {
    return static_cast<double>(A.cx[c - 1]) + A.cx[c] + A.cy[c - static_cast<std::size_t>(L.sy)] + A.cy[c] +
           A.cz[c - static_cast<std::size_t>(L.sz)] + A.cz[c] + A.dd[c];
  };
  // unknown across the +d face of unknown u (dir = +1) or its −d face, −1 if none
  auto neighbour = [&](std::size_t u, int d, int dir) {
    std::array<int, 3> q = coarse_ijk_[u];
    q[static_cast<std::size_t>(d)] += dir;
    const auto [in, w] = wrap(q);
    return in ? coarse_index_[L.idx(w[0], w[1], w[2])] : std::int32_t{-1};
  };
  const T* coef[3] = {A.cx, A.cy, A.cz};
  const std::ptrdiff_t stride[3] = {1, L.sy, L.sz};
  // components of active cells without a Dirichlet term get one pinned cell (the constant null
  // space); inactive and pinned unknowns are fixed at 0
  coarse_fixed_.clear();
  std::vector<char> seen(n, 0), fixed(n, 0);
  std::vector<std::size_t> stack;
  for (std::size_t u0 = 0; u0 < n; ++u0) {
    if (seen[u0]) continue;
    seen[u0] = 1;
    if (!L.act[coarse_cell_[u0]]) {
      fixed[u0] = 1;
      coarse_fixed_.push_back(u0);
      continue;
    }
    bool has_d = false;
    stack.push_back(u0);
    while (!stack.empty()) {
      const std::size_t u = stack.back();
      stack.pop_back();
      const std::size_t c = coarse_cell_[u];
      if (A.dd[c] > 0) has_d = true;
      for (int d = 0; d < 3; ++d)
        for (int dir = -1; dir <= 1; dir += 2) {
          const double cf = dir > 0 ? coef[d][c] : coef[d][static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) - stride[d])];
          if (cf == 0.0) continue;
          const std::int32_t v = neighbour(u, d, dir);
          if (v >= 0 && !seen[static_cast<std::size_t>(v)] && L.act[coarse_cell_[static_cast<std::size_t>(v)]]) {
            seen[static_cast<std::size_t>(v)] = 1;
            stack.push_back(static_cast<std::size_t>(v));
          }
        }
    }
    if (!has_d) {
      fixed[u0] = 1;
      coarse_fixed_.push_back(u0);
    }
  }
  coarse_rows_.clear(), coarse_cols_.clear(), coarse_vals_.clear();
  for (std::size_t u = 0; u < n; ++u) {
    const std::size_t c = coarse_cell_[u];
    const int r = static_cast<int>(u);
    coarse_rows_.push_back(r), coarse_cols_.push_back(r), coarse_vals_.push_back(fixed[u] ? 1.0 : dg(c));
    for (int d = 0; d < 3; ++d) {
      const std::int32_t v = neighbour(u, d, 1);
      if (v < 0) continue;
      const bool open = !fixed[u] && !fixed[static_cast<std::size_t>(v)];
      coarse_rows_.push_back(std::max(r, static_cast<int>(v)));
      coarse_cols_.push_back(std::min(r, static_cast<int>(v)));
      coarse_vals_.push_back(open ? -static_cast<double>(coef[d][c]) : 0.0);
    }
  }
  coarse_.factor(static_cast<int>(n), coarse_rows_, coarse_cols_, coarse_vals_);
  coarse_rhs_.assign(n, 0.0);
}

// x = half-sweep of `colour` from x = 0: its cells b/diag, the others 0.
template <class T>
void MgPcg::smooth_init_colour_t(const Level& L, int colour) {
  const auto A = L.arrays<T>();
  const T *CX = A.cx, *CY = A.cy, *CZ = A.cz, *D = A.dd;
  const double* B = A.b;
  const std::uint8_t* act = L.act;
  double* X = A.x;
  const std::ptrdiff_t sy = L.sy, sz = L.sz;
  const bool par = cells_of(L.n) > kParallelWork;
#pragma omp parallel for collapse(2) schedule(static) if (par)
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) {
      const std::ptrdiff_t row = L.off + sy * j + sz * k;
      for (int i = 0; i < L.n[0]; ++i) {
        const std::ptrdiff_t c = row + i;
        X[c] = (((i + L.x0 + j + k + colour) & 1) == 0) ? B[c] * inverse_diagonal(CX, CY, CZ, D, act, c, sy, sz) : 0.0;
      }
    }
}

template <class T>
void MgPcg::smooth_colour_t(const Level& L, int colour) {
  const auto A = L.arrays<T>();
  exchange(L, A.x);
  const T *CX = A.cx, *CY = A.cy, *CZ = A.cz, *D = A.dd;
  const double* B = A.b;
  const std::uint8_t* act = L.act;
  double* X = A.x;
  const std::ptrdiff_t sy = L.sy, sz = L.sz;
  const bool par = cells_of(L.n) > kParallelWork;
#pragma omp parallel for collapse(2) schedule(static) if (par)
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) {
      const std::ptrdiff_t row = L.off + sy * j + sz * k;
      for (int i = (colour + j + k + L.x0) & 1; i < L.n[0]; i += 2) {  // colours by the global parity
        const std::ptrdiff_t c = row + i;
        const double id = inverse_diagonal(CX, CY, CZ, D, act, c, sy, sz);
        if (id == 0.0) continue;
        X[c] = (B[c] + CX[c - 1] * X[c - 1] + CX[c] * X[c + 1] + CY[c - sy] * X[c - sy] + CY[c] * X[c + sy] + CZ[c - sz] * X[c - sz] +
                CZ[c] * X[c + sz]) *
               id;
      }
    }
}

// One plane k of a colour (or of the zero-guess initialisation: colour cells b/diag, the others 0).
// The plane is walked in lines along x, or in 2D (one x cell) as one line along y: lines of one
// cell would cost more than their work.
template <class T>
void MgPcg::relax_plane_t(const Level& L, int k, int colour, bool init) const {
  const auto A = L.arrays<T>();
  const T *CX = A.cx, *CY = A.cy, *CZ = A.cz, *D = A.dd;
  const double* B = A.b;
  const std::uint8_t* act = L.act;
  double* X = A.x;
  const std::ptrdiff_t sy = L.sy, sz = L.sz;
  const bool y_line = L.n[0] == 1;
  const int lines = y_line ? 1 : L.n[1], len = y_line ? L.n[1] : L.n[0];
  const std::ptrdiff_t step = y_line ? sy : 1;
  const int px = y_line ? 0 : L.x0;  // the global parity of the line's first cell
  if (!init && !L.plane_live(k)) return;  // nothing to relax
  for (int j = 0; j < lines; ++j) {  // in 2D the position t along the line is the y index
    const std::ptrdiff_t row = L.off + sy * j + sz * k;
    if (init) {
      for (int t = 0; t < len; ++t) {
        const std::ptrdiff_t c = row + step * t;
        X[c] = (((t + px + j + k + colour) & 1) == 0) ? B[c] * inverse_diagonal(CX, CY, CZ, D, act, c, sy, sz) : 0.0;
      }
      continue;
    }
    if (!y_line && !L.row_live(j, k)) continue;
    if (L.no_x) {
      // the x terms are 0 · x: the diagonal's sum starts with +0 + +0 and the update adds ±0 to
      // b, so leaving them out changes no bit of a non-zero result (and saves a fifth of the loads)
      for (int t = (colour + j + k + px) & 1; t < len; t += 2) {
        const std::ptrdiff_t c = row + step * t;
        const double id = inverse_diagonal_yz(CY, CZ, D, act, c, sy, sz);
        if (id == 0.0) continue;
        X[c] = (B[c] + CY[c - sy] * X[c - sy] + CY[c] * X[c + sy] + CZ[c - sz] * X[c - sz] + CZ[c] * X[c + sz]) * id;
      }
      continue;
    }
    for (int t = (colour + j + k + px) & 1; t < len; t += 2) {
      const std::ptrdiff_t c = row + step * t;
      const double id = inverse_diagonal(CX, CY, CZ, D, act, c, sy, sz);
      if (id == 0.0) continue;
      X[c] = (B[c] + CX[c - 1] * X[c - 1] + CX[c] * X[c + 1] + CY[c - sy] * X[c - sy] + CY[c] * X[c + sy] + CZ[c - sz] * X[c - sz] +
              CZ[c] * X[c + sz]) *
             id;
    }
  }
}

// One full red-black sweep (colour `first`, then the other) in a single pass over memory:
// plane k gets the first colour, then plane k−1 the second, which then sees final first-colour
// values on k−2, k−1, k and the first colour saw old second-colour values: bitwise the same as
// two half-sweeps. Threads own slabs of planes; the second colour of each slab's two edge planes
// (which need the neighbour slab's first colour) is done after a barrier.
void MgPcg::smooth_sweep(const Level& L, int first, bool zero_guess) {
  if (L.single)
    smooth_sweep_t<float>(L, first, zero_guess);
  else
    smooth_sweep_t<double>(L, first, zero_guess);
}

template <class T>
void MgPcg::smooth_sweep_t(const Level& L, int first, bool zero_guess) {
  // periodic or a slab level: the ghosts are exchanged between the colours
  if (!mo_.fused_sweeps || L.dist || L.periodic[0] || L.periodic[1] || L.periodic[2]) {
    if (zero_guess)
      smooth_init_colour_t<T>(L, first);
    else
      smooth_colour_t<T>(L, first);
    smooth_colour_t<T>(L, 1 - first);
    return;
  }
  const int second = 1 - first;
  const bool par = L.kw.back() > kParallelWork;
  region(par, [&] {
    // slab [k0, k1) of about 1/nt of the work (any split gives the same result)
    const auto [k0, k1] = plane_share(L.kw, thread_id(), thread_count());
    for (int k = k0; k < k1; ++k) {
      relax_plane_t<T>(L, k, first, zero_guess);
      if (k - 1 > k0) relax_plane_t<T>(L, k - 1, second, false);
    }
#pragma omp barrier
    if (k1 > k0) {
      relax_plane_t<T>(L, k0, second, false);
      if (k1 - 1 > k0) relax_plane_t<T>(L, k1 - 1, second, false);
    }
  });
}

void MgPcg::restrict_residual(const Level& F, Level& C) {
  if (F.single)
    restrict_residual_t<float>(F, C);
  else
    restrict_residual_t<double>(F, C);
}

// b_c = Pᵀ (b_f − A_f x_f): each coarse cell sums its children's residuals (computed on the fly).
template <class T>
void MgPcg::restrict_residual_t(const Level& F, Level& C) {
  const auto FA = F.arrays<T>();
  exchange(F, FA.x);
  const T *CX = FA.cx, *CY = FA.cy, *CZ = FA.cz, *D = FA.dd;
  const double *B = FA.b, *X = FA.x;
  const std::uint8_t* act = F.act;
  const std::ptrdiff_t sy = F.sy, sz = F.sz;
  const int c0 = F.coarsen[0], c1 = F.coarsen[1], c2 = F.coarsen[2];
  const int n0 = F.n[0], N0 = C.n[0];
  double* BC = C.b;
  const bool par = F.kw.back() > kParallelWork;
  auto residual_at = [&](std::ptrdiff_t c) { return B[c] - level_stencil(CX, CY, CZ, D, X, c, sy, sz); };
  // this thread's coarse planes: those whose first child plane is in its fine slab
  auto for_coarse_planes = [&](auto&& f) {
    const auto [k0, k1] = plane_share(F.kw, thread_id(), thread_count());
    for (int K = (k0 + c2) >> c2; K < ((k1 + c2) >> c2); ++K) f(K);
  };
  if (n0 == 1 && F.sy == 1) {
    // 2D layout (one x cell, rows along y contiguous): a plane's fine residuals are one
    // streaming row, folded pairwise into the coarse row; the sums run over the children in the
    // same (k, j) order as cell by cell
    region(par, [&] {
      thread_local std::vector<double> scratch;
      if (scratch.size() < static_cast<std::size_t>(F.n[1])) scratch.resize(static_cast<std::size_t>(F.n[1]));
      double* r = scratch.data();
      for_coarse_planes([&](int K) {
        const int k0 = K << c2, k1 = std::min(k0 + c2, F.n[2] - 1);
        double* a = BC + C.idx(0, 0, K);
        for (int J = 0; J < C.n[1]; ++J) a[J] = 0.0;
        for (int k = k0; k <= k1; ++k) {
          if (!F.plane_live(k)) continue;  // adds +0 to sums that start at +0
          const std::ptrdiff_t row = F.off + sz * k;
          if (F.no_x) {
#pragma omp simd
            for (int j = 0; j < F.n[1]; ++j) {
              const double res = B[row + j] - level_stencil_yz(CY, CZ, D, X, row + j, sy, sz);
              r[j] = act[row + j] ? res : 0.0;
            }
          } else {
#pragma omp simd
            for (int j = 0; j < F.n[1]; ++j) {
              const double res = residual_at(row + j);
              r[j] = act[row + j] ? res : 0.0;
            }
          }
          if (c1) {
            for (int J = 0; J < C.n[1]; ++J) {
              a[J] += r[2 * J];
              if (2 * J + 1 < F.n[1]) a[J] += r[2 * J + 1];
            }
          } else {
            for (int J = 0; J < C.n[1]; ++J) a[J] += r[J];
          }
        }
      });
    });
    return;
  }
  if (n0 == 1) {  // 2D: coarse cell by coarse cell (rows of one cell would cost more than the work)
    region(par, [&] { for_coarse_planes([&](int K) {
      const int k0 = K << c2, k1 = std::min(k0 + c2, F.n[2] - 1);
      for (int J = 0; J < C.n[1]; ++J) {
        const int j0 = J << c1, j1 = std::min(j0 + c1, F.n[1] - 1);
        double s = 0.0;
        for (int k = k0; k <= k1; ++k) {
          if (!F.plane_live(k)) continue;  // adds +0 to a sum that starts at +0
          for (int j = j0; j <= j1; ++j) {
            const std::ptrdiff_t c = F.off + sy * j + sz * k;
            s += act[c] ? residual_at(c) : 0.0;
          }
        }
        BC[C.idx(0, J, K)] = s;
      }
    }); });
    return;
  }
  // Row by row: the fine residual of a whole row (a streaming, vectorisable pass) goes into a
  // scratch row, which is then folded into the coarse row. The sums run over the children in the
  // same (k, j, i) order as cell by cell, so the result does not depend on the thread count.
  region(par, [&] {
    thread_local std::vector<double> scratch;
    if (scratch.size() < static_cast<std::size_t>(n0)) scratch.resize(static_cast<std::size_t>(n0));
    double* r = scratch.data();
    for_coarse_planes([&](int K) {
      const int k0 = K << c2, k1 = std::min(k0 + c2, F.n[2] - 1);
      for (int J = 0; J < C.n[1]; ++J) {
        const int j0 = J << c1, j1 = std::min(j0 + c1, F.n[1] - 1);
        double* a = BC + C.idx(0, J, K);
        for (int I = 0; I < N0; ++I) a[I] = 0.0;
        for (int k = k0; k <= k1; ++k)
          for (int j = j0; j <= j1; ++j) {
            // a row without active cells adds +0 to each sum (which starts at +0): skipped
            if (!F.row_live(j, k)) continue;
            const std::ptrdiff_t row = F.off + sy * j + sz * k;
#pragma omp simd
            for (int i = 0; i < n0; ++i) {
              const double res = residual_at(row + i);
              r[i] = act[row + i] ? res : 0.0;
            }
            if (c0) {
              for (int I = 0; I < N0; ++I) {
                a[I] += r[2 * I];
                if (2 * I + 1 < n0) a[I] += r[2 * I + 1];
              }
            } else {
              for (int I = 0; I < N0; ++I) a[I] += r[I];
            }
          }
      }
    });
  });
}

// x_f += P x_c on active fine cells (x is double on every level).
void MgPcg::prolong_add(const Level& C, const Level& F) {
  const int c0 = F.coarsen[0], c1 = F.coarsen[1], c2 = F.coarsen[2];
  const double* XC = C.x;
  double* X = F.x;
  const std::uint8_t* act = F.act;
  const bool par = F.kw.back() > kParallelWork;
  if (F.n[0] == 1 && F.sy == 1) {  // 2D layout: a plane is one contiguous row along y
    region(par, [&] {
      for_my_planes(F.kw, [&](int k) {
        if (!F.plane_live(k)) return;
        const std::ptrdiff_t row = F.off + F.sz * k, crow = C.off + C.sz * (k >> c2);
        for (int j = 0; j < F.n[1]; ++j)
          if (act[row + j]) X[row + j] += XC[crow + (j >> c1)];
      });
    });
    return;
  }
  region(par, [&] {
    for_my_planes(F.kw, [&](int k) {
      if (!F.plane_live(k)) return;
      for (int j = 0; j < F.n[1]; ++j) {
        if (!F.row_live(j, k)) continue;
        const std::ptrdiff_t row = F.off + F.sy * j + F.sz * k;
        const std::ptrdiff_t crow = C.off + C.sy * (j >> c1) + C.sz * (k >> c2);
        for (int i = 0; i < F.n[0]; ++i)
          if (act[row + i]) X[row + i] += XC[crow + (i >> c0)];
      }
    });
  });
}

void MgPcg::vcycle(std::size_t l, bool zero_guess) {
  Level& L = lv_[l];
  if (L.shell) {  // b (and x) to rank 0, whose whole copy of the level cycles; x back to the slabs
    const Comm& comm = *op_->comm;
    const bool root = comm.rank() == 0;
    Level* G = root ? &lv_[l + 1] : nullptr;
    const std::size_t rows = L.size / static_cast<std::size_t>(L.sy), sx = static_cast<std::size_t>(L.sy);
    const std::size_t gsx = root ? static_cast<std::size_t>(G->sy) : 0;
    comm.gather_planes(L.b, sizeof(double), sx, rows, L.bounds, root ? G->b : nullptr, gsx);
    if (!zero_guess) comm.gather_planes(L.x, sizeof(double), sx, rows, L.bounds, root ? G->x : nullptr, gsx);
    if (root) vcycle(l + 1, zero_guess);
    comm.scatter_planes(root ? G->x : nullptr, gsx, L.bounds, L.x, sizeof(double), sx, rows);
    return;
  }
  if (l + 1 == lv_.size()) {
    const std::size_t n = coarse_cell_.size();
    for (std::size_t u = 0; u < n; ++u) coarse_rhs_[u] = L.b[coarse_cell_[u]];
    for (std::size_t u : coarse_fixed_) coarse_rhs_[u] = 0.0;
    coarse_.solve(coarse_rhs_.data(), coarse_rhs_.data());
    if (zero_guess) std::fill(L.x, L.x + L.size, 0.0);
    for (std::size_t u = 0; u < n; ++u) L.x[coarse_cell_[u]] = coarse_rhs_[u];  // exact: guess irrelevant
    return;
  }
  for (int s = 0; s < mo_.pre_sweeps; ++s) smooth_sweep(L, 0, zero_guess && s == 0);
  restrict_residual(L, lv_[l + 1]);
  // γ coarse cycles (γ = 2: W-cycle); the second starts from the first's result, so the coarse
  // approximate inverse is 2B − B A_c B, symmetric like B.
  const bool coarsest_next = L.depth + 2 == levels_;
  const int gamma = coarsest_next ? 1 : std::max(1, mo_.gamma);
  for (int c = 0; c < gamma; ++c) vcycle(l + 1, c == 0);
  prolong_add(lv_[l + 1], L);
  for (int s = 0; s < mo_.post_sweeps; ++s) smooth_sweep(L, 1, false);
}

// 2D layout of level 0 (compact_): copy the interior of a grid array in (to_level0) or out.
void MgPcg::copy_level0(const double* from, double* to, bool to_level0) const {
  const Level& L0 = lv_[0];
  const Grid& g = *op_->grid;
  const int n1 = g.ny(), n2 = g.nz();
  region(static_cast<double>(n1) * n2 > kParallelWork, [&] {
    for_my_planes(L0.kw, [&](int k) {
      for (int j = 0; j < n1; ++j) {
        const std::size_t c = L0.idx(0, j, k), f = g.idx(0, j, k);
        if (to_level0)
          to[c] = from[f];
        else
          to[f] = from[c];
      }
    });
  });
}

void MgPcg::apply_preconditioner(const Field& r, Field& z) {
  if (lv_.empty()) throw std::logic_error("MgPcg: setup() first");
  Level& L0 = lv_[0];
  if (compact_) {
    copy_level0(r.data(), L0.b, true);
    vcycle(0, true);
    copy_level0(L0.x, z.data(), false);
    return;
  }
  L0.b = const_cast<double*>(r.data());  // only read
  L0.x = z.data();
  L0.fx = &z;
  vcycle(0, true);
}

SolveStats MgPcg::solve(const PoissonOperator& A, const Field& b_in, Field& p, const SolverOptions& opt) {
  if (op_ != &A || lv_.empty()) setup(A);
  const Grid& g = *A.grid;
  // singular: from setup (a pass over the grid; the coupled step solves several times per setup)
  const bool sing = sing_;
  Field b_storage;
  if (sing) {
    b_storage = b_in;
    make_compatible(A, b_storage);
  }
  const Field& b = sing ? b_storage : b_in;
  SolveStats st;
  const double bnorm = std::sqrt(A.dot(b, b));
  if (bnorm == 0.0) {
    p.fill(0.0);
    st.converged = true;
    return st;
  }
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  Level& L0 = lv_[0];
  // The CG vectors and operator: on the grid, or (2D, compact_) in level 0's layout without x
  // ghosts, where r and z are the cycle's own b and x (no copies per cycle). Same arithmetic in
  // the same order either way.
  const bool cmp = compact_;
  double *P, *R, *Z, *D;
  const double* B;
  const std::uint8_t* act;
  const double *CX, *CY, *CZ, *DD;
  std::ptrdiff_t off, sy, sz;
  std::size_t n_all;
  if (cmp) {
    n_all = L0.size;
    c_p_.assign(n_all, 0.0), c_b_.assign(n_all, 0.0), c_d_.assign(n_all, 0.0);
    copy_level0(p.data(), c_p_.data(), true);
    copy_level0(b.data(), c_b_.data(), true);
    P = c_p_.data(), B = c_b_.data(), R = L0.b, Z = L0.x, D = c_d_.data();
    act = L0.act, CX = L0.cx, CY = L0.cy, CZ = L0.cz, DD = L0.dd;
    off = L0.off, sy = L0.sy, sz = L0.sz;
  } else {
    n_all = g.size();
    P = p.data(), B = b.data(), R = r_->data(), Z = z_->data(), D = d_->data();
    act = A.active.data(), CX = A.cx.data(), CY = A.cy.data(), CZ = A.cz.data(), DD = A.dirichlet.data();
    off = static_cast<std::ptrdiff_t>(g.idx(0, 0, 0));
    sy = static_cast<std::ptrdiff_t>(g.stride(1)), sz = static_cast<std::ptrdiff_t>(g.stride(2));
  }
  auto row0 = [&](int j, int k) { return off + sy * j + sz * k; };
  // The CG passes walk each plane in rows along x. In the 2D layout (one x cell, sy = 1) a plane
  // is one contiguous row of ny cells: walked as such (the same cells in the same order, so the
  // same sums) instead of ny rows of one cell, whose loop overhead cost more than their work.
  const bool plane_row = cmp && nx == 1 && sy == 1;
  const int nxr = plane_row ? ny : nx, nyr = plane_row ? 1 : ny;
  // rows without active cells add +0 to the sums (which start at +0) and change nothing: skipped
  // (a plane-long row in the 2D layout is live when its plane is)
  auto live = [&](int j, int k) { return plane_row ? L0.plane_live(k) : L0.row_live(j, k); };
  const bool par0 = L0.kw.back() > kParallelWork;  // as plane_sum
  // (A v)_c: without the x terms in the 2D layout (level_stencil_yz: bitwise the same)
  const bool yz = plane_row && L0.no_x;
  auto Ax = [&](const double* V, std::ptrdiff_t c) {
    return yz ? level_stencil_yz(CY, CZ, DD, V, c, sy, sz) : stencil_apply(CX, CY, CZ, DD, V, c, sy, sz);
  };
  // The sums' partials: per (z plane, x plane) on the grid, per z plane in the 2D layout (its one
  // x plane), summed as PoissonOperator::dot and Comm::sum_cells (plane_sum). rows(k, s, term)
  // adds term(c, i) of plane k's live rows into s[i] (grid) or, in the 2D layout, where a row is
  // a whole plane, into one running sum s[0], kept in a register (restrict: s aliases no field).
  const Comm& comm = *A.comm;
  const int pnx = plane_row ? 1 : nx;
  auto rows = [&](int k, double* __restrict s, auto&& term) {
    for (int j = 0; j < nyr; ++j) {
      if (!live(j, k)) continue;
      const std::ptrdiff_t row = row0(j, k);
      if (plane_row) {
        double a = s[0];
        for (int i = 0; i < nxr; ++i) a += term(row + i);
        s[0] = a;
      } else {
        for (int i = 0; i < nxr; ++i) s[i] += term(row + i);
      }
    }
  };
  // u·v over the active cells
  auto dot = [&](const double* U, const double* V) {
    return plane_sum(comm, L0.kw, pnx, nz, [&](int k, double* s) {
      rows(k, s, [&](std::ptrdiff_t c) { return act[c] ? U[c] * V[c] : 0.0; });
    });
  };
  // out = b − A p on the active cells, 0 elsewhere; returns |out| (as PoissonOperator::residual).
  // out = nullptr: only the norm.
  auto residual = [&](double* out) {
    if (!cmp) op_->comm->exchange_ghosts(p);
    if (out != nullptr) {
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(n_all);
      region(par0, [&] {
#pragma omp for schedule(static)
        for (std::ptrdiff_t c = 0; c < n; ++c)
          if (!act[c]) out[c] = 0.0;
      });
    }
    const double s = plane_sum(comm, L0.kw, pnx, nz, [&](int k, double* acc) {
      rows(k, acc, [&](std::ptrdiff_t c) {
        if (!act[c]) return 0.0;  // adds +0 to a sum that starts at +0 (as skipping the cell)
        const double rc = B[c] - Ax(P, c);
        if (out != nullptr) out[c] = rc;
        return rc * rc;
      });
    });
    return std::sqrt(s);
  };
  auto precondition = [&] {
    if (cmp) {
      vcycle(0, true);  // b of level 0 is R, its x is Z
    } else {
      apply_preconditioner(*r_, *z_);
      if (sing) make_compatible(A, *z_);
    }
  };
  double rnorm = residual(R);
  int it = 0;
  if (rnorm / bnorm > opt.rel_tol) {
    precondition();
    {
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(n_all);
      region(par0, [&] {
#pragma omp for schedule(static)
        for (std::ptrdiff_t c = 0; c < n; ++c) D[c] = Z[c];  // d = z
      });
    }
    double rz = dot(R, Z);
    while (it < opt.max_iterations) {
      // d·(A d) (per-plane partials in plane order, as dot); q = A d is not stored: the update
      // pass recomputes it (the same expression, the same bits), one grid vector less
      if (!cmp) op_->comm->exchange_ghosts(*d_);
      const double dq = plane_sum(comm, L0.kw, pnx, nz, [&](int k, double* s) {
        rows(k, s, [&](std::ptrdiff_t c) {
          const double v = Ax(D, c);
          const double qc = act[c] ? v : 0.0;
          return act[c] ? D[c] * qc : 0.0;
        });
      });
      const double alpha = rz / dq;
      const double rr = plane_sum(comm, L0.kw, pnx, nz, [&](int k, double* s) {
        rows(k, s, [&](std::ptrdiff_t c) {
          if (!act[c]) return 0.0;
          P[c] += alpha * D[c];
          R[c] -= alpha * Ax(D, c);
          return R[c] * R[c];
        });
      });
      ++it;
      rnorm = std::sqrt(rr);
      if (rnorm / bnorm <= opt.rel_tol) break;
      precondition();
      const double rz_new = dot(R, Z);
      const double beta = rz_new / rz;
      rz = rz_new;
      region(par0, [&] {
        for_my_planes(L0.kw, [&](int k) {
          for (int j = 0; j < nyr; ++j) {
            const std::ptrdiff_t row = row0(j, k);
            for (int i = 0; i < nxr; ++i) D[row + i] = Z[row + i] + beta * D[row + i];
          }
        });
      });
    }
  }
  rnorm = residual(nullptr);  // true residual
  if (cmp) copy_level0(c_p_.data(), p.data(), false);
  st.iterations = it;
  st.residual = rnorm / bnorm;
  st.converged = st.residual <= opt.rel_tol * 1.01;
  return st;
}

double MgPcg::vcycle_bytes() const {
  // Per cell of a level: a (fused red-black) sweep streams 4 coefficient arrays (cx, cy, cz and
  // the Dirichlet term, from which it computes the inverse diagonal), act, b and x
  // once (read) and writes x (4w + 1 + 8 + 8 + 8, w = 8 bytes on level 0, 4 on the float
  // levels); the restriction reads coefficients, act, b, x (4w + 17); the prolongation reads act
  // and x_c and updates x (17). Non-periodic grids (periodic ones use two half-sweeps, twice the
  // sweep traffic).
  double bytes = 0.0, visits = 1.0;
  for (std::size_t l = 0; l + 1 < lv_.size(); ++l) {
    const Level& L = lv_[l];
    if (L.shell) continue;  // its cycle runs on rank 0's whole copy
    const double w = L.single ? 4.0 : 8.0, sweep = 4 * w + 25, restr = 4 * w + 17, prol = 17;
    const double cells = static_cast<double>(L.n[0]) * L.n[1] * L.n[2];
    bytes += visits * cells * ((mo_.pre_sweeps + mo_.post_sweeps) * sweep + restr + prol);
    if (l + 2 < lv_.size()) visits *= std::max(1, mo_.gamma);
  }
  return bytes;
}

double MgPcg::memory_bytes() const {
  double b = 0.0;
  for (const Field& f : own_) b += static_cast<double>(f.size()) * sizeof(double);  // CG vectors not lent
  for (std::size_t l = 1; l < lv_.size(); ++l) b += static_cast<double>(lv_[l].size) * (4 * sizeof(float) + 2 * sizeof(double) + 1);
  if (compact_ && !lv_.empty()) b += static_cast<double>(lv_[0].size) * (9 * sizeof(double) + 1);  // 2D copy of level 0, CG vectors
  return b;
}

}  // namespace sl
