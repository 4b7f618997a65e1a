// CHOLMOD direct solve of (3.18): assemble the lower triangle of the 7-point operator as
// CHOLMOD triplets and factor it by supernodal Cholesky; pin one cell of every connected
// component that has no Dirichlet coefficient (the constant null space).
#include "solver/pressure/cholmod_solver.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace sl {

// CHOLMOD's C interface directly (LLᵀ, supernodal or simplicial, AMD/METIS ordering chosen by
// CHOLMOD). The symbolic analysis is kept while the matrix pattern stays the same (a multigrid
// coarsest level changes only when the free surface crosses a coarse cell), and the solve reuses
// its dense work arrays (cholmod_solve2): the multigrid cycle solves the coarsest level many
// times per factorisation.
struct SparseCholesky::Impl {
  cholmod_common cc{};
  cholmod_factor* L = nullptr;
  cholmod_dense *X = nullptr, *Y = nullptr, *E = nullptr;
  std::vector<int> rows, cols;  // pattern of the current analysis
  int n = -1;
  explicit Impl(CholeskyKind kind) {
    cholmod_start(&cc);
    cc.supernodal = kind == CholeskyKind::simplicial ? CHOLMOD_SIMPLICIAL : CHOLMOD_SUPERNODAL;
    cc.print = 0;
  }
  ~Impl() {
    release();
    cholmod_finish(&cc);
  }
  void release() {
    if (L) cholmod_free_factor(&L, &cc);
    if (X) cholmod_free_dense(&X, &cc);
    if (Y) cholmod_free_dense(&Y, &cc);
    if (E) cholmod_free_dense(&E, &cc);
  }
};

SparseCholesky::SparseCholesky(CholeskyKind kind) : impl_(std::make_unique<Impl>(kind)) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::ok() const { return impl_->L != nullptr && impl_->cc.status == CHOLMOD_OK; }

void SparseCholesky::factor(int n, const std::vector<int>& rows, const std::vector<int>& cols, const std::vector<double>& vals) {
  n_ = n;
  cholmod_common* cc = &impl_->cc;
  const bool same_pattern = impl_->L != nullptr && impl_->n == n && impl_->rows == rows && impl_->cols == cols;
  if (!same_pattern) {
    impl_->release();
    impl_->n = -1;
  }
  if (n == 0) return;
  const std::size_t nnz = vals.size();
  cholmod_triplet* T = cholmod_allocate_triplet(static_cast<std::size_t>(n), static_cast<std::size_t>(n), nnz, -1, CHOLMOD_REAL, cc);
  if (!T) throw std::runtime_error("CHOLMOD: out of memory (triplets)");
  std::memcpy(T->i, rows.data(), nnz * sizeof(int));
  std::memcpy(T->j, cols.data(), nnz * sizeof(int));
  std::memcpy(T->x, vals.data(), nnz * sizeof(double));
  T->nnz = nnz;
  cholmod_sparse* M = cholmod_triplet_to_sparse(T, nnz, cc);
  cholmod_free_triplet(&T, cc);
  if (!M) throw std::runtime_error("CHOLMOD: out of memory (matrix)");
  if (!same_pattern) {
    impl_->L = cholmod_analyze(M, cc);
    impl_->rows = rows;
    impl_->cols = cols;
    impl_->n = n;
  }
  const bool ok = impl_->L && cholmod_factorize(M, impl_->L, cc) && cc->status == CHOLMOD_OK;
  cholmod_free_sparse(&M, cc);
  if (!ok) {
    impl_->release();
    impl_->n = -1;
    throw std::runtime_error("CHOLMOD: factorisation failed (matrix not SPD?)");
  }
}

void SparseCholesky::solve(const double* b, double* x) const {
  if (n_ == 0) return;
  cholmod_common* cc = &impl_->cc;
  cholmod_dense B{};
  B.nrow = static_cast<std::size_t>(n_);
  B.ncol = 1;
  B.nzmax = B.nrow;
  B.d = B.nrow;
  B.x = const_cast<double*>(b);
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  if (!cholmod_solve2(CHOLMOD_A, impl_->L, &B, nullptr, &impl_->X, nullptr, &impl_->Y, &impl_->E, cc) || !impl_->X)
    throw std::runtime_error("CHOLMOD: solve failed");
  std::memcpy(x, impl_->X->x, static_cast<std::size_t>(n_) * sizeof(double));
}

