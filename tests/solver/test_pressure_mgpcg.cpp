// Multigrid-preconditioned CG for (3.18): agreement with CHOLMOD on random cut-cell operators,
// symmetry of the operator and of the multigrid preconditioner, grid-independent iteration
// counts on free-surface tanks with a box hull (cubes and dx/dy = 12 grids), thread-count
// independence.
#include "solver/pressure/mgpcg.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "solver/pressure/test_problems.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

namespace sl {
namespace {

double rel_diff(const PoissonOperator& A, const Field& a, const Field& b) {
  Field d = a;
  for (std::size_t c = 0; c < d.size(); ++c) d[c] -= b[c];
  return std::sqrt(A.dot(d, d) / A.dot(b, b));
}

void fill_random(const PoissonOperator& A, Field& f, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Grid& g = *A.grid;
  f.fill(0.0);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) f(i, j, k) = A.active(i, j, k) ? U(rng) : 0.0;
}

struct Case {
  int nx, ny, nz;
  double hx, hy, hz;
  unsigned seed;
};
// 3D isotropic and anisotropic (dx/dy = 12; and a 0.3:1:2 mix), 2D (one cell in x) iso/aniso;
// sizes chosen so that several multigrid levels exist (coarsest_cells lowered below).
const Case kCases[] = {{16, 16, 16, 1.0, 1.0, 1.0, 31}, {12, 40, 36, 1.2, 0.1, 0.1, 32}, {1, 64, 48, 1.0, 1.0, 1.0, 33},
                       {1, 60, 40, 1.0, 0.25, 1.0, 34}, {18, 14, 20, 0.3, 1.0, 2.0, 35}};

// max |a − b| over the whole storage
double max_abs_diff(const Field& a, const Field& b) {
  double m = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) m = std::max(m, std::abs(a[c] - b[c]));
  return m;
}

MgOptions small_coarsest() {
  MgOptions m;
  m.coarsest_cells = 64;  // force 3-6 levels on these small grids
  return m;
}

// MG-PCG to 1e-13 relative residual; error ≤ cond(A) · residual with cond(A) ≲ 1e4 on these
// grids (coefficient ratios ≤ 1e2 … 1e4, ≤ 64 cells a side), so 1e-9 agreement must hold.
TEST(PressureMgpcg, AgreesWithCholmodOnRandomCutCellOperators) {
  for (const Case& k : kCases) {
    ptest::RandomOptions o{k.nx, k.ny, k.nz, k.hx, k.hy, k.hz, 0.15, 0.03, true, k.seed};
    auto pr = ptest::make_random_problem(o);
    Field pref(pr->grid, Where::Cell, "pref"), p(pr->grid, Where::Cell, "p");
    auto chol = make_pressure_solver("cholmod");
    chol->setup(pr->op);
    chol->solve(pr->op, pr->rhs, pref, {});
    MgPcg mg(small_coarsest());
    mg.setup(pr->op);
    SolveStats s = mg.solve(pr->op, pr->rhs, p, {1e-13, 200});
    EXPECT_TRUE(s.converged);
    EXPECT_GE(mg.levels(), 3);
    const double e = rel_diff(pr->op, p, pref);
    EXPECT_LT(e, 1e-9) << k.nx << "x" << k.ny << "x" << k.nz;
    std::printf("%dx%dx%d h=(%g,%g,%g): %d levels, MG-PCG %d iterations to %.1e, |p - p_chol|/|p_chol| = %.2e\n", k.nx,
                k.ny, k.nz, k.hx, k.hy, k.hz, mg.levels(), s.iterations, s.residual, e);
  }
}

