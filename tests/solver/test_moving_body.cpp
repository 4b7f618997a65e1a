// A solid moving through the fixed grid (issue 11): geometric conservation of the swept volume
// and closure of every cut cell's surface under random rigid motion; a floating box at rest stays
// at rest with buoyancy and righting moment of the exactly clipped volume; added mass of circular
// and square sections accelerated from rest in a closed tank (ideal-fluid limit); water volume
// and bounds through a violent heave that pushes a box under and pulls it out.
#include "geometry/box_hull.hpp"
#include "geometry/hull.hpp"
#include "geometry/prism.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <omp.h>
#include <random>

namespace sl {
namespace {

// A polygon prism along x (geo::polygon_prism) as a moving body.
MovingBody polygon_prism(int sides, double R, double half_len) {
  geo::PrismPiece pr = geo::polygon_prism(sides, R, half_len);
  return MovingBody{{std::move(pr.piece)}, {std::move(pr.vertices)}};
}

MovingBody box_body(const Vec3& lo, const Vec3& hi) {
  geo::ConvexPiece p;
  std::vector<Vec3> v;
  for (int d = 0; d < 3; ++d) {
    Vec3 n = Vec3::Zero();
    n[d] = 1.0;
    p.planes.push_back({n, hi[d]});
    p.planes.push_back({-n, -lo[d]});
  }
  for (int c = 0; c < 8; ++c) v.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
  p.bounds = geo::Aabb{lo, hi};
  return MovingBody{{p}, {v}};
}

double body_volume(const MovingBody& b) {
  double v = 0.0;
  for (const auto& p : b.pieces) v += geo::clip(p).volume();
  return v;
}

// |Σ_f A_f S_f n_f + S_b n_b| / (cell surface) over the cut cells of the body region, with
// S_b n_b = −Σ (area vectors of the body faces of cell ∩ piece) (out of the fluid).
double worst_closure(const Grid& g, const Apertures& ap, const std::vector<geo::ConvexPiece>& body) {
  double worst = 0.0;
  for (const auto& piece : body) {
    const CellRange r = cells_overlapping(g, piece.bounds);
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
          const double Fb = ap.Fb(i, j, k);
          if (!(Fb > 0.0 && Fb < 1.0)) continue;
          const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
          const double S[3] = {hy * hz, hx * hz, hx * hy};
          Vec3 sum = Vec3::Zero();
          const Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
          for (int d = g.is_2d() ? 1 : 0; d < 3; ++d) {
            std::array<int, 3> lo{i, j, k};
            lo[static_cast<std::size_t>(d)] -= 1;
            sum[d] += S[d] * ((*A[d])(i, j, k) - (*A[d])(lo[0], lo[1], lo[2]));
          }
          const geo::Aabb box{Vec3(g.x().face(i), g.y().face(j), g.z().face(k)),
                              Vec3(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1))};
          for (const auto& p2 : body) {
            const geo::Polyhedron P = geo::clip_box(box, p2);
            for (std::size_t f = 0; f < P.faces.size(); ++f)
              if (P.tags[f] >= 0) {
                Vec3 a = P.area_vector(f);
                if (g.is_2d()) a.x() = 0.0;  // the prism's x faces lie outside the slice
                sum -= a;
              }
          }
          const double area = g.is_2d() ? 2.0 * (S[1] + S[2]) : 2.0 * (S[0] + S[1] + S[2]);
          worst = std::max(worst, sum.norm() / area);
        }
  }
  return worst;
}

struct ConservationResult {
  double worst_swept = 0.0, worst_closure = 0.0;
  std::size_t reclipped = 0;
};