struct CholmodSolver::Whole {
  Grid grid;
  Comm comm;
  PoissonOperator op;
  Field b, p;
  explicit Whole(Grid g)
      : grid(std::move(g)), comm(grid), op(grid, comm), b(grid, Where::Cell, "b"), p(grid, Where::Cell, "p") {}
};

CholmodSolver::CholmodSolver() = default;
CholmodSolver::~CholmodSolver() = default;

void CholmodSolver::setup(const PoissonOperator& A) {
  op_ = &A;
  if (A.comm->size() > 1) {
    gather_operator(A);
    A.comm->on_root([&] { factor(whole_->op); }, "cholmod: rank 0 failed to factor the gathered operator");
    return;
  }
  whole_.reset();
  factor(A);
}

// The whole grid (Comm's whole x axis) and the operator's fields onto rank 0; there,
// finalize() gives the ghosts a single rank's operator has (walls, periodic wraps).
void CholmodSolver::gather_operator(const PoissonOperator& A) {
  const Comm& comm = *A.comm;
  const Grid& g = *A.grid;
  const bool root = comm.rank() == 0;
  if (root) whole_ = std::make_unique<Whole>(Grid(comm.whole_x_axis(), g.y(), g.z()));
  const Grid* w = root ? &whole_->grid : nullptr;
  const std::size_t rows = g.sy() * static_cast<std::size_t>(g.nz() + 2 * Grid::ng);
  auto gather = [&](const auto& local, auto* whole) {
    comm.gather_planes(local.data(), sizeof(local[0]), g.sx(), rows, comm.bounds(), root ? whole->data() : nullptr,
                       root ? w->sx() : 0);
  };
  gather(A.cx, root ? &whole_->op.cx : nullptr);
  gather(A.cy, root ? &whole_->op.cy : nullptr);
  gather(A.cz, root ? &whole_->op.cz : nullptr);
  gather(A.dirichlet, root ? &whole_->op.dirichlet : nullptr);
  gather(A.active, root ? &whole_->op.active : nullptr);
  if (root) whole_->op.finalize();
}

