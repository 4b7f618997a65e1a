// Direct sparse Cholesky solve of the pressure equation (3.18) with CHOLMOD (SuiteSparse,
// supernodal LLᵀ through its C interface): the exact reference of the tests, small 2D
// runs, and the coarsest multigrid level. Singular components (no Dirichlet cell) are pinned.
// An operator split over MPI ranks is gathered onto rank 0, factored and solved there, and the
// solution scattered back to the slabs.
#pragma once
#include "solver/pressure/pressure_solver.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace sl {

// Symmetric positive definite sparse matrix factored by CHOLMOD. Entries are given as
// (row, col, value) with row >= col (lower triangle, duplicates summed).
// Kind: supernodal (dense BLAS blocks; the whole-grid direct solve) or simplicial (column by
// column; the multigrid's coarsest level of at most a few thousand cells, refactored every time
// step and solved once per cycle, where the supernodal blocks are too small to pay for their BLAS
// calls; benchmarks/coupled_cost.sh).
enum class CholeskyKind { supernodal, simplicial };
class SparseCholesky {
 public:
  explicit SparseCholesky(CholeskyKind kind = CholeskyKind::supernodal);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;
  void factor(int n, const std::vector<int>& rows, const std::vector<int>& cols, const std::vector<double>& vals);
  // x = A⁻¹ b (b, x of length n; may alias).
  void solve(const double* b, double* x) const;
  int size() const { return n_; }
  bool ok() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_ = 0;
};

class CholmodSolver final : public PressureSolver {
 public:
  CholmodSolver();
  ~CholmodSolver() override;
  std::string name() const override { return "cholmod"; }
  void setup(const PoissonOperator& A) override;
  SolveStats solve(const PoissonOperator& A, const Field& b, Field& p, const SolverOptions& opt) override;
  // Number of cells pinned to p = 0 (one per connected component without a Dirichlet cell).
  int pinned() const { return static_cast<int>(pins_.size()); }

 private:
  struct Whole;  // rank 0's gathered copy of a split operator
  void factor(const PoissonOperator& A);
  void gather_operator(const PoissonOperator& A);
  // p = A⁻¹ b on the unknowns of the factored operator (b compatible, pins at 0).
  void direct(const Field& b, Field& p) const;
  const PoissonOperator* op_ = nullptr;
  std::vector<std::int32_t> index_;  // grid storage index -> unknown number, -1 if not an unknown
  std::vector<std::size_t> cell_;    // unknown number -> grid storage index
  std::vector<std::size_t> pins_;
  SparseCholesky chol_;
  std::unique_ptr<Whole> whole_;
};

}  // namespace sl