// Symmetry of A and of the preconditioner M⁻¹ (one multigrid cycle): |⟨Ax,y⟩ − ⟨x,Ay⟩| against
// |Ax||y|; round-off of sums of ~1e4 terms of size ~1 stays below 1e-13 relative, so 1e-12.
// Also M⁻¹ positive: ⟨M⁻¹x, x⟩ > 0. Includes a periodic grid (wrapped ghosts at every level).
TEST(PressureMgpcg, OperatorAndPreconditionerSymmetric) {
  std::vector<Case> cases(std::begin(kCases), std::end(kCases));
  for (int pc = 0; pc < 2; ++pc)
    for (const Case& k : cases) {
      ptest::RandomOptions o{k.nx, k.ny, k.nz, k.hx, k.hy, k.hz, 0.15, 0.03, true, k.seed + 100};
      auto pr = ptest::make_random_problem(o);
      const PoissonOperator& A = pr->op;
      Field x(pr->grid, Where::Cell, "x"), y(pr->grid, Where::Cell, "y"), Ax(pr->grid, Where::Cell, "Ax"),
          Ay(pr->grid, Where::Cell, "Ay");
      fill_random(A, x, 1), fill_random(A, y, 2);
      if (pc == 0) {
        A.apply(x, Ax), A.apply(y, Ay);
      } else {
        MgPcg mg(small_coarsest());
        mg.setup(A);
        mg.apply_preconditioner(x, Ax);
        mg.apply_preconditioner(y, Ay);
        EXPECT_GT(A.dot(Ax, x), 0.0);
      }
      const double lhs = A.dot(Ax, y), rhs = A.dot(x, Ay);
      const double scale = std::sqrt(A.dot(Ax, Ax) * A.dot(y, y));
      EXPECT_LT(std::abs(lhs - rhs), 1e-12 * scale) << (pc ? "M" : "A") << " " << k.nx << "x" << k.ny << "x" << k.nz;
    }
}

TEST(PressureMgpcg, PreconditionerSymmetricOnPeriodicGrid) {
  auto pr = std::make_unique<ptest::PoissonProblem>(
      Grid(Axis::uniform(16, 0.0, 16.0, true), Axis::uniform(12, 0.0, 6.0), Axis::uniform(20, 0.0, 20.0, true)));
  PoissonOperator& A = pr->op;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 16; ++i) {
        A.active(i, j, k) = U(rng) > 0.1;
        A.cx(i, j, k) = (1.0 - U(rng)) * 0.5, A.cy(i, j, k) = (1.0 - U(rng)) * 2.0, A.cz(i, j, k) = (1.0 - U(rng)) * 0.5;
        A.dirichlet(i, j, k) = j == 11 ? 1.0 : 0.0;
      }
  A.finalize();
  Field x(pr->grid, Where::Cell, "x"), y(pr->grid, Where::Cell, "y"), Mx(pr->grid, Where::Cell, "Mx"),
      My(pr->grid, Where::Cell, "My");
  fill_random(A, x, 3), fill_random(A, y, 4);
  MgPcg mg(small_coarsest());
  mg.setup(A);
  EXPECT_GE(mg.levels(), 3);
  mg.apply_preconditioner(x, Mx);
  mg.apply_preconditioner(y, My);
  const double scale = std::sqrt(A.dot(Mx, Mx) * A.dot(y, y));
  EXPECT_LT(std::abs(A.dot(Mx, y) - A.dot(x, My)), 1e-12 * scale);
  // and the solve agrees with CHOLMOD across the periodic seams
  fill_random(A, pr->rhs, 6);
  Field p(pr->grid, Where::Cell, "p"), pref(pr->grid, Where::Cell, "pref");
  auto chol = make_pressure_solver("cholmod");
  chol->solve(A, pr->rhs, pref, {});
  SolveStats s = mg.solve(A, pr->rhs, p, {1e-13, 200});
  EXPECT_TRUE(s.converged);
  EXPECT_LT(rel_diff(A, p, pref), 1e-9);
}

