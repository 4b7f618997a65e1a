// Projection over cut cells (thesis (3.16)–(3.18) with edge apertures, 3.2.1): a filled 3D
// domain with a slanted talus and a rotated box obstacle. After projecting a random tentative
// velocity the discrete divergence vanishes in every open cell, and a still tank under gravity
// stays still (gravity as a face force balanced by the discrete hydrostatic pressure).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "solver/apertures.hpp"
#include "solver/flow/filled_flow.hpp"

using namespace sl;
using geo::ConvexPiece;
using geo::Plane;

namespace {

// Talus: the solid below the plane z = (y1 − y) tanθ near the quay (y small), inside a slab.
ConvexPiece talus(double y1, double theta) {
  ConvexPiece p;
  const double s = std::sin(theta), c = std::cos(theta);
  p.planes = {{Vec3(0, s, c), y1 * s}, {Vec3(0, -1, 0), 1.0}, {Vec3(0, 0, -1), 1.0}, {Vec3(-1, 0, 0), 1.0},
              {Vec3(1, 0, 0), 2.0}};
  p.bounds.lo = Vec3(-1, -1, -1);
  p.bounds.hi = Vec3(2, y1 + 1, y1 * std::tan(theta) + 1);
  return p;
}

// A box of half-sizes a centred at x0, rotated by angle phi about the x axis.
ConvexPiece rotated_box(const Vec3& x0, const Vec3& a, double phi) {
  const Mat3 R = Eigen::AngleAxisd(phi, Vec3::UnitX()).toRotationMatrix();
  ConvexPiece p;
  for (int d = 0; d < 3; ++d)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const Vec3 n = sgn * R.col(d);
      p.planes.push_back({n, n.dot(x0) + a[d]});
    }
  const double r = a.norm();
  p.bounds.lo = x0 - Vec3::Constant(r);
  p.bounds.hi = x0 + Vec3::Constant(r);
  return p;
}

struct CutDomain {
  Grid g;
  Comm comm;
  Apertures ap;
  CutDomain(int nx, int ny, int nz)
      : g(Axis::uniform(nx, 0.0, 1.0), Axis::stretched(ny, 0.0, 2.0, 1.03), Axis::uniform(nz, 0.0, 1.0)), comm(g), ap(g) {
    const std::vector<ConvexPiece> pieces = {talus(0.83, 0.55), rotated_box(Vec3(0.47, 1.31, 0.52), Vec3(0.21, 0.17, 0.13), 0.37)};
    compute_apertures(g, comm, pieces, ap);
  }
  int cut_cells() const {
    int n = 0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i)
          if (ap.Fb(i, j, k) > 0.0 && ap.Fb(i, j, k) < 1.0) ++n;
    return n;
  }
};

double min_open_fb(const CutDomain& D) {
  double m = 1.0;
  for (int k = 0; k < D.g.nz(); ++k)
    for (int j = 0; j < D.g.ny(); ++j)
      for (int i = 0; i < D.g.nx(); ++i)
        if (D.ap.Fb(i, j, k) > 0.0) m = std::min(m, D.ap.Fb(i, j, k));
  return m;
}

double projected_divergence(const CutDomain& D, const std::string& solver_name, double tol, int* iterations) {
  const Grid& g = D.g;
  PoissonOperator A(g, D.comm);
  assemble_pressure_operator(g, D.comm, D.ap, A);
  const FaceMask mask = open_face_mask(g, D.comm, D.ap);
  FlowState star(g), s(g);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int d = 0; d < 3; ++d)
    for (std::size_t f = 0; f < g.size(); ++f) star.vel(d)[f] = mask.at(d)[f] ? U(rng) : 0.0;
  const double dt = 1e-2, rho = 1000.0;
  Field b(g, Where::Cell, "b"), p(g, Where::Cell, "p");
  build_pressure_rhs(A, D.ap, star, dt, rho, b);
  auto solver = make_pressure_solver(solver_name);
  solver->setup(A);
  SolverOptions opt;
  opt.rel_tol = tol;
  const SolveStats st = solver->solve(A, b, p, opt);
  *iterations = st.iterations;
  correct_velocity(A, mask, p, dt, rho, star, s);
  const double div_star = max_divergence(A, D.ap, star);
  const double div = max_divergence(A, D.ap, s);
  std::printf("cut cells (%s): %zu unknowns, max |D u*| = %.3e 1/s, max |D u| = %.3e 1/s, relative %.2e, "
              "%d iterations, residual %.1e\n",
              solver_name.c_str(), A.unknowns(), div_star, div, div / div_star, st.iterations, st.residual);
  return div / div_star;
}

}  // namespace

