// Multigrid-preconditioned conjugate gradients for the pressure equation (3.18): a symmetric
// geometric multigrid cycle (red-black Gauss–Seidel, R = Pᵀ with piecewise-constant P,
// semi-coarsening, coarse operators from the fine face sums, coarsest level by CHOLMOD; V- or
// W-cycle) as the preconditioner of CG. See mgpcg.cpp for the algorithm. Across MPI ranks the
// levels stay slabs of the operator's decomposition while they coarsen in step with it; the
// first level that cannot is gathered onto rank 0, which runs the rest of the hierarchy.
#pragma once
#include "solver/pressure/cholmod_solver.hpp"
#include "solver/pressure/pressure_solver.hpp"

#include <array>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace sl {

struct MgOptions {
  int pre_sweeps = 2;            // red-black GS sweeps (red+black) before the coarse correction
  int post_sweeps = 2;           // black-red sweeps after (the adjoint: the V-cycle is symmetric)
  std::size_t coarsest_cells = 3000;  // stop coarsening at or below this many cells
  int gamma = 2;                 // coarse cycles per level: 1 V-cycle, 2 W-cycle (default)
  bool fused_sweeps = true;      // one pass per red-black sweep (else two half-sweeps; same result)
  bool compact_2d = true;        // 2D grids: the hierarchy without x ghost cells (same result)
  double anisotropy_limit = 1.5;  // halve d only if limit · h_d ≤ max h (else all when none is)
};

class MgPcg final : public PressureSolver {
 public:
  MgPcg() = default;
  explicit MgPcg(MgOptions o) : mo_(o) {}
  // r_, z_, d_ point into own_ or lent fields: not copyable or movable.
  MgPcg(const MgPcg&) = delete;
  MgPcg& operator=(const MgPcg&) = delete;
  std::string name() const override { return "mgpcg"; }
  void setup(const PoissonOperator& A) override;
  SolveStats solve(const PoissonOperator& A, const Field& b, Field& p, const SolverOptions& opt) override;
  // The CG vectors r, z, d on the grid (3D; the 2D layout has its own) use up to 3 lent fields.
  void lend_workspace(const std::vector<Field*>& fields) override;

  // z = M⁻¹ r: one cycle from a zero guess (the preconditioner; symmetric positive definite).
  void apply_preconditioner(const Field& r, Field& z);
  // Levels of the hierarchy (the same for any number of ranks; a gathered level counts once).
  int levels() const { return levels_; }
  // Of them, the levels split over the ranks like the operator (the last one gathered onto rank 0
  // for the rest); 0 on one rank.
  int slab_levels() const {
    int n = 0;
    for (const Level& L : lv_) n += L.dist ? 1 : 0;
    return n;
  }
  // Cells per direction of level l of the hierarchy (the whole level's, also on a slab level); on
  // ranks other than 0, {0, 0, 0} for the levels past the gathered one (rank 0's alone).
  std::array<int, 3> level_cells(int l) const {
    for (const Level& L : lv_)
      if (L.depth == l && (!L.shell || &L == &lv_.back())) return {L.nx_all, L.n[1], L.n[2]};
    return {0, 0, 0};
  }
  // Model of the memory traffic of one cycle on this rank (bytes; counts γ visits of the coarse
  // levels), from the arrays each kernel streams.
  double vcycle_bytes() const;
  // Bytes held by this rank's coarse levels and the solver's work fields (for the memory budget;
  // rank 0 holds the gathered level too).
  double memory_bytes() const;

