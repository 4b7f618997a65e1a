// The pressure solvers across MPI ranks: red-black SOR (a halo exchange per colour, colours by
// the global parity), Jacobi-PCG and MG-PCG (slab levels while they coarsen with the slabs, the
// rest gathered onto rank 0) and CHOLMOD (the operator gathered onto rank 0) on a rank's slab
// give bitwise the serial whole grid's solution, residual and iteration count, for any number of
// ranks.
#include "solver/pressure/mgpcg.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sl::mpitest {
namespace {

struct Case {
  const char* name;
  bool px, py;
  RandomOperator op;
};

// 13 x cells walled (uneven slabs), 14 periodic (an odd periodic count holds SOR's ω at 1: the
// colours clash across the wrap; the even one lets ω adjust, the case worth comparing).
Grid case_grid(const Case& c) {
  return Grid(Axis::stretched(c.px ? 14 : 13, 0.0, 1.3, 1.05, c.px), Axis::uniform(10, 0.0, 0.8, c.py), Axis::stretched(9, -0.45, 0.0, 0.95));
}

using SolverMaker = std::unique_ptr<PressureSolver> (*)();

// levels, slabs: the multigrid's levels and slab levels (MgPcg::levels, slab_levels).
void check_solver(const std::string& solver, const Case& c, Grid grid, SolverMaker make = nullptr, int* levels = nullptr,
                  int min_iterations = 5, int* slabs = nullptr) {
  SCOPED_TRACE(solver + " on " + c.name);
  Slabs s(std::move(grid));
  PoissonOperator Aw(s.whole, s.whole_comm), Al(s.local, s.comm);
  Field bw(s.whole, Where::Cell, "b"), bl(s.local, Where::Cell, "b");
  c.op.assemble(Aw, bw, 0);
  c.op.assemble(Al, bl, s.x0());
  EXPECT_EQ(Al.singular(), Aw.singular());
  EXPECT_EQ(Al.unknowns(), Aw.unknowns());
  const SolverOptions opt{1e-10, 20000};
  Field pw(s.whole, Where::Cell, "p"), pl(s.local, Where::Cell, "p");
  auto sw = make ? make() : make_pressure_solver(solver), sl = make ? make() : make_pressure_solver(solver);
  sw->setup(Aw);
  sl->setup(Al);
  const SolveStats a = sw->solve(Aw, bw, pw, opt);
  const SolveStats b = sl->solve(Al, bl, pl, opt);
  EXPECT_TRUE(a.converged) << a.residual;
  EXPECT_GE(a.iterations, min_iterations);
  EXPECT_EQ(b.iterations, a.iterations);
  EXPECT_EQ(b.residual, a.residual);
  EXPECT_EQ(b.converged, a.converged);
  int differ = 0;
  for (int k = 0; k < s.local.nz(); ++k)
    for (int j = 0; j < s.local.ny(); ++j)
      for (int i = 0; i < s.local.nx(); ++i)
        if (Al.active(i, j, k) && pl(i, j, k) != pw(i + s.x0(), j, k) && ++differ <= 3)
          ADD_FAILURE() << "rank " << world_rank() << " cell (" << i + s.x0() << ", " << j << ", " << k
                        << "): " << pl(i, j, k) << " instead of " << pw(i + s.x0(), j, k);
  EXPECT_EQ(differ, 0);
  if (auto* mg = dynamic_cast<MgPcg*>(sl.get()); mg != nullptr && levels != nullptr) {
    *levels = mg->levels();
    if (slabs != nullptr) *slabs = mg->slab_levels();
    EXPECT_EQ(mg->levels(), dynamic_cast<MgPcg*>(sw.get())->levels());
  }
}

const Case kCases[] = {
    {"walls", false, false, {0.0, 0.05}},
    {"cut cells", false, false, {0.08, 0.3}},
    {"periodic x", true, false, {0.0, 0.02}},
    {"periodic x and y, singular", true, true, {0.0, 0.0}},
};

TEST(MpiPressure, SorIsBitwiseTheSerialSolve) {
  for (const Case& c : kCases) check_solver("sor", c, case_grid(c));
}

TEST(MpiPressure, PcgJacobiIsBitwiseTheSerialSolve) {
  for (const Case& c : kCases) check_solver("pcg-jacobi", c, case_grid(c));
}

// Grids big enough for several levels (the coarsest at or below 100 cells): nx = 48 coarsens with
// the slabs of 2, 3 and 4 ranks for three levels or more before it is gathered; nx = 26 on 4 ranks
// (7+7+6+6) cannot (rank 2's pairs would straddle ranks), so level 0 itself is gathered; hx ten
// times hy, hz coarsens y and z first (semi-coarsening) with x kept whole.
std::unique_ptr<PressureSolver> deep_mg() {
  MgOptions o;
  o.coarsest_cells = 100;
  return std::make_unique<MgPcg>(o);
}
std::unique_ptr<PressureSolver> deep_v_mg() {
  MgOptions o;
  o.coarsest_cells = 100;
  o.gamma = 1;
  return std::make_unique<MgPcg>(o);
}

TEST(MpiPressure, MgPcgIsBitwiseTheSerialSolve) {
  int levels = 0, slabs = 0;
  const int np = world_size();
  for (const Case& c : kCases) {
    check_solver("mgpcg", c, case_grid(c), nullptr, &levels, 1);  // one level: CHOLMOD on the gathered operator
    EXPECT_EQ(levels, 1);
    const int nx = 48;
    check_solver("mgpcg (deep)", c,
                 Grid(Axis::stretched(nx, 0.0, 1.0, 1.01, c.px), Axis::uniform(24, 0.0, 0.5, c.py),
                      Axis::stretched(20, -0.4, 0.0, 0.99)),
                 deep_mg, &levels, 5, &slabs);
    EXPECT_GE(levels, 4);
    // 48 x cells: 24 planes a rank on 2 ranks, 16 on 3 and 12 on 4 halve to 3, 2 and 3 planes
    if (np > 1) {
      EXPECT_GE(slabs, 3);
    } else {
      EXPECT_EQ(slabs, 0);
    }
    check_solver("mgpcg (deep, V-cycle, 26 x cells)", c,
                 Grid(Axis::uniform(26, 0.0, 0.6, c.px), Axis::uniform(24, 0.0, 0.5, c.py), Axis::uniform(20, -0.4, 0.0)),
                 deep_v_mg, &levels, 5, &slabs);
    EXPECT_GE(levels, 3);
    if (np == 4) {
      EXPECT_EQ(slabs, 1);  // 7+7+6+6: level 0 is gathered
    }
    // isotropic cells: x halves from level 0; the aligned slabs (32+30, 20+20+22, 16+16+16+14)
    // keep three levels or more as slabs
    check_solver("mgpcg (isotropic, 62 x cells)", c,
                 Grid(Axis::uniform(62, 0.0, 1.24, c.px), Axis::uniform(24, 0.0, 0.48, c.py), Axis::uniform(20, -0.4, 0.0)),
                 deep_mg, &levels, 5, &slabs);
    if (np > 1) {
      EXPECT_GE(slabs, 3);
    }
    check_solver("mgpcg (semi-coarsening)", c,
                 Grid(Axis::uniform(16, 0.0, 4.0, c.px), Axis::uniform(40, 0.0, 0.4, c.py), Axis::uniform(24, -0.24, 0.0)),
                 deep_mg, &levels, 5, &slabs);
    EXPECT_GE(levels, 3);
    if (np > 1) {
      EXPECT_GE(slabs, 2);  // y and z halve first: the x slabs stay as they are
    }
  }
}

// CHOLMOD factors the operator gathered onto rank 0: the same factor, solution and residual.
TEST(MpiPressure, CholmodIsBitwiseTheSerialSolve) {
  for (const Case& c : kCases) check_solver("cholmod", c, case_grid(c), nullptr, nullptr, 1);
}

}  // namespace
}  // namespace sl::mpitest
