// A full launch of Van Hooren's case 2a (thesis Appendix A) with the hydrostatic wrench provider:
// phases 1 → 2 → 3, transition times, events; the time series is written as CSV.
#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/launch.hpp"
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
LaunchParams case2a(const geo::Canal& canal) {
  LaunchParams p;
  p.body = BodyProperties::from_gyration(47.8, 0.170, 0.25 * 1.76, 0.25 * 1.76);
  p.KG = 0.162;
  p.alpha = std::atan(0.021 / 0.3);
  p.V = 0.6;
  p.mu_M = 0.0;
  p.z_water = canal.water_level();
  p.rk.tol_abs = 1e-9;
  p.rk.tol_rel = 1e-9;
  p.dt_max = 2e-3;
  return p;
}

void write_csv(const Launch& L, const std::string& path) {
  std::ofstream f(path);
  f << "t,phase,y_G,z_G,phi_G,N,W,F_hydro_y,F_hydro_z,M_hydro_x,iterations\n";
  for (const auto& s : L.samples())
    f << s.t << ',' << static_cast<int>(s.phase) << ',' << s.y_G << ',' << s.z_G << ',' << s.phi_G << ','
      << s.N << ',' << s.W << ',' << s.hydro.force.y() << ',' << s.hydro.force.z() << ','
      << s.hydro.torque.x() << ',' << s.iterations << '\n';
  std::ofstream e(path + ".events");
  for (const auto& ev : L.events()) e << ev.t << ',' << event_name(ev.kind) << ',' << ev.description << '\n';
}
}  // namespace

// Must show 5: the case as in Appendix A (Y0 = 0: the CoG starts at the edge, so phase 1 ends at
// t = 0) over 3 s. Asserted: the phase sequence of the samples is 1 → 2 → 3 (non-decreasing, all
// three present), the events slide_to_tilt then contact_lost in that order, water entry during
// the tilt, the CoG ends up floating in the canal (0 < y_G < b_c), no capsize.
TEST(Launch, Case2aHydrostaticPhases123) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  hp.damping.diagonal() << 0, 20, 20, 0, 0, 2;  // N s/m, N m s: a little radiation-like damping
  HydrostaticWrench hydro(hull, hp);
  const LaunchParams p = case2a(canal);
  Launch L(p, hull, hydro, &canal);
  L.run(3.0);
  write_csv(L, std::string(SIDELAUNCH_BINARY_DIR) + "/motion_case2a_hydrostatic.csv");
  int last = 1;
  bool seen[4] = {false, false, false, false};
  for (const auto& s : L.samples()) {
    const int ph = static_cast<int>(s.phase);
    EXPECT_GE(ph, last);
    last = ph;
    seen[ph] = true;
  }
  for (const auto& e : L.events())
    std::printf("[launch 2a] t=%.6f s  %-15s %s (%.4g)\n", e.t, event_name(e.kind), e.description.c_str(), e.value);
  double phimax = 0.0;
  for (const auto& s : L.samples()) phimax = std::max(phimax, std::abs(s.phi_G));
  const auto& end = L.samples().back();
  std::printf("[launch 2a] %zu samples, end t=%.3f: y_G=%.4f z_G=%.4f phi_G=%.4f, max|phi|=%.4f rad\n",
              L.samples().size(), end.t, end.y_G, end.z_G, end.phi_G, phimax);
  EXPECT_TRUE(seen[1] && seen[2] && seen[3]);
  ASSERT_GE(L.events().size(), 2u);
  EXPECT_EQ(L.events()[0].kind, EventKind::slide_to_tilt);
  EXPECT_DOUBLE_EQ(L.events()[0].t, 0.0);
  int i_lost = -1, i_wet = -1;
  for (int i = 0; i < static_cast<int>(L.events().size()); ++i) {
    if (L.events()[i].kind == EventKind::contact_lost && i_lost < 0) i_lost = i;
    if (L.events()[i].kind == EventKind::water_entry && i_wet < 0) i_wet = i;
    EXPECT_NE(L.events()[i].kind, EventKind::capsize);
  }
  ASSERT_GE(i_lost, 1);
  ASSERT_GE(i_wet, 0);
  EXPECT_LT(L.events()[i_wet].t, L.events()[i_lost].t);  // the hull enters the water while tilting
  EXPECT_GT(L.events()[i_lost].t, 0.1);
  EXPECT_LT(L.events()[i_lost].t, 1.0);
  EXPECT_GT(end.y_G, 0.0);
  EXPECT_LT(end.y_G, 1.5);
}

// Phase 1 of nonzero length: starting 0.2 m behind the edge at the thesis' constant V, the CoG
// reaches the edge at t = 0.2 / (V cos α) (bisection to 1e-9 s; asserted to 1e-8 s).
TEST(Launch, SlideDurationAtConstantVelocity) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p = case2a(canal);
  p.y0 = -0.2;
  Launch L(p, hull, hydro, &canal);
  L.run(1.0);
  ASSERT_FALSE(L.events().empty());
  const double t_exact = 0.2 / (p.V * std::cos(p.alpha));
  std::printf("[launch slide] CoG past the edge at %.10f s (exact %.10f)\n", L.events()[0].t, t_exact);
  EXPECT_EQ(L.events()[0].kind, EventKind::slide_to_tilt);
  EXPECT_NEAR(L.events()[0].t, t_exact, 1e-8);
  // N on the slope is P cos α (no water yet)
  EXPECT_NEAR(L.samples()[1].N, p.body.mass * p.gravity * std::cos(p.alpha), 1e-9);
}

// Phase 1 from the forces (thesis 5.4 A): from rest on the slope without friction the CoG moves
// by g sin α t²/2 along the slope.
TEST(Launch, SlideFromForces) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  LaunchParams p = case2a(canal);
  p.y0 = -2.0;
  p.V = 0.0;
  p.constant_slide_velocity = false;
  Launch L(p, hull, [](const RigidState&) { return Wrench{}; }, &canal);
  L.run(0.5);
  const auto& s = L.samples().back();
  const double d = 0.5 * p.gravity * std::sin(p.alpha) * s.t * s.t;
  std::printf("[launch slide forces] y_G=%.9f expected %.9f\n", s.y_G, -2.0 + d * std::cos(p.alpha));
  EXPECT_NEAR(s.y_G, -2.0 + d * std::cos(p.alpha), 1e-9);
}

// A strong wind toward the quay (thesis 4.5: 26 m/s headwind, the launch fails) with the
// hydrostatic provider: the hull is pushed back onto the quay and the failed launch is reported.
TEST(Launch, HeadwindCausesQuayContactEvent) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  hp.damping.diagonal() << 0, 20, 20, 0, 0, 2;
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p = case2a(canal);
  p.wind.speed = 40.0;
  p.wind.gamma_a = -M_PI / 2;  // blowing toward −y (onto the quay)
  Launch L(p, hull, hydro, &canal);
  L.run(6.0);
  bool failed = false;
  for (const auto& e : L.events()) {
    std::printf("[launch headwind] t=%.4f %s %s\n", e.t, event_name(e.kind), e.description.c_str());
    failed |= e.kind == EventKind::quay_contact;
  }
  EXPECT_TRUE(failed);
}
