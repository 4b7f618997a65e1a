// Pressure pockets across x slabs: a tank split by two partitions into three chambers, two of them
// full of water under the lid (no free surface: pockets, whose b is made compatible and whose
// pressure is pinned), one half full. The full chambers cross slab ends, and with periodic x one
// of them is a single pocket across the wrap. From a random, divergent initial velocity, after
// every step on 1 to 4 ranks: the number of pockets, every stored u, v, w, p and F_s and the
// step's statistics are bitwise the serial whole tank's. With periodic x the free surface can
// also lie across the wrap (the middle chamber full instead).
#include "solver/flow/flow_state.hpp"
#include "solver/surface/free_surface_flow.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace sl::mpitest {
namespace {

Grid tank(bool px) {
  return Grid(Axis::stretched(px ? 14 : 13, 0.0, 1.3, 1.03, px), Axis::uniform(7, 0.0, 0.7), Axis::uniform(6, 0.0, 0.6));
}

// Two partitions across the tank, x in [0.12, 0.33] and [0.6, 0.82]: more than two cells thick, so
// that whole faces close (a thinner one would leave the cut cells it crosses open on both sides).
std::vector<geo::ConvexPiece> partitions() {
  std::vector<geo::ConvexPiece> v;
  for (const auto& [a, b] : {std::pair{0.12, 0.33}, std::pair{0.6, 0.82}}) {
    geo::ConvexPiece p;
    p.planes = {{Vec3(-1, 0, 0), -a}, {Vec3(1, 0, 0), b},  {Vec3(0, -1, 0), 1.0},
                {Vec3(0, 1, 0), 2.0}, {Vec3(0, 0, -1), 1.0}, {Vec3(0, 0, 1), 2.0}};
    p.bounds.lo = Vec3(a, -1, -1);
    p.bounds.hi = Vec3(b, 2, 2);
    v.push_back(p);
  }
  return v;
}

struct Tank {
  FlowBoundary bc;
  std::unique_ptr<FreeSurfaceFlow> flow;
  // outer_full: the outer chambers full and the middle one half (else the other way round);
  // with periodic x the outer chambers are one, across the wrap
  Tank(const Grid& g, const Comm& comm, int x0, bool outer_full) {
    bc = FlowBoundary::walls(comm);
    FreeSurfaceOptions fo;
    fo.pressure.rel_tol = 1e-11;
    flow = std::make_unique<FreeSurfaceFlow>(g, comm, partitions(), bc, FluidProps{}, fo);
    auto box = [](double x0b, double x1b, double z1) {
      geo::Aabb b;
      b.lo = Vec3(x0b, -1.0, -1.0);
      b.hi = Vec3(x1b, 2.0, z1);
      return b;
    };
    // full: to the lid; else the middle chamber to z = 0.33, or the outer ones to 0.42 east of
    // x = 0 and to 0.25 west of the end (a step in the level across the periodic wrap)
    const double east = outer_full ? 2.0 : 0.42, west = outer_full ? 2.0 : 0.25, middle = outer_full ? 0.33 : 2.0;
    fill_water_boxes(g, flow->apertures(), {box(-1.0, 0.225, east), box(0.71, 2.0, west), box(0.225, 0.71, middle)},
                     partitions(), flow->vof());
    flow->initialise();
    // a random velocity on the open faces of wet cells (divergent: the pockets' b is incompatible)
    FlowState& st = flow->state();
    const Apertures& ap = flow->apertures();
    const Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i)
            st.vel(d)(i, j, k) = (*A[d])(i, j, k) > 0.0 && flow->vof().Fs(i, j, k) > 0.0
                                     ? 0.2 * (2.0 * hashed(i + x0, j, k, 41 + static_cast<unsigned>(d)) - 1.0)
                                     : 0.0;
    flow->apply_bc();
  }
};

void check_pockets(bool px, bool outer_full, int expect_pockets) {
  const std::string name = std::string(px ? "periodic x" : "walled x") + (outer_full ? ", outer chambers full" : ", middle chamber full");
  SCOPED_TRACE(name);
  Slabs s(tank(px));
  Tank W(s.whole, s.whole_comm, 0, outer_full), L(s.local, s.comm, s.x0(), outer_full);
  ASSERT_EQ(differences(L.flow->vof().Fs, W.flow->vof().Fs, s, "F_s at t = 0", false), 0);
  const double dt = 2e-3;
  for (int n = 0; n < 5; ++n) {
    SCOPED_TRACE("step " + std::to_string(n + 1));
    const FreeSurfaceStats a = W.flow->step(dt), b = L.flow->step(dt);
    EXPECT_EQ(a.pockets, expect_pockets);
    EXPECT_EQ(b.pockets, a.pockets);
    EXPECT_EQ(b.unknowns, a.unknowns);
    EXPECT_EQ(b.dirichlet_faces, a.dirichlet_faces);
    EXPECT_EQ(b.pressure.iterations, a.pressure.iterations);
    EXPECT_EQ(b.pressure.residual, a.pressure.residual);
    EXPECT_EQ(b.max_divergence, a.max_divergence);
    EXPECT_EQ(b.volume, a.volume);
    EXPECT_EQ(differences(L.flow->state().u, W.flow->state().u, s, "u"), 0);
    EXPECT_EQ(differences(L.flow->state().v, W.flow->state().v, s, "v"), 0);
    EXPECT_EQ(differences(L.flow->state().w, W.flow->state().w, s, "w"), 0);
    EXPECT_EQ(differences(L.flow->state().p, W.flow->state().p, s, "p"), 0);
    EXPECT_EQ(differences(L.flow->vof().Fs, W.flow->vof().Fs, s, "F_s", false), 0);
    if (world_rank() == 0 && n == 4)
      std::printf("[ pockets ] %s: %d pockets, %zu unknowns, %d pressure iterations, max divergence %.3g 1/s\n",
                  name.c_str(), a.pockets, a.unknowns, a.pressure.iterations, a.max_divergence);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(MpiPockets, TwoFullChambersAcrossSlabEndsAreTwoPockets) { check_pockets(false, true, 2); }
TEST(MpiPockets, AChamberAcrossThePeriodicWrapIsOnePocket) { check_pockets(true, true, 1); }
// The free surface across the periodic wrap: the extrapolation's layers do not cross it (as on
// one process), while the pocket is the middle chamber.
TEST(MpiPockets, AFreeSurfaceAcrossThePeriodicWrap) { check_pockets(true, false, 1); }

}  // namespace
}  // namespace sl::mpitest