// The random ũ (|ũ| ≤ 1 m/s) has max |D ũ| ≈ 10²–10⁴ 1/s in the cut cells (small F_b); the
// projected field's divergence is asserted < 1e-10 of it in every open cell (relative to the
// tentative divergence: the direct solve leaves only round-off, ~1e-14 relative). The same
// with PCG at rel_tol 1e-14 (the divergence is the residual divided by ρ/δt · F_b V, so a
// tight tolerance is what the 1e-10 bound needs in cells with F_b ≈ 1e-3).
TEST(FlowCutCells, ProjectionDivergenceFree) {
  CutDomain D(8, 20, 12);
  std::printf("cut-cell domain: %s, %d cut cells, min open F_b %.2e\n", D.g.describe().c_str(), D.cut_cells(),
              min_open_fb(D));
  ASSERT_GT(D.cut_cells(), 50);
  int it = 0;
  EXPECT_LT(projected_divergence(D, "cholmod", 0.0, &it), 1e-10);
  EXPECT_LT(projected_divergence(D, "pcg-jacobi", 1e-14, &it), 1e-10);
}

namespace {

double still_tank_speed(bool split, const std::string& solver, double tol, int steps, int* max_it) {
  CutDomain D(8, 20, 12);
  FlowBoundary bc = FlowBoundary::walls(D.g);
  FluidProps fl;  // water, g = −9.81 e_z
  FlowOptions opt;
  opt.momentum.convection = Convection::Central;
  opt.pressure_solver = solver;
  opt.pressure.rel_tol = tol;
  opt.hydrostatic_split = split;
  opt.x_ref = Vec3(0, 0, 1.0);
  FilledFlow flow(D.g, D.comm, D.ap, bc, fl, opt);
  flow.apply_bc();
  *max_it = 0;
  double umax = 0;
  for (int n = 0; n < steps; ++n) {
    const FlowStats st = flow.step(1e-2);
    *max_it = std::max(*max_it, st.pressure.iterations);
  }
  const FlowState& s = flow.state();
  for (int d = 0; d < 3; ++d)
    for (std::size_t f = 0; f < D.g.size(); ++f)
      umax = std::isfinite(s.vel(d)[f]) ? std::max(umax, std::abs(s.vel(d)[f])) : 1e300;
  // the pressure must be hydrostatic: p(bottom cell) − p(top cell) = ρ g Δz in an open column
  const int i = D.g.nx() / 2, j = D.g.ny() - 1;
  const double dp = s.p(i, j, 0) - s.p(i, j, D.g.nz() - 1);
  const double dz = D.g.z().centre(D.g.nz() - 1) - D.g.z().centre(0);
  std::printf("still tank (%s, %s): max |u| after %d steps of 0.01 s = %.2e m/s, max iterations %d, "
              "p_bottom − p_top = %.6f Pa (ρ g Δz = %.6f)\n",
              split ? "hydrostatic split" : "gravity as face force", solver.c_str(), steps, umax, *max_it, dp,
              fl.rho * 9.81 * dz);
  EXPECT_NEAR(dp, fl.rho * 9.81 * dz, 1e-9 * fl.rho * 9.81 * dz);
  return umax;
}

}  // namespace

// Gravity enters as a face force g on every open face; the discrete hydrostatic pressure
// p_c = ρ g·x_c balances it exactly face by face ((p_nb − p_c)/Δc = ρ g_d), so it is the
// exact solution of (3.18) and |u| stays at round-off if the solve is tight (rel_tol 1e-13,
// warm-started from the previous pressure: after the first step the residual starts at
// round-off and few or no iterations are needed). With the hydrostatic split the balance
// holds analytically and the solve sees a zero right-hand side. Bound |u| ≤ 1e-10 m/s
// after 1000 steps (the brief). 3 × 1000 steps: ~2 s in Release, minutes under ASan (Heavy).
TEST(FlowCutCells, StillTankStaysStillHeavy) {
  int it = 0;
  EXPECT_LE(still_tank_speed(false, "cholmod", 0.0, 1000, &it), 1e-10);
  EXPECT_LE(still_tank_speed(false, "pcg-jacobi", 1e-13, 1000, &it), 1e-10);
  EXPECT_LE(still_tank_speed(true, "pcg-jacobi", 1e-13, 1000, &it), 1e-10);
}