 private:
  struct Level {
    std::array<int, 3> n{};            // cells per direction
    std::array<int, 3> coarsen{};      // 1 if the next level halves this direction
    std::array<bool, 3> periodic{};
    std::array<double, 3> h{};         // mean spacing (for the coarsening rule)
    // Decomposition (MPI): a slab level (dist) holds the x cells [x0, x0 + n[0]) of nx_all; its
    // x ghosts come from the neighbouring ranks, its colours from the global parity. A shell is
    // the last slab level: rank 0 holds the gathered whole of it as the next level (gathered).
    bool dist = false, shell = false;
    int x0 = 0, nx_all = 0;
    std::vector<int> bounds;           // slab levels: each rank's first x cell, then nx_all
    int depth = 0;                     // index in the hierarchy a single rank builds
    std::ptrdiff_t sy = 0, sz = 0, off = 0;  // storage index = off + i + sy j + sz k
    std::size_t size = 0;              // storage size
    // Level 0's coefficients are the operator's own (double), or their 2D copy; the coarse
    // levels store theirs in float (single = true): 16 bytes a coarse cell less, and a third less
    // traffic in the coarse sweeps. The coarse operator is then the float-rounded Galerkin sum,
    // still exactly symmetric, and x and b stay double on every level, so the cycle stays a
    // linear, symmetric preconditioner to double round-off (float x and b made it asymmetric
    // by 1e-3 on ill-conditioned test problems: their rounding errors, amplified by the coarsest
    // solve's 1/λ_min, are not symmetric).
    bool single = false;
    const double *cx = nullptr, *cy = nullptr, *cz = nullptr, *dd = nullptr;
    const float *cx32 = nullptr, *cy32 = nullptr, *cz32 = nullptr, *dd32 = nullptr;
    double* x = nullptr;               // correction (level 0: z)
    double* b = nullptr;               // right-hand side (level 0: r)
    const std::uint8_t* act = nullptr;
    Field* fx = nullptr;               // level 0: the Field behind x (periodic exchange)
    BigVector<double> s_cx, s_cy, s_cz, s_dd;  // level 0's coefficients in the 2D layout
    BigVector<float> f_cx, f_cy, f_cz, f_dd;   // coarse-level coefficients
    BigVector<double> s_x, s_b;                // x and b of the coarse levels and the 2D level 0
    std::vector<double> kw;            // prefix sums of per-plane work (active cells) for balanced slabs
    std::vector<std::uint8_t> rows;    // rows[j + n1 k]: the x row (j, k) has an active cell (3D kernels skip the others)
    std::vector<std::uint8_t> planes;  // planes[k]: plane k has an active cell (the kernels skip the others)
    bool no_x = false;                 // one x cell and every x coefficient 0 (the 2D layouts): the kernels drop the x terms
    bool row_live(int j, int k) const { return rows[static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k)] != 0; }
    bool plane_live(int k) const { return planes[static_cast<std::size_t>(k)] != 0; }
    BigVector<std::uint8_t> s_act;
    std::size_t idx(int i, int j, int k) const {
      return static_cast<std::size_t>(off + i + sy * j + sz * k);
    }
    // The coefficients of the level's precision T (double: level 0, float: the coarse levels).
    template <class T>
    struct Arrays {
      const T *cx, *cy, *cz, *dd;
      double *x, *b;
    };
    template <class T>
    Arrays<T> arrays() const {
      if constexpr (std::is_same_v<T, float>) return {cx32, cy32, cz32, dd32, x, b};
      else return {cx, cy, cz, dd, x, b};
    }
    void bind_storage();  // point the arrays at the level's own storage
  };
  // Each kernel: a template over the level's precision, called through a dispatch on L.single.
  template <class T> void build_coarse_t(std::size_t l);
  template <class T> static void compute_plane_work_t(Level& L);
  template <class T> void setup_coarsest_t();
  void exchange(const Level& L, double* a) const;
  template <class T> void exchange_level(const Level& L, T* a) const;
  bool slab_can_coarsen(const Level& F) const;
  void gather_level(std::size_t l);
  template <class T> void smooth_init_colour_t(const Level& L, int colour);
  template <class T> void smooth_colour_t(const Level& L, int colour);
  template <class T> void relax_plane_t(const Level& L, int k, int colour, bool init) const;
  template <class T> void smooth_sweep_t(const Level& L, int first, bool zero_guess);
  template <class T> void restrict_residual_t(const Level& f, Level& c);

  bool compact_layout_possible(const PoissonOperator& A) const;
  void copy_level0(const double* from, double* to, bool to_level0) const;
  void build_coarse(std::size_t l);
  static void compute_plane_work(Level& L);
  void setup_coarsest();
  void bind_work_vectors(const Grid& g);
  void vcycle(std::size_t l, bool zero_guess);
  void smooth_sweep(const Level& L, int first, bool zero_guess);
  void restrict_residual(const Level& f, Level& c);
  void prolong_add(const Level& c, const Level& f);

  MgOptions mo_;
  const PoissonOperator* op_ = nullptr;
  bool compact_ = false;  // level 0 is a copy without x ghosts (2D)
  bool sing_ = false;     // the operator of the last setup is singular (PoissonOperator::singular)
  BigVector<double> c_p_, c_b_, c_d_;  // CG vectors in that layout (r, z: level 0's b, x)
  std::vector<Level> lv_;
  int levels_ = 0;  // the hierarchy's depth (levels()): rank 0's, broadcast
  std::vector<Level> spare_;  // the previous hierarchy during setup (buffer reuse)
  SparseCholesky coarse_{CholeskyKind::simplicial};
  // The coarsest level's factorisation (setup_coarsest_t): its unknowns (a mask over the level's
  // cells, kept while it holds every active cell), the unknowns fixed at 0 (inactive or pinned),
  // and the lower-triangle triplets of its pattern.
  std::array<std::ptrdiff_t, 6> coarse_layout_{};  // the level's dimensions and strides the mask is for
  std::vector<std::int32_t> coarse_index_;  // coarsest storage index -> unknown, -1 if none
  std::vector<char> coarse_block_, coarse_block_new_;  // blocks of the mask (setup_coarsest_t)
  std::vector<std::size_t> coarse_cell_;
  std::vector<std::array<int, 3>> coarse_ijk_;
  std::vector<std::size_t> coarse_fixed_;
  std::vector<int> coarse_rows_, coarse_cols_;
  std::vector<double> coarse_vals_;
  std::vector<double> coarse_rhs_;
  std::vector<Field*> lent_;                     // lend_workspace
  std::array<Field, 3> own_;                     // r, z, d where nothing (valid) is lent
  Field *r_ = nullptr, *z_ = nullptr, *d_ = nullptr;  // the grid CG vectors in use
};

}  // namespace sl
