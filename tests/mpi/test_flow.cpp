// The filled-domain flow core on x slabs (thesis Figure 3.5 without the free surface): cut-cell
// apertures clipped per slab, the momentum mask, the velocity boundary conditions, the predictor
// (3.11), the pressure system (3.18) and its solve, the correction (3.17), the divergence and the
// CFL number give bitwise the serial whole grid's fields and statistics, for any number of ranks.
// The slab ends are no walls: a slab owns its east face, its west face is the neighbour's.
#include "solver/apertures.hpp"
#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sl::mpitest {
namespace {

using geo::ConvexPiece;

// A talus along x near y = 0 and a box rotated about x and y, cut by the slab ends.
std::vector<ConvexPiece> obstacles() {
  std::vector<ConvexPiece> v;
  v.push_back(talus(0.55, 0.55));
  const Mat3 R = (Eigen::AngleAxisd(0.37, Vec3::UnitX()) * Eigen::AngleAxisd(0.21, Vec3::UnitY())).toRotationMatrix();
  v.push_back(rotated_box(Vec3(0.71, 0.93, 0.41), R, Vec3(0.33, 0.17, 0.12)));
  return v;
}

struct FlowCase {
  const char* name;
  bool px;             // periodic x (the wrap crosses ranks)
  bool cut;            // talus and box; else an open box
  bool lid;            // the z+ side a lid moving along x
  const char* solver;
};

// 13 walled x cells (uneven slabs), 14 periodic ones.
Grid flow_grid(const FlowCase& c) {
  return Grid(Axis::stretched(c.px ? 14 : 13, 0.0, 1.4, 1.04, c.px), Axis::stretched(11, 0.0, 1.5, 1.03),
              Axis::uniform(9, 0.0, 0.8));
}

struct Setup {
  Apertures ap;
  FlowBoundary bc;
  Setup(const Grid& g, const Comm& comm, const FlowCase& c) : ap(g) {
    if (c.cut)
      compute_apertures(g, comm, obstacles(), ap);
    else
      fill_open_box_apertures(g, comm, ap);
    bc = FlowBoundary::walls(comm);
    if (c.lid) {
      bc.at(2, 1).kind = SideKind::MovingLid;
      bc.at(2, 1).wall_velocity = Vec3(0.4, 0.0, 0.0);
    }
  }
};

FlowOptions flow_options(const FlowCase& c) {
  FlowOptions opt;
  opt.momentum.convection = Convection::Blend;
  opt.momentum.beta = 0.3;
  opt.pressure_solver = c.solver;
  opt.pressure.rel_tol = 1e-11;
  opt.pressure.max_iterations = 20000;
  opt.hydrostatic_split = true;
  opt.x_ref = Vec3(0.0, 0.0, 0.8);
  return opt;
}

// A random initial velocity on the momentum faces, hashed from the global face index.
void initial_velocity(FilledFlow& flow, int x0) {
  FlowState& st = flow.state();
  const Grid& g = st.u.grid();
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i)
          st.vel(d)(i, j, k) =
              flow.momentum_mask().at(d)(i, j, k) ? 0.3 * (2.0 * hashed(i + x0, j, k, 11 + static_cast<unsigned>(d)) - 1.0) : 0.0;
  flow.apply_bc();
}

void check_flow(const FlowCase& c) {
  SCOPED_TRACE(std::string(c.name) + " with " + c.solver);
  Slabs s(flow_grid(c));
  Setup W(s.whole, s.whole_comm, c), L(s.local, s.comm, c);
  // the slab's apertures are its part of the whole's, ghost planes included
  EXPECT_EQ(differences(L.ap.Fb, W.ap.Fb, s, "F_b"), 0);
  EXPECT_EQ(differences(L.ap.Ax, W.ap.Ax, s, "A_x"), 0);
  EXPECT_EQ(differences(L.ap.Ay, W.ap.Ay, s, "A_y"), 0);
  EXPECT_EQ(differences(L.ap.Az, W.ap.Az, s, "A_z"), 0);
  EXPECT_EQ(differences(L.ap.label, W.ap.label, s, "label"), 0);
  FluidProps fl;
  fl.nu = 2e-3;  // a viscous flow: the diffusion stencils cross the slab ends as much as convection
  const FlowOptions opt = flow_options(c);
  FilledFlow fw(s.whole, s.whole_comm, W.ap, W.bc, fl, opt), flw(s.local, s.comm, L.ap, L.bc, fl, opt);
  EXPECT_EQ(differences(flw.momentum_mask().x, fw.momentum_mask().x, s, "mask_x"), 0);
  EXPECT_EQ(flw.pressure_operator().unknowns(), fw.pressure_operator().unknowns());
  initial_velocity(fw, 0);
  initial_velocity(flw, s.x0());
  const double dt = 4e-3;
  EXPECT_EQ(flw.diffusive_dt_limit(), fw.diffusive_dt_limit());
  int iterations = 0;
  double divergence = 0.0;
  for (int n = 0; n < 4; ++n) {
    const FlowStats a = fw.step(dt), b = flw.step(dt);
    SCOPED_TRACE("step " + std::to_string(n + 1));
    EXPECT_TRUE(a.pressure.converged);
    iterations += a.pressure.iterations;
    divergence = a.max_divergence;
    EXPECT_EQ(b.pressure.iterations, a.pressure.iterations);
    EXPECT_EQ(b.pressure.residual, a.pressure.residual);
    EXPECT_EQ(b.max_divergence, a.max_divergence);
    EXPECT_EQ(b.cfl, a.cfl);
    EXPECT_EQ(differences(flw.state().u, fw.state().u, s, "u"), 0);
    EXPECT_EQ(differences(flw.state().v, fw.state().v, s, "v"), 0);
    EXPECT_EQ(differences(flw.state().w, fw.state().w, s, "w"), 0);
    EXPECT_EQ(differences(flw.state().p, fw.state().p, s, "p"), 0);
  }
  // every solve did work (the random field is far from divergence-free; MG-PCG on this small grid
  // solves its coarsest level directly: one iteration a step)
  EXPECT_GE(iterations, 4);
  if (world_rank() == 0)
    std::printf("%s with %s: %zu unknowns, %d pressure iterations in 4 steps, max |D u| %.2e 1/s\n", c.name, c.solver,
                fw.pressure_operator().unknowns(), iterations, divergence);
}

TEST(MpiFlow, CutCellFlowIsBitwiseTheSerialFlow) {
  check_flow({"cut cells, walls", false, true, false, "mgpcg"});
}

TEST(MpiFlow, PeriodicLidDrivenFlowIsBitwiseTheSerialFlow) {
  check_flow({"open box, periodic x, lid", true, false, true, "pcg-jacobi"});
}

TEST(MpiFlow, CutCellFlowWithSorIsBitwiseTheSerialFlow) {
  check_flow({"cut cells, periodic x", true, true, false, "sor"});
}

}  // namespace
}  // namespace sl::mpitest