void CholmodSolver::factor(const PoissonOperator& A) {
  const Grid& g = *A.grid;
  index_.assign(g.size(), -1);
  cell_.clear();
  pins_.clear();
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  // Storage index of the neighbour of cell c across its +d (dir = +1) or −d face, wrapped into
  // the interior for periodic directions (the coefficients are stored on the interior faces).
  const int ng = Grid::ng;
  auto neighbour = [&](std::size_t c, int d, int dir) {
    int ijk[3] = {static_cast<int>(c % g.sx()) - ng, static_cast<int>((c / g.sx()) % g.sy()) - ng,
                  static_cast<int>(c / (g.sx() * g.sy())) - ng};
    ijk[d] += dir;
    if (g.axis(d).periodic()) ijk[d] = (ijk[d] + g.n(d)) % g.n(d);
    return g.idx(ijk[0], ijk[1], ijk[2]);
  };
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.idx(i, j, k);
        if (A.active[c]) {
          index_[c] = static_cast<std::int32_t>(cell_.size());
          cell_.push_back(c);
        }
      }
  // Components without a Dirichlet coefficient: pin their first cell (breadth-first labelling).
  {
    std::vector<int> comp(g.size(), -1);
    std::vector<std::size_t> stack;
    for (std::size_t c0 : cell_) {
      if (comp[c0] >= 0) continue;
      bool has_dirichlet = false;
      comp[c0] = 1;
      stack.push_back(c0);
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        if (A.dirichlet[c] > 0.0) has_dirichlet = true;
        auto visit = [&](std::size_t nb, double coef) {
          if (coef != 0.0 && index_[nb] >= 0 && comp[nb] < 0) {
            comp[nb] = 1;
            stack.push_back(nb);
          }
        };
        visit(neighbour(c, 0, -1), A.cx[c - 1]);
        visit(neighbour(c, 0, 1), A.cx[c]);
        visit(neighbour(c, 1, -1), A.cy[c - sy]);
        visit(neighbour(c, 1, 1), A.cy[c]);
        visit(neighbour(c, 2, -1), A.cz[c - sz]);
        visit(neighbour(c, 2, 1), A.cz[c]);
      }
      if (!has_dirichlet) pins_.push_back(c0);
    }
  }
  std::vector<char> pinned(cell_.size(), 0);
  for (std::size_t c : pins_) pinned[static_cast<std::size_t>(index_[c])] = 1;
  std::vector<int> rows, cols;
  std::vector<double> vals;
  rows.reserve(4 * cell_.size());
  cols.reserve(4 * cell_.size());
  vals.reserve(4 * cell_.size());
  for (std::size_t u = 0; u < cell_.size(); ++u) {
    const std::size_t c = cell_[u];
    const int r = static_cast<int>(u);
    if (pinned[u]) {
      rows.push_back(r), cols.push_back(r), vals.push_back(1.0);
      continue;
    }
    rows.push_back(r), cols.push_back(r), vals.push_back(A.cx[c - 1] + A.cx[c] + A.cy[c - sy] + A.cy[c] + A.cz[c - sz] +
                                                        A.cz[c] + A.dirichlet[c]);
    // lower triangle: neighbours with a larger unknown number (+x, +y, +z) become (nb, c)
    auto couple = [&](std::size_t nb, double coef) {
      if (coef == 0.0 || index_[nb] < 0) return;
      const std::size_t v = static_cast<std::size_t>(index_[nb]);
      if (pinned[v]) return;
      rows.push_back(std::max(r, static_cast<int>(v)));
      cols.push_back(std::min(r, static_cast<int>(v)));
      vals.push_back(-coef);
    };
    couple(neighbour(c, 0, 1), A.cx[c]);
    couple(neighbour(c, 1, 1), A.cy[c]);
    couple(neighbour(c, 2, 1), A.cz[c]);
  }
  chol_.factor(static_cast<int>(cell_.size()), rows, cols, vals);
}

SolveStats CholmodSolver::solve(const PoissonOperator& A, const Field& b_in, Field& p, const SolverOptions&) {
  const bool split = A.comm->size() > 1;
  if (op_ != &A || (!split && index_.size() != A.grid->size())) setup(A);
  Field b = b_in;
  if (A.singular()) make_compatible(A, b);
  if (split) {  // b to rank 0, solved there, p back to the slabs
    const Comm& comm = *A.comm;
    const Grid& g = *A.grid;
    const bool root = comm.rank() == 0;
    const std::size_t rows = g.sy() * static_cast<std::size_t>(g.nz() + 2 * Grid::ng);
    const std::size_t wsx = root ? whole_->grid.sx() : 0;
    comm.gather_planes(b.data(), sizeof(double), g.sx(), rows, comm.bounds(), root ? whole_->b.data() : nullptr, wsx);
    // p too: the cells that are not unknowns keep their values, as on one rank
    comm.gather_planes(p.data(), sizeof(double), g.sx(), rows, comm.bounds(), root ? whole_->p.data() : nullptr, wsx);
    if (root) direct(whole_->b, whole_->p);
    comm.scatter_planes(root ? whole_->p.data() : nullptr, wsx, comm.bounds(), p.data(), sizeof(double), g.sx(), rows);
  } else {
    direct(b, p);
  }
  SolveStats st;
  Field r(*A.grid, Where::Cell, "r");
  const double bnorm = std::sqrt(A.dot(b, b));
  const double rnorm = A.residual(p, b, r);
  st.iterations = 1;
  st.residual = bnorm > 0.0 ? rnorm / bnorm : 0.0;
  st.converged = true;
  return st;
}

void CholmodSolver::direct(const Field& b, Field& p) const {
  const std::size_t n = cell_.size();
  std::vector<double> x(n);
#pragma omp parallel for
  for (std::size_t u = 0; u < n; ++u) x[u] = b[cell_[u]];
  for (std::size_t c : pins_) x[static_cast<std::size_t>(index_[c])] = 0.0;
  chol_.solve(x.data(), x.data());
#pragma omp parallel for
  for (std::size_t u = 0; u < n; ++u) p[cell_[u]] = x[u];
}

}  // namespace sl