// `steps` random rigid steps of the body (translation up to 0.3 h per axis, rotation up to
// 0.05 rad about a random axis; in 2D about x only) inside a closed box of water.
ConservationResult random_motion(const Grid& g, MovingBody body, int steps, unsigned seed, bool check_closure) {
  Comm comm(g);
  FreeSurfaceOptions opt;
  const double V = body_volume(body);
  RigidState s;
  s.x = Vec3(g.x().centre(0) * 0.0 + 0.5 * (g.x().lo() + g.x().hi()), 0.5 * (g.y().lo() + g.y().hi()),
             0.5 * (g.z().lo() + g.z().hi()));
  FreeSurfaceFlow flow(g, comm, {}, body, s, FlowBoundary::walls(g), FluidProps{}, opt);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double h = std::min(g.y().min_h(), g.z().min_h());
  const Vec3 centre = s.x;
  ConservationResult r;
  for (int n = 0; n < steps; ++n) {
    Vec3 dx(g.is_2d() ? 0.0 : U(rng), U(rng), U(rng));
    RigidState next = s;
    next.x = s.x + 0.3 * h * dx;
    next.x = centre + (next.x - centre).cwiseMax(Vec3::Constant(-3 * h)).cwiseMin(Vec3::Constant(3 * h));  // stay inside
    Vec3 axis = g.is_2d() ? Vec3(1.0, 0.0, 0.0) : Vec3(U(rng), U(rng), U(rng)).normalized();
    next.q = (Quat(Eigen::AngleAxisd(0.05 * U(rng), axis)) * s.q).normalized();
    flow.begin_step(1.0);
    flow.place_body(next);
    r.worst_swept = std::max(r.worst_swept, std::abs(flow.stats().swept_volume) / V);
    r.reclipped = std::max(r.reclipped, flow.stats().reclipped_cells);
    if (check_closure) r.worst_closure = std::max(r.worst_closure, worst_closure(g, flow.apertures(), flow.body_pieces()));
    s = next;
  }
  return r;
}

TEST(MovingBodyGeometry, SweptVolumeAndClosure2D) {
  // Must-show 1 (2D): a 24-gon prism, R = 0.3 m, on a 60 × 60 grid of a 2 m box, 500 steps.
  const Grid g(Axis::uniform(1, -0.05, 0.05), Axis::uniform(60, -1.0, 1.0), Axis::uniform(60, -1.0, 1.0));
  MovingBody b = polygon_prism(24, 0.3, 1.0);
  // the body's volume inside the slice (the prism is longer than the slice)
  const ConservationResult r = random_motion(g, b, 500, 11u, true);
  std::printf("2D random rigid motion: max |Σ V ΔF_b| / V_body %.2e, max closure %.2e, re-clipped cells %zu\n",
              r.worst_swept, r.worst_closure, r.reclipped);
  EXPECT_LE(r.worst_swept, 1e-13);
  EXPECT_LE(r.worst_closure, 1e-12);
}

