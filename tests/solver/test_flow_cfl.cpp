// Time-step control (thesis 3.2.3: the CFL number (3.20), halve when too large, double after
// ten small steps) and the conservative (flux) form of the momentum predictor: total momentum
// of a periodic flow is conserved to round-off by convection, diffusion and projection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

// CFL of a uniform flow (u, v, w) = (1, 2, 0) m/s on cells of h = (0.1, 0.25, 0.5) m with
// δt = 0.01 s: (1/0.1 + 2/0.25) · 0.01 = 0.18 exactly (up to round-off).
TEST(FlowCfl, UniformFlowNumber) {
  Grid g(Axis::uniform(10, 0, 1.0, true), Axis::uniform(4, 0, 1.0, true), Axis::uniform(2, 0, 1.0, true));
  Comm comm(g);
  FlowState s(g);
  s.u.fill(1.0);
  s.v.fill(-2.0);
  EXPECT_NEAR(cfl_number(g, comm, s, 0.01), 0.18, 1e-14);
  // diffusive limit 1/(ν Σ 2/h²) = 1/(1e-3 · (200 + 32 + 8))
  EXPECT_NEAR(diffusive_dt_limit(g, 1e-3), 1.0 / (1e-3 * 240.0), 1e-12);
}

// The aperture-aware limit equals the grid formula on an open box (walls included), and a cut
// cell of F_b ≈ 0.4 with no-slip cut walls lowers it.
TEST(FlowCfl, DiffusiveLimitWithApertures) {
  Grid g(Axis::uniform(1, 0, 1.0), Axis::uniform(8, 0, 1.0), Axis::uniform(8, 0, 1.0));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FluidProps fl;
  fl.nu = 1e-2;
  MomentumOptions mo;
  mo.no_slip_cut_walls = true;
  const double open = momentum_diffusive_dt_limit(g, comm, ap, fl, mo, open_face_mask(g, comm, ap));
  EXPECT_NEAR(open, diffusive_dt_limit(g, fl.nu), 1e-12 * open);
  // cut the top row: F_b = 0.4, its top faces are walls already; side faces 0.4 open
  for (int j = -Grid::ng; j < 8 + Grid::ng; ++j) {
    ap.Fb(0, j, 7) = j >= 0 && j < 8 ? 0.4 : 0.0;
    if (j >= 0 && j < 7) ap.Ay(0, j, 7) = 0.4;
  }
  const double cut = momentum_diffusive_dt_limit(g, comm, ap, fl, mo, open_face_mask(g, comm, ap));
  std::printf("diffusive limit: open %.4e s, with a cut row %.4e s\n", open, cut);
  EXPECT_LT(cut, 0.8 * open);
}

// The thesis rule: too large → halved (repeatedly until below cfl_max); ten consecutive small
// steps → doubled; bounded by dt_max and the extra limit.
TEST(FlowCfl, HalveAndDoubleRule) {
  TimeStepControl c;
  c.cfl_max = 0.5;
  c.cfl_small = 0.2;
  c.dt_max = 0.3;
  EXPECT_DOUBLE_EQ(c.next(0.1, 0.6), 0.05);   // 0.6 > 0.5: halve once
  EXPECT_DOUBLE_EQ(c.next(0.1, 1.7), 0.025);  // halve until CFL 0.425
  double dt = 0.01;
  for (int n = 0; n < 9; ++n) dt = c.next(dt, 0.1);
  EXPECT_DOUBLE_EQ(dt, 0.01);                 // nine small steps: unchanged
  dt = c.next(dt, 0.1);
  EXPECT_DOUBLE_EQ(dt, 0.02);                 // the tenth doubles
  for (int n = 0; n < 5; ++n) dt = c.next(dt, 0.1);
  dt = c.next(dt, 0.3);                       // a normal step resets the count
  for (int n = 0; n < 9; ++n) dt = c.next(dt, 0.1);
  EXPECT_DOUBLE_EQ(dt, 0.02);
  EXPECT_DOUBLE_EQ(c.next(0.2, 0.1, 0.15), 0.15);  // extra (diffusive) limit
  EXPECT_DOUBLE_EQ(c.next(0.5, 0.3), 0.3);         // dt_max
}

namespace {

// Total momentum Σ_f V_f q_f of component d over the distinct faces of a fully periodic grid.
double total_momentum(const Grid& g, const FlowState& s, int d) {
  double m = 0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const int id[3] = {i, j, k};
        double V = 1;
        for (int e = 0; e < 3; ++e) V *= e == d ? g.axis(e).dc(id[e]) : g.axis(e).h(id[e]);
        m += V * s.vel(d)(i, j, k);
      }
  return m;
}

}  // namespace

// Periodic 3D box on a stretched (periodic) grid with a random initial velocity: the flux form
// moves momentum between control volumes only (each CV-face flux is added to one CV and
// subtracted from its neighbour with the same value), and the pressure gradient of a periodic
// field sums to zero, so Σ V q is conserved to round-off for upwind, central and blend:
// |ΔP| ≤ 1e-12 · Σ V |q| over 10 steps (round-off of ~10⁴ terms, ~1e-14 per step).
TEST(FlowConservation, PeriodicMomentumRoundOff) {
  Grid g(Axis::stretched(8, 0, 1.0, 1.1, true), Axis::uniform(10, 0, 1.3, true), Axis::stretched(6, 0, 0.7, 0.9, true));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  for (Convection conv : {Convection::Upwind, Convection::Central, Convection::Blend}) {
    FluidProps fl;
    fl.rho = 1.0;
    fl.nu = 1e-3;
    fl.g = Vec3::Zero();
    FlowOptions opt;
    opt.momentum.convection = conv;
    opt.momentum.beta = 0.3;
    opt.pressure_solver = "cholmod";
    FilledFlow flow(g, comm, ap, FlowBoundary::walls(g), fl, opt);
    FlowState& s = flow.state();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) s.vel(d)(i, j, k) = U(rng) + (d == 0 ? 0.5 : 0.0);
    flow.apply_bc();
    double P0[3], scale = 0;
    for (int d = 0; d < 3; ++d) P0[d] = total_momentum(g, s, d);
    for (int d = 0; d < 3; ++d)
      for (std::size_t f = 0; f < g.size(); ++f) scale = std::max(scale, std::abs(s.vel(d)[f]));
    scale *= 1.0 * 1.3 * 0.7;  // Σ V |q| ≤ max|q| · volume
    const FlowState s0 = s;
    for (int n = 0; n < 10; ++n) flow.step(1e-3);
    double change = 0;  // the flow must actually evolve (projection + 10 steps of transport)
    for (int d = 0; d < 3; ++d)
      for (std::size_t f = 0; f < g.size(); ++f) {
        ASSERT_TRUE(std::isfinite(s.vel(d)[f]));
        change = std::max(change, std::abs(s.vel(d)[f] - s0.vel(d)[f]));
      }
    EXPECT_GT(change, 0.1);
    for (int d = 0; d < 3; ++d) {
      const double dP = total_momentum(g, s, d) - P0[d];
      std::printf("convection %d: component %d momentum change %.2e (scale %.2e)\n", static_cast<int>(conv), d, dP,
                  scale);
      EXPECT_LE(std::abs(dP), 1e-12 * scale);
    }
  }
}
