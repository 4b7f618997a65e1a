// The whole free-surface step on x slabs (thesis Figure 3.5): a 3D dam break, a column over the
// first 40 % of the tank's length collapsing along x and y at once, so the surge, the pressure
// cells, the ghost-fluid faces, the extrapolated velocities and the advected fractions all cross
// the slab ends. After every step, on 1 to 4 ranks, every stored F_s, u, v, w and p (ghosts
// included) and every statistic of the step are bitwise the serial whole tank's.
#include "solver/surface/dam_break.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace sl::mpitest {
namespace {

void check_dam_break(const char* solver, int steps) {
  SCOPED_TRACE(std::string("3D dam break with ") + solver);
  DamBreakOptions opt;
  opt.cells_per_a = 5;  // 60 x 22 cells across the tank
  opt.nx = 13;          // uneven slabs
  opt.column_x = 0.4;
  opt.pressure_solver = solver;
  opt.no_slip = false;
  opt.convection = Convection::Upwind;
  DamBreak whole(opt), slab(opt, MPI_COMM_WORLD);
  const int x0 = slab.comm().x_offset();
  const FreeSurfaceFlow& fw = whole.flow();
  const FreeSurfaceFlow& fl = slab.flow();
  ASSERT_EQ(slab.initial_volume(), whole.initial_volume());
  ASSERT_EQ(differences(fl.vof().Fs, fw.vof().Fs, x0, "F_s at t = 0", false), 0);
  long iterations = 0;
  for (int n = 0; n < steps; ++n) {
    SCOPED_TRACE("step " + std::to_string(n + 1));
    const DamBreakSample a = whole.step(), b = slab.step();
    const FreeSurfaceStats& sa = whole.last_stats();
    const FreeSurfaceStats& sb = slab.last_stats();
    EXPECT_EQ(b.dt, a.dt);
    EXPECT_EQ(b.iterations, a.iterations);
    EXPECT_EQ(sb.pressure.residual, sa.pressure.residual);
    EXPECT_EQ(sb.unknowns, sa.unknowns);
    EXPECT_EQ(sb.dirichlet_faces, sa.dirichlet_faces);
    EXPECT_EQ(sb.pockets, sa.pockets);
    EXPECT_EQ(sb.max_divergence, sa.max_divergence);
    EXPECT_EQ(b.volume, a.volume);
    EXPECT_EQ(b.min_Fs, a.min_Fs);
    EXPECT_EQ(b.max_excess, a.max_excess);
    EXPECT_EQ(b.Z, a.Z);
    EXPECT_EQ(slab.front(opt.nx - 1), whole.front(opt.nx - 1));  // a column the last rank holds
    EXPECT_EQ(sb.vof.redistributed_cells, sa.vof.redistributed_cells);
    EXPECT_EQ(differences(fl.vof().Fs, fw.vof().Fs, x0, "F_s", false), 0);
    EXPECT_EQ(differences(fl.state().u, fw.state().u, x0, "u"), 0);
    EXPECT_EQ(differences(fl.state().v, fw.state().v, x0, "v"), 0);
    EXPECT_EQ(differences(fl.state().w, fw.state().w, x0, "w"), 0);
    EXPECT_EQ(differences(fl.state().p, fw.state().p, x0, "p"), 0);
    EXPECT_EQ(differences(fl.pressure_cells(), fw.pressure_cells(), x0, "pressure cells"), 0);
    iterations += a.iterations;
    if (::testing::Test::HasFailure()) break;
  }
  // The surge has crossed at least one slab end along x: water in the last third of the tank.
  double far = 0.0;
  for (int i = 2 * opt.nx / 3; i < opt.nx; ++i) far += whole.front(i, true);
  EXPECT_GT(far, 0.0);
  if (world_rank() == 0)
    std::printf("[ dam break ] %s, %d steps to t = %.4f s: %ld pressure iterations, %zu unknowns, water volume %.17g m^3\n",
                solver, steps, whole.time(), iterations, whole.last_stats().unknowns, whole.sample().volume);
}

TEST(MpiDamBreak, ThreeDimensionalCollapseIsBitwiseTheSerialOne) { check_dam_break("mgpcg", 40); }

}  // namespace
}  // namespace sl::mpitest