TEST(MovingBodyGeometry, SweptVolumeAndClosure3D) {
  // Must-show 1 (3D): a box 0.6 × 0.3 × 0.2 m turned and moved freely on a 24³ grid, 500 steps.
  const Grid g(Axis::uniform(24, -1.0, 1.0), Axis::uniform(24, -1.0, 1.0), Axis::uniform(24, -1.0, 1.0));
  const ConservationResult r = random_motion(g, box_body(Vec3(-0.3, -0.15, -0.1), Vec3(0.3, 0.15, 0.1)), 500, 7u, true);
  std::printf("3D random rigid motion: max |Σ V ΔF_b| / V_body %.2e, max closure %.2e, re-clipped cells %zu\n",
              r.worst_swept, r.worst_closure, r.reclipped);
  EXPECT_LE(r.worst_swept, 1e-13);
  EXPECT_LE(r.worst_closure, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// A floating box at rest (must-show 2): Van Hooren's 2a box (l 1.76, b 0.47, h 0.228 m, m 47.8 kg,
// KG 0.162 m) at its Archimedes draft in still water, held upright or heeled.

// Van Hooren's 2a box hull (l, b, h, KG as above).
geo::BoxHull box_2a(double L, double B, double H, double KG) {
  geo::BoxHullParams bp;
  bp.l_v = L;
  bp.b_v = B;
  bp.h_v = H;
  bp.KG = KG;
  return geo::BoxHull(bp);
}

struct AtRestResult {
  double max_u = 0.0, buoyancy_err = 0.0, moment_err = 0.0, volume_err = 0.0;
  double F = 0.0, F_ref = 0.0, M = 0.0, M_ref = 0.0;
  int steps = 0;
};

AtRestResult floating_box(int nx, int ny, int nz, double heel, double t_end, double dt) {
  const double rho = 999.63, gz = 9.81, L = 1.76, B = 0.47, H = 0.228, m = 47.8, KG = 0.162;
  const double T = m / (rho * L * B), level = 0.0;
  const bool two_d = nx == 1;
  const double xh = two_d ? 0.05 : 1.2;  // 2D: a 0.1 m slice
  const Grid g(Axis::uniform(nx, -xh, xh), Axis::uniform(ny, -0.75, 0.75), Axis::uniform(nz, -0.25, 0.2));
  Comm comm(g);
  FluidProps fluid;
  fluid.rho = rho;
  fluid.g = Vec3(0.0, 0.0, -gz);
  FreeSurfaceOptions opt;
  opt.pressure.rel_tol = 1e-12;
  const geo::BoxHull hull = box_2a(L, B, H, KG);
  RigidState s;
  s.x = Vec3(0.0, 0.0, level - T + KG);
  s.q = Quat(Eigen::AngleAxisd(heel, Vec3::UnitX()));
  FreeSurfaceFlow flow(g, comm, {}, MovingBody{hull.body_pieces(), hull.body_piece_vertices()}, s, FlowBoundary::walls(g),
                       fluid, opt);
  fill_water_level(g, flow.apertures(), level, flow.solid_pieces(), flow.vof());
  flow.initialise();
  // the exactly clipped submerged volume inside the domain and its centroid
  double Vsub = 0.0;
  Vec3 cB = Vec3::Zero();
  for (const auto& p : flow.body_pieces()) {
    const geo::Polyhedron P = geo::clip(p, {{Vec3(0, 0, 1), level}, {Vec3(1, 0, 0), xh}, {Vec3(-1, 0, 0), xh}});
    Vsub += P.volume();
    cB += P.volume() * P.centroid();
  }
  cB /= Vsub;
  const double V0 = water_volume(g, comm, flow.vof());
  AtRestResult r;
  r.F_ref = rho * gz * Vsub;
  r.M_ref = (cB - s.x).cross(Vec3(0.0, 0.0, r.F_ref)).x();  // about G: ρ g ∇ GZ
  while (flow.time() < t_end - 1e-12) {
    const FreeSurfaceStats st = flow.step(dt, s);
    ++r.steps;
    r.max_u = std::max(r.max_u, flow.max_wet_velocity());
    r.F = st.wrench.raw.force.z();
    r.M = st.wrench.raw.torque.x();
  }
  r.buoyancy_err = std::abs(r.F - r.F_ref) / r.F_ref;
  r.moment_err = heel != 0.0 ? std::abs(r.M - r.M_ref) / std::abs(r.M_ref) : std::abs(r.M) / (r.F_ref * B);
  r.volume_err = std::abs(water_volume(g, comm, flow.vof()) - V0) / V0;
  return r;
}

TEST(MovingBodyFlow, FloatingBoxAtRestCoarse2D) {
  for (double heel : {0.0, 0.2}) {
    const AtRestResult r = floating_box(1, 80, 30, heel, 0.5, 0.01);
    std::printf("floating 2a box 2D 80x30, heel %.1f rad, %d steps: max|u| %.2e m/s, F err %.2e, M err %.2e, volume %.1e\n",
                heel, r.steps, r.max_u, r.buoyancy_err, r.moment_err, r.volume_err);
    EXPECT_LE(r.max_u, 1e-8);
    EXPECT_LE(r.buoyancy_err, 2e-3);
    EXPECT_LE(r.moment_err, 2e-2);
    EXPECT_LE(r.volume_err, 1e-12);
  }
}

TEST(MovingBodyFlow, FloatingBoxAtRest2DHeavy) {
  for (double heel : {0.0, 0.2}) {
    const AtRestResult r = floating_box(1, 160, 60, heel, 2.0, 0.01);
    std::printf("floating 2a box 2D 160x60, heel %.1f rad, %d steps: max|u| %.2e m/s, F %.6f N vs %.6f (err %.2e), "
                "M %.6e vs %.6e N m (err %.2e), volume %.1e\n",
                heel, r.steps, r.max_u, r.F, r.F_ref, r.buoyancy_err, r.M, r.M_ref, r.moment_err, r.volume_err);
    EXPECT_LE(r.max_u, 1e-8);
    EXPECT_LE(r.buoyancy_err, 2e-3);
    EXPECT_LE(r.moment_err, 2e-2);
    EXPECT_LE(r.volume_err, 1e-12);
  }
}

TEST(MovingBodyFlow, FloatingBoxAtRest3DHeavy) {
  for (double heel : {0.0, 0.2}) {
    const AtRestResult r = floating_box(40, 100, 40, heel, 2.0, 0.02);
    std::printf("floating 2a box 3D 40x100x40, heel %.1f rad, %d steps: max|u| %.2e m/s, F %.6f N vs %.6f (err %.2e), "
                "M %.6e vs %.6e N m (err %.2e), volume %.1e\n",
                heel, r.steps, r.max_u, r.F, r.F_ref, r.buoyancy_err, r.M, r.M_ref, r.moment_err, r.volume_err);
    EXPECT_LE(r.max_u, 1e-8);
    EXPECT_LE(r.buoyancy_err, 2e-3);
    EXPECT_LE(r.moment_err, 2e-2);
  }
}

// ---------------------------------------------------------------------------------------------
// Added mass in the ideal-fluid limit (must-show 3): a section accelerated from rest at constant a
// in a closed, water-filled square tank (no gravity, no viscosity). The discrete scheme reaches
// its steady response from the second step (the swept volume of step n is ½ a δt²(2n − 1)), so
// F is averaged over steps 2–8; the body moves < 0.05 cells in all.

double added_mass_coefficient(const MovingBody& body, double area, double tank, int n) {
  const double rho = 1000.0, a = 1.0;
  const Grid g(Axis::uniform(1, -0.05, 0.05), Axis::uniform(n, -0.5 * tank, 0.5 * tank), Axis::uniform(n, -0.5 * tank, 0.5 * tank));
  Comm comm(g);
  FluidProps fluid;
  fluid.rho = rho;
  fluid.nu = 0.0;
  fluid.g = Vec3::Zero();
  FreeSurfaceOptions opt;
  opt.momentum.convect = false;
  opt.momentum.gravity = false;
  opt.pressure.rel_tol = 1e-12;
  RigidState s;
  FreeSurfaceFlow flow(g, comm, {}, body, s, FlowBoundary::walls(g), fluid, opt);
  fill_water_level(g, flow.apertures(), 10.0 * tank, flow.solid_pieces(), flow.vof());
  flow.initialise();
  const double h = tank / n;
  const double dt = std::sqrt(0.1 * h / a / 64.0);  // 8 steps: ½ a (8 δt)² = 0.05 h
  double sum = 0.0;
  int cnt = 0;
  for (int step = 1; step <= 8; ++step) {
    RigidState next;
    const double t = step * dt;
    next.x = Vec3(0.0, 0.5 * a * t * t, 0.0);
    next.v = Vec3(0.0, a * t, 0.0);
    const FreeSurfaceStats st = flow.step(dt, next);
    EXPECT_EQ(st.pockets, 1) << st.dirichlet_faces << " dirichlet faces, unknowns " << st.unknowns;  // the closed tank is one component without a free surface
    if (step >= 2) {
      sum += st.wrench.raw.force.y();
      ++cnt;
    }
  }
  const double F = sum / cnt;
  return -F / (rho * area * 0.1 * a);
}

TEST(MovingBodyFlow, AddedMassCoarseCircle) {
  // the fast version: R/h = 5 in a tank of side 20 R (blockage raises C_a by about 2 %)
  const double R = 0.1;
  const double Ca = added_mass_coefficient(polygon_prism(64, R, 1.0), 32 * R * R * std::sin(2 * M_PI / 64), 20 * R, 100);
  std::printf("added mass, 64-gon R/h = 5, tank 20 R: F/(rho A a) = %.4f\n", Ca);
  EXPECT_NEAR(Ca, 1.0, 0.05);
}

TEST(MovingBodyFlow, AddedMassCircleHeavy) {
  // R/h = 10 in a tank of side 20 R (CI; the 40 R tank is AddedMassCircleAndSquareSlow)
  const double R = 0.1;
  const double Ca = added_mass_coefficient(polygon_prism(64, R, 1.0), 32 * R * R * std::sin(2 * M_PI / 64), 20 * R, 200);
  std::printf("added mass, 64-gon R/h = 10, tank 20 R: F/(rho A a) = %.4f\n", Ca);
  EXPECT_NEAR(Ca, 1.0, 0.03);
}

TEST(MovingBodyFlow, AddedMassSquareCoarse) {
  // A grid-aligned square of side 2a (C_a = 1.51 relative to ρ π a², validation-data README) at
  // a/h = 5 in a tank of side 40 a. Its sides lie on grid faces up to the round-off of the grid
  // coordinates: those faces must be closed (geo::clipped_area), else the corner cells the hull
  // uncovers open fully onto the side flow and C_a comes out 5 % higher.
  const double as = 0.1;
  const double Cs = added_mass_coefficient(box_body(Vec3(-1, -as, -as), Vec3(1, as, as)), 4 * as * as, 40 * as, 200);
  const double Cs_pi = Cs * 4.0 / M_PI;
  std::printf("added mass, square 2a, a/h = 5, tank 40 a: F/(rho pi a^2 acc) = %.4f (reference 1.51)\n", Cs_pi);
  EXPECT_NEAR(Cs_pi / 1.51, 1.0, 0.04);
}

TEST(MovingBodyFlow, AddedMassCircleAndSquareSlow) {
  const double R = 0.1;
  // R/h = 10 in a tank of side 40 R
  const double Ca = added_mass_coefficient(polygon_prism(64, R, 1.0), M_PI * R * R * std::cos(M_PI / 64) * std::sin(M_PI / 64) * 64 / M_PI, 40 * R, 400);
  std::printf("added mass, 64-gon R/h = 10, tank 40 R: F/(rho A a) = %.4f (1 exact in an unbounded fluid)\n", Ca);
  EXPECT_NEAR(Ca, 1.0, 0.03);
  // a grid-aligned square of side 2a: C_a = 1.51 ρ π a² (validation-data README)
  const double as = 0.1;
  const double Cs = added_mass_coefficient(box_body(Vec3(-1, -as, -as), Vec3(1, as, as)), 4 * as * as, 40 * as, 400);
  const double Cs_pi = Cs * 4.0 / M_PI;  // relative to ρ π a²
  std::printf("added mass, square 2a, a/h = 10, tank 40 a: F/(rho pi a^2 acc) = %.4f (reference 1.51)\n", Cs_pi);
  EXPECT_NEAR(Cs_pi / 1.51, 1.0, 0.03);
}

TEST(MovingBodyFlow, AddedMassCircleFineSlow) {
  const double R = 0.1;
  const double Ca = added_mass_coefficient(polygon_prism(128, R, 1.0), M_PI * R * R * std::sin(2 * M_PI / 128) * 128 / (2 * M_PI), 40 * R, 800);
  std::printf("added mass, 128-gon R/h = 20, tank 40 R: F/(rho A a) = %.4f\n", Ca);
  EXPECT_NEAR(Ca, 1.0, 0.02);
}

// ---------------------------------------------------------------------------------------------
// Volume through violent motion (must-show 6): a box (beam 0.3 m, height 0.2 m, draft 0.05 m at
// rest) heaved harmonically with an amplitude equal to its draft, period 1 s, 3 periods: pushed
// to twice its draft and pulled out until its keel reaches the still level.

struct ViolentResult {
  double max_dV = 0.0, min_Fs = 0.0, max_excess = 0.0, spike_raw = 0.0, spike_filtered = 0.0;
  bool finite = true;
  int steps = 0;
  double seconds = 0.0;
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phases{};
};

// Largest |F_n − M_n| over the force range, M_n the running median of 11 steps.
double spike_index(const std::vector<double>& F) {
  if (F.size() < 12) return 0.0;
  const auto [lo, hi] = std::minmax_element(F.begin(), F.end());
  const double range = *hi - *lo;
  double worst = 0.0;
  for (std::size_t n = 5; n + 5 < F.size(); ++n) {
    std::vector<double> w(F.begin() + static_cast<std::ptrdiff_t>(n - 5), F.begin() + static_cast<std::ptrdiff_t>(n + 6));
    std::nth_element(w.begin(), w.begin() + 5, w.end());
    worst = std::max(worst, std::abs(F[n] - w[5]));
  }
  return range > 0.0 ? worst / range : 0.0;
}

ViolentResult violent_heave(int nx, int ny, int nz, double periods, bool filter) {
  const double B = 0.3, H = 0.2, T = 0.05, P = 1.0, level = 0.0;
  const bool two_d = nx == 1;
  const double xh = two_d ? 0.05 : 0.4;
  const Grid g(Axis::uniform(nx, -xh, xh), Axis::uniform(ny, -1.0, 1.0), Axis::uniform(nz, -0.5, 0.3));
  Comm comm(g);
  FluidProps fluid;
  FreeSurfaceOptions opt;
  opt.pressure_filter = filter;
  const double L = two_d ? 1.0 : 0.4;  // 3D: a box of length 0.4 m in a 0.8 m long tank
  MovingBody body = box_body(Vec3(-L / 2, -B / 2, -H / 2), Vec3(L / 2, B / 2, H / 2));
  RigidState s;
  const double z0 = level - T + H / 2;
  s.x = Vec3(0.0, 0.0, z0);
  FreeSurfaceFlow flow(g, comm, {}, body, s, FlowBoundary::walls(g), fluid, opt);
  fill_water_level(g, flow.apertures(), level, flow.solid_pieces(), flow.vof());
  flow.initialise();
  const double V0 = water_volume(g, comm, flow.vof());
  const double w = 2.0 * M_PI / P;
  auto state = [&](double t) {
    RigidState r;
    r.x = Vec3(0.0, 0.0, z0 - T * std::sin(w * t));  // down first
    r.v = Vec3(0.0, 0.0, -T * w * std::cos(w * t));
    return r;
  };
  ViolentResult res;
  std::vector<double> Fraw, Ffilt;
  double t = 0.0, dt = 1e-3;
  const double t_end = periods * P;
  const double t0 = omp_get_wtime();
  while (t < t_end - 1e-12) {
    dt = std::min({2e-3, 0.999 * flow.cfl_dt(0.4), flow.body_dt(state(t), 0.5), t_end - t});
    const FreeSurfaceStats st = flow.step(dt, state(t + dt));
    t += dt;
    ++res.steps;
    const double V = water_volume(g, comm, flow.vof());
    res.max_dV = std::max(res.max_dV, std::abs(V - V0) / V0);
    res.min_Fs = std::min(res.min_Fs, st.min_Fs);
    res.max_excess = std::max(res.max_excess, st.max_excess);
    res.finite = res.finite && std::isfinite(st.wrench.raw.force.z()) && std::isfinite(flow.max_wet_velocity());
    if (!res.finite) break;
    Fraw.push_back(st.wrench.raw.force.z());
    Ffilt.push_back(st.wrench.filtered.force.z());
    for (std::size_t q = 0; q < res.phases.size(); ++q) res.phases[q] += st.phase_seconds[q];
  }
  res.seconds = omp_get_wtime() - t0;
  res.spike_raw = spike_index(Fraw);
  res.spike_filtered = spike_index(Ffilt);
  return res;
}

void report(const char* what, const ViolentResult& r) {
  std::printf("%s: %d steps in %.1f s, max |dV|/V %.2e, min F_s %.2e, max F_s - F_b %.2e, spike index raw %.3f filtered %.3f\n",
              what, r.steps, r.seconds, r.max_dV, r.min_Fs, r.max_excess, r.spike_raw, r.spike_filtered);
  std::printf("  phases:");
  for (std::size_t q = 0; q < r.phases.size(); ++q)
    std::printf(" %s %.2f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)), r.phases[q]);
  std::printf("\n");
}

TEST(MovingBodyFlow, ViolentHeaveKeepsVolumeCoarse2D) {
  const ViolentResult r = violent_heave(1, 60, 24, 1.0, true);
  report("violent heave 2D 60x24, 1 period", r);
  EXPECT_TRUE(r.finite);
  EXPECT_LE(r.max_dV, 1e-10);
  EXPECT_GE(r.min_Fs, -1e-12);
  EXPECT_LE(r.max_excess, 1e-12);
}

TEST(MovingBodyFlow, ViolentHeaveKeepsVolume2DHeavy) {
  const ViolentResult r = violent_heave(1, 100, 40, 3.0, true);
  report("violent heave 2D 100x40, 3 periods", r);
  EXPECT_TRUE(r.finite);
  EXPECT_LE(r.max_dV, 1e-10);
  EXPECT_GE(r.min_Fs, -1e-12);
  EXPECT_LE(r.max_excess, 1e-12);
}

TEST(MovingBodyFlow, ViolentHeaveKeepsVolume3DHeavy) {
  const ViolentResult r = violent_heave(16, 40, 16, 3.0, true);
  report("violent heave 3D 16x40x16, 3 periods", r);
  EXPECT_TRUE(r.finite);
  // the box's faces cross grid planes exactly (measured 0.003 raw; 0.78 when the wrench missed
  // the hull on grid faces and the covered cells' volume went to the cells beside the hull)
  EXPECT_LE(r.spike_raw, 0.05);
  EXPECT_LE(r.max_dV, 1e-10);
  EXPECT_GE(r.min_Fs, -1e-12);
  EXPECT_LE(r.max_excess, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The coupled step's wrenches after the first integrate the wet polygons it clipped
// (FreeSurfaceOptions::reuse_wrench_polygons): the 2a box heeled 0.2 rad at its draft, moved
// through five coupled steps (place, classify, predict, solve, three offset evaluations, the
// added-mass columns, finish, advect), gives the same wrenches bitwise as the flow that clips
// every wet cell for every wrench: the polygons are those of the step's own placement (its first
// wrench clips them anew). The offsets change the wrench (the test is not of an unchanged
// pressure); integrating the kept polygons with the wrong interface flag makes it fail.
TEST(MovingBodyFlow, CoupledWrenchPolygonReuseIsExact) {
  const double rho = 999.63, L = 1.76, B = 0.47, H = 0.228, m = 47.8, KG = 0.162;
  const double T = m / (rho * L * B);
  const Grid g(Axis::uniform(1, -0.05, 0.05), Axis::uniform(60, -0.75, 0.75), Axis::uniform(24, -0.25, 0.2));
  Comm comm(g);
  FluidProps fluid;
  fluid.rho = rho;
  fluid.g = Vec3(0.0, 0.0, -9.81);
  const geo::BoxHull hull = box_2a(L, B, H, KG);
  RigidState s0;
  s0.x = Vec3(0.0, 0.0, -T + KG);
  s0.q = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  std::vector<std::array<double, 6>> w[2];
  std::vector<Mat6> K[2];
  for (int reuse = 0; reuse < 2; ++reuse) {
    FreeSurfaceOptions opt;
    opt.reuse_wrench_polygons = reuse == 1;
    opt.vof.full_tol = 1e-6;
    FreeSurfaceFlow flow(g, comm, {}, MovingBody{hull.body_pieces(), hull.body_piece_vertices()}, s0, FlowBoundary::walls(g),
                         fluid, opt);
    fill_water_level(g, flow.apertures(), 0.0, flow.solid_pieces(), flow.vof());
    flow.initialise();
    const double dt = 2e-3;
    RigidState s = s0;
    for (int step = 0; step < 5; ++step) {
      RigidState placed = s;
      placed.v = Vec3(0.0, 0.2, -0.05);
      placed.omega = Vec3(0.5, 0.0, 0.0);
      placed.x += dt * placed.v;
      placed.q = (Quat(Eigen::AngleAxisd(dt * 0.5, Vec3::UnitX())) * s.q).normalized();
      flow.begin_step(dt);
      flow.place_body(placed);
      flow.classify();
      flow.predict(dt);
      flow.solve_pressure(dt);
      for (int e = 1; e <= 3; ++e) {
        RigidState off = placed;
        off.x += Vec3(0.0, 1e-4 * e, -2e-4 * e);
        off.q = (Quat(Eigen::AngleAxisd(1e-3 * e, Vec3::UnitX())) * placed.q).normalized();
        const HullWrench hw = flow.pressure_wrench(off);
        w[reuse].push_back({hw.raw.force.x(), hw.raw.force.y(), hw.raw.force.z(), hw.raw.torque.x(), hw.raw.torque.y(),
                            hw.raw.torque.z()});
      }
      K[reuse].push_back(flow.wrench_sensitivity());
      flow.finish_projection(dt, placed);
      flow.advect_surface(dt);
      s = placed;
    }
  }
  ASSERT_EQ(w[0].size(), 15u);
  ASSERT_EQ(w[1].size(), w[0].size());
  for (std::size_t n = 0; n < w[0].size(); ++n)
    for (int c = 0; c < 6; ++c) EXPECT_EQ(w[0][n][c], w[1][n][c]) << "evaluation " << n << " component " << c;
  for (std::size_t n = 0; n < K[0].size(); ++n) EXPECT_TRUE(K[0][n] == K[1][n]) << "step " << n;
  // the offsets act: the heave force of the three evaluations of a step differ
  EXPECT_GT(std::abs(w[1][2][2] - w[1][0][2]), 1e-6 * std::abs(w[1][0][2]));
  EXPECT_GT(std::abs(w[1][0][2]), 10.0);  // the 0.1 m slice carries about 27 N of buoyancy
}

}  // namespace

}  // namespace sl