// All-Neumann (singular, one connected component): the solvers remove b's mean; MG-PCG's
// solution, mean removed, agrees with CHOLMOD's pinned one to 1e-9 (same argument as above).
TEST(PressureMgpcg, SingularNeumannAgreesWithCholmod) {
  ptest::RandomOptions o{20, 16, 18, 1.0, 0.5, 1.0, 0.0, 0.0, false, 41};
  auto pr = ptest::make_random_problem(o);
  ASSERT_TRUE(pr->op.singular());
  Field pref(pr->grid, Where::Cell, "pref"), p(pr->grid, Where::Cell, "p");
  auto chol = make_pressure_solver("cholmod");
  chol->solve(pr->op, pr->rhs, pref, {});
  MgPcg mg(small_coarsest());
  SolveStats s = mg.solve(pr->op, pr->rhs, p, {1e-13, 200});
  EXPECT_TRUE(s.converged);
  make_compatible(pr->op, p);
  make_compatible(pr->op, pref);
  EXPECT_LT(rel_diff(pr->op, p, pref), 1e-9);
}

// The fused single-pass red-black sweep is a reordering of the two half-sweeps that keeps every
// dependency: the preconditioner must be bitwise the same, for 1 and 2 threads.
TEST(PressureMgpcg, FusedSweepBitwiseEqualsHalfSweeps) {
  auto pr = ptest::make_tank_problem(40, 36, 40, 1.0, 0.5, 0.5);  // > 32768 cells: threaded level 0
  Field z1(pr->grid, Where::Cell, "z1"), z2(pr->grid, Where::Cell, "z2");
  MgOptions a, b;
  b.fused_sweeps = false;
  a.coarsest_cells = b.coarsest_cells = 64;
  MgPcg ma(a), mb(b);
  ma.setup(pr->op);
  mb.setup(pr->op);
  const int saved = omp_get_max_threads();
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    ma.apply_preconditioner(pr->rhs, z1);
    mb.apply_preconditioner(pr->rhs, z2);
    EXPECT_EQ(max_abs_diff(z1, z2), 0.0) << t << " threads";
  }
  omp_set_num_threads(saved);
}

// 2D grids: the hierarchy's copy without x ghosts (MgOptions::compact_2d) is a change of
// storage only: the preconditioner and the solution are bitwise those of the grid layout.
TEST(PressureMgpcg, Compact2dLayoutBitwiseEqualsGridLayout) {
  auto pr = ptest::make_tank_problem(1, 240, 88, 0.01, 0.01, 0.01);  // the a/20 dam-break size
  Field z1(pr->grid, Where::Cell, "z1"), z2(pr->grid, Where::Cell, "z2");
  MgOptions a, b;
  b.compact_2d = false;
  a.coarsest_cells = b.coarsest_cells = 64;
  MgPcg ma(a), mb(b);
  ma.setup(pr->op);
  mb.setup(pr->op);
  const int saved = omp_get_max_threads();
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    ma.apply_preconditioner(pr->rhs, z1);
    mb.apply_preconditioner(pr->rhs, z2);
    Field zero(pr->grid, Where::Cell, "zero");
    EXPECT_GT(max_abs_diff(z1, zero), 0.0);
    EXPECT_EQ(max_abs_diff(z1, z2), 0.0) << t << " threads";
    Field p1(pr->grid, Where::Cell, "p1"), p2(pr->grid, Where::Cell, "p2");
    const SolveStats s1 = ma.solve(pr->op, pr->rhs, p1, {1e-10, 200}), s2 = mb.solve(pr->op, pr->rhs, p2, {1e-10, 200});
    EXPECT_TRUE(s1.converged);
    EXPECT_EQ(s1.iterations, s2.iterations);
    EXPECT_EQ(max_abs_diff(p1, p2), 0.0) << t << " threads";
  }
  omp_set_num_threads(saved);
}

int tank_iterations(int nx, int ny, int nz, double hx, double hy, double hz, int* levels = nullptr) {
  auto pr = ptest::make_tank_problem(nx, ny, nz, hx, hy, hz);
  auto mg = make_pressure_solver("mgpcg");
  mg->setup(pr->op);
  Field p(pr->grid, Where::Cell, "p");
  SolveStats s = mg->solve(pr->op, pr->rhs, p, {1e-8, 100});
  EXPECT_TRUE(s.converged);
  EXPECT_LE(s.residual, 1e-8);
  if (levels) *levels = dynamic_cast<MgPcg&>(*mg).levels();
  std::printf("tank %dx%dx%d h=(%g,%g,%g): MG-PCG %d iterations to %.2e\n", nx, ny, nz, hx, hy, hz, s.iterations, s.residual);
  return s.iterations;
}

// Issue 3: MG-PCG to 1e-8 relative residual on tanks with a free surface at 60 % height and a
// box hull cut in: at most 12 iterations, finest at most 2 more than coarsest.
TEST(PressureMgpcg, GridIndependentIterationsCubes) {
  const int a = tank_iterations(32, 32, 32, 1.0, 1.0, 1.0);
  const int b = tank_iterations(64, 64, 64, 0.5, 0.5, 0.5);
  EXPECT_LE(a, 12);
  EXPECT_LE(b, 12);
  EXPECT_LE(b, a + 2);
}

// dx/dy = dx/dz = 12 (cells 12x longer along the ship); semi-coarsening must keep the counts
// like those of cubes.
TEST(PressureMgpcg, GridIndependentIterationsAnisotropic) {
  int levels = 0;
  const int a = tank_iterations(40, 100, 40, 1.2, 0.1, 0.1, &levels);
  EXPECT_LE(a, 12);
  EXPECT_GE(levels, 4);
}

TEST(PressureMgpcgHeavy, GridIndependentIterationsLarge) {
  const int c = tank_iterations(32, 32, 32, 1.0, 1.0, 1.0);
  const int f = tank_iterations(128, 128, 128, 0.25, 0.25, 0.25);
  EXPECT_LE(f, 12);
  EXPECT_LE(f, c + 2);
  const int ac = tank_iterations(40, 100, 40, 1.2, 0.1, 0.1);
  const int af = tank_iterations(80, 200, 80, 0.6, 0.05, 0.05);
  EXPECT_LE(af, 12);
  EXPECT_LE(af, ac + 2);
}

// Colours from global parity and slab-ordered sums: bitwise the same answer for 1 and 2 threads.
TEST(PressureMgpcg, ThreadCountIndependent) {
  auto pr = ptest::make_tank_problem(24, 30, 20, 1.0, 0.5, 0.5);
  Field p1(pr->grid, Where::Cell, "p1"), p2(pr->grid, Where::Cell, "p2");
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  MgPcg m1;
  SolveStats s1 = m1.solve(pr->op, pr->rhs, p1, {1e-10, 100});
  omp_set_num_threads(2);
  MgPcg m2;
  SolveStats s2 = m2.solve(pr->op, pr->rhs, p2, {1e-10, 100});
  omp_set_num_threads(saved);
  EXPECT_EQ(s1.iterations, s2.iterations);
  EXPECT_EQ(s1.residual, s2.residual);
  EXPECT_EQ(max_abs_diff(p1, p2), 0.0);
}

// Warm start: re-solving from the converged pressure takes no iteration; from a pressure
// perturbed by 1e-3 relative, fewer iterations than from zero.
TEST(PressureMgpcg, WarmStart) {
  auto pr = ptest::make_tank_problem(32, 24, 24, 1.0, 1.0, 1.0);
  MgPcg mg;
  mg.setup(pr->op);
  Field p(pr->grid, Where::Cell, "p");
  SolveStats cold = mg.solve(pr->op, pr->rhs, p, {1e-8, 100});
  SolveStats again = mg.solve(pr->op, pr->rhs, p, {1e-8, 100});
  EXPECT_EQ(again.iterations, 0);
  for (std::size_t c = 0; c < p.size(); ++c) p[c] *= 1.0 + 1e-3 * std::sin(static_cast<double>(c));
  SolveStats warm = mg.solve(pr->op, pr->rhs, p, {1e-8, 100});
  EXPECT_LT(warm.iterations, cold.iterations);
}

}  // namespace
}  // namespace sl
