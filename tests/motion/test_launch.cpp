// A full launch of Van Hooren's case 2a (thesis Appendix A) with the hydrostatic wrench provider:
// phases 1 → 2 → 3, transition times, events; the time series is written as CSV.
#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/launch.hpp"
#include "motion/launch_report.hpp"
#include "motion/case_setup.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

namespace {
LaunchParams case2a(const geo::Canal&) {
  LaunchParams p = make_launch_params(geo::BoxHullParams{}, geo::CanalParams{}, VesselMass{},
                                      SleighParams{}, 0.6);
  p.rk.tol_abs = 1e-9;
  p.rk.tol_rel = 1e-9;
  p.dt_max = 2e-3;
  return p;
}

void write_csv(const Launch& L, const std::string& path) {
  std::ofstream f(path);
  write_samples_csv(f, L.samples(), L.params().edge);
  std::ofstream e(path + ".events.csv");
  write_events_csv(e, L.events());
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
  std::printf("%s", format_summary(summarise(L, 3.0), L.events()).c_str());
  double phimax = 0.0;
  for (const auto& s : L.samples()) phimax = std::max(phimax, std::abs(s.phi_G));
  const auto& end = L.samples().back();
  std::printf("[launch 2a] %zu samples, end t=%.3f: y_G=%.4f z_G=%.4f phi_G=%.4f, max|phi|=%.4f rad\n",
              L.samples().size(), end.t, end.y_G, end.z_G, end.phi_G, phimax);
  EXPECT_TRUE(seen[1] && seen[2] && seen[3]);
  // Appendix A: Z0 = 0.194 m = KG + h_s with h_s = 0.032 m (the table's "0.32" is read as 0.032),
  // α = atan(0.021/0.3), water at h_w − h_lc = −0.006 m
  EXPECT_NEAR(L.samples()[0].z_G, -0.194, 1e-12);
  EXPECT_NEAR(p.alpha, 0.069886, 1e-6);
  EXPECT_NEAR(p.z_water, -0.006, 1e-12);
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
// Thesis 4.6 (Figure C.9): with a headwind of 26 m/s (c_D = 1) the vessel "hits the quay again
// and therefore fails". The hydrostatic model says the same (a quay_contact risk event, a failed
// verdict), and without wind it does not (the control: the contact is the wind's). The thesis'
// 16 m/s survival is beyond this model (its crude damping lets the hull swing back onto the quay
// at 1.7 s); the coupled model's validation must show it.
TEST(Launch, HeadwindCausesQuayContactEvent) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  hp.damping.diagonal() << 0, 20, 20, 2, 0, 2;  // the case schema's first default run.damping
  hp.damping_volume = 47.8 / hp.rho;
  HydrostaticWrench hydro(hull, hp);
  for (double speed : {0.0, 26.0}) {
    LaunchParams p = case2a(canal);
    p.wind.speed = speed;
    p.wind.c_D = 1.0;
    p.wind.gamma_a = -M_PI / 2;  // blowing toward −y (onto the quay)
    Launch L(p, hull, hydro, &canal);
    L.run(3.0);
    bool quay = false;
    for (const auto& e : L.events()) {
      std::printf("[launch headwind %g m/s] t=%.4f %s %s\n", speed, e.t, event_name(e.kind), e.description.c_str());
      quay |= e.kind == EventKind::quay_contact;
    }
    const LaunchSummary sum = summarise(L, 3.0);
    EXPECT_EQ(quay, speed > 20.0) << speed;
    EXPECT_EQ(sum.ok(), false) << speed;  // no wind: the far-side contact at 2.1 s
  }
}

// Thesis 5.4 C: the coupled step's position update. Free fall from rest in air (phase 3, no
// fluid): implicit Euler for the velocity is exact at the nodes for constant g, so the position
// error is that of the update alone. With v linear over the step (PositionUpdate::linear) x is
// exact (< 1e-10 m after 50 steps of 0.01 s); with the thesis' old velocity it lags by
// g t δt / 2 (asserted to 1 %). The same for a constant angular acceleration about a principal
// axis: the heel angle from the linear-ω update is exact to the Cash–Karp tolerance (1e-9 rad).
namespace {
// The 2a box released at rest 10 m up in air (phase 3, no water below): the free-motion tests.
LaunchParams released_in_air() {
  LaunchParams p;
  p.body = BodyProperties::from_gyration(47.8, 0.170, 0.44, 0.44);
  p.start_free = true;
  p.free_start.x = Vec3(0.0, 1.0, 10.0);
  p.z_water = -100.0;
  return p;
}
}  // namespace

TEST(Launch, CoupledPositionUpdateUsesNewVelocity) {
  const geo::BoxHull hull(geo::BoxHullParams{});
  for (PositionUpdate pu : {PositionUpdate::linear, PositionUpdate::old_velocity}) {
    LaunchParams p = released_in_air();
    p.position_update = pu;
    p.rk.tol_abs = p.rk.tol_rel = 1e-12;
    const double torque = 5.0, alpha = torque / p.body.inertia_body(0, 0);
    const WrenchFn fluid = [&](const RigidState&) {
      Wrench w;
      w.torque.x() = torque;
      return w;
    };
    Launch L(p, hull, fluid);
    const double dt = 0.01;
    for (int n = 0; n < 50; ++n) L.step_coupled(dt, fluid);
    const double t = L.time();
    const double z_exact = 10.0 - 0.5 * p.gravity * t * t;
    const double ang = Eigen::AngleAxisd(L.state().q).angle();
    std::printf("[5.4C %s] t=%.2f z error %.3e m (g t dt/2 = %.3e), angle error %.3e rad\n",
                pu == PositionUpdate::linear ? "linear v" : "old v   ", t, L.state().x.z() - z_exact,
                0.5 * p.gravity * t * dt, ang - 0.5 * alpha * t * t);
    if (pu == PositionUpdate::linear) {
      EXPECT_NEAR(L.state().x.z(), z_exact, 1e-10);
      EXPECT_NEAR(ang, 0.5 * alpha * t * t, 1e-9);
    } else {
      EXPECT_NEAR(L.state().x.z() - z_exact, 0.5 * p.gravity * t * dt, 0.01 * 0.5 * p.gravity * t * dt);
    }
  }
}

// LaunchParams::planar (a 2D run): a free body under a wrench with every component non-zero
// keeps x, v_x, ω_y, ω_z and the pose's pitch and yaw exactly at zero, while y, z and the roll
// respond as without the constraint (the same values to 1e-12 as the unconstrained run's when
// that run's wrench has no out-of-plane part). Without it the out-of-plane loads move the body.
TEST(Launch, PlanarFreeMotionStaysInThePlane) {
  const geo::BoxHull hull(geo::BoxHullParams{});
  auto run = [&](bool planar, bool out_of_plane) {
    LaunchParams p = released_in_air();
    p.planar = planar;
    p.position_update = PositionUpdate::new_velocity;
    const WrenchFn fluid = [&](const RigidState&) {
      Wrench w;
      w.force = Vec3(out_of_plane ? 3.0 : 0.0, 2.0, 400.0);
      w.torque = Vec3(5.0, out_of_plane ? -4.0 : 0.0, out_of_plane ? 1.5 : 0.0);
      return w;
    };
    Launch L(p, hull, fluid);
    for (int n = 0; n < 50; ++n) L.step_coupled(0.01, fluid);
    return L.state();
  };
  const RigidState pl = run(true, true), ref = run(false, false), free = run(false, true);
  std::printf("[planar] x %.3e v_x %.3e w_y %.3e w_z %.3e q_y %.3e q_z %.3e; unconstrained x %.3e w_y %.3e\n",
              pl.x.x(), pl.v.x(), pl.omega.y(), pl.omega.z(), pl.q.y(), pl.q.z(), free.x.x(), free.omega.y());
  EXPECT_EQ(pl.x.x(), 0.0);
  EXPECT_EQ(pl.v.x(), 0.0);
  EXPECT_EQ(pl.omega.y(), 0.0);
  EXPECT_EQ(pl.omega.z(), 0.0);
  EXPECT_EQ(pl.q.y(), 0.0);
  EXPECT_EQ(pl.q.z(), 0.0);
  EXPECT_NEAR(pl.x.y(), ref.x.y(), 1e-12);
  EXPECT_NEAR(pl.x.z(), ref.x.z(), 1e-12);
  EXPECT_NEAR(pl.omega.x(), ref.omega.x(), 1e-12);
  EXPECT_GT(std::abs(pl.x.y() - 1.0), 1e-3);   // the in-plane motion is there
  EXPECT_GT(std::abs(free.x.x()), 1e-3);        // and the out-of-plane loads act without the constraint
  EXPECT_GT(std::abs(free.omega.y()), 1e-3);
}

// The coupled step (velocity iteration + Cash–Karp positions) through all three phases of case 2a
// with the hydrostatic provider converges to the explicit Cash–Karp solution at first order
// (implicit Euler in the velocity, transitions at step resolution): the error in (y_G, z_G, φ_G)
// at t = 0.6 s (phase 3) halves with δt (ratio 2 ± 0.5 between δt = 1e-3 and 5e-4), and so does
// the moment contact is lost (0.3296, 0.3289, 0.3285 s against the explicit run's 0.3281 s).
TEST(Launch, CoupledStepConvergesToExplicitAtFirstOrder) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p = case2a(canal);
  p.rk.tol_abs = p.rk.tol_rel = 1e-11;
  const double T = 0.6;
  Launch ref(p, hull, hydro, &canal);
  ref.run(T);
  const LaunchSample r = ref.samples().back();
  double t_lost_ref = -1;
  for (const auto& e : ref.events())
    if (e.kind == EventKind::contact_lost) t_lost_ref = e.t;
  double prev = 0.0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    Launch L(p, hull, hydro, &canal);
    const int n = static_cast<int>(std::lround(T / dt));
    for (int i = 0; i < n; ++i) L.step_coupled(dt, hydro);
    const LaunchSample c = L.samples().back();
    const double err = std::sqrt(std::pow(c.y_G - r.y_G, 2) + std::pow(c.z_G - r.z_G, 2) +
                                 std::pow(0.2 * (c.phi_G - r.phi_G), 2));
    int itmax = 0;
    for (const auto& s : L.samples()) itmax = std::max(itmax, s.iterations);
    double t_lost = -1;
    for (const auto& e : L.events())
      if (e.kind == EventKind::contact_lost) t_lost = e.t;
    std::printf("[coupled 2a] dt=%.2e t=%.4f err=%.3e (ratio %.2f) contact lost %.4f (explicit %.4f), max iterations %d\n",
                dt, c.t, err, prev > 0 ? prev / err : 0.0, t_lost, t_lost_ref, itmax);
    // the end of the tilt (N through zero, dated within the step) converges with the path
    EXPECT_NEAR(t_lost, t_lost_ref, 2.0 * dt);
    EXPECT_NEAR(c.t, T, 1e-9);
    EXPECT_EQ(c.phase, LaunchPhase::free);
    if (prev > 0) {
      EXPECT_GT(prev / err, 1.5);
      EXPECT_LT(prev / err, 2.5);
    }
    prev = err;
  }
}

// Capsize event: a narrow box (b = 0.2 m) with KG = 0.162 m has GM = T/2 + b²/(12T) − KG =
// −0.070 m < 0; released from 0.05 rad heel at its draft it capsizes (|φ_G| > π/2).
TEST(Launch, UnstableBoxCapsizes) {
  geo::BoxHullParams bp;
  bp.b_v = 0.2;
  const geo::BoxHull hull(bp);
  HydrostaticParams hp;
  hp.z_water = 0.0;
  hp.damping.diagonal() << 10, 10, 10, 1, 1, 1;
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p;
  p.body = BodyProperties::from_gyration(47.8, 0.08, 0.44, 0.44);
  p.start_free = true;
  const double T = 47.8 / (999.63 * 1.76 * 0.2);
  p.free_start.x = Vec3(0.0, 0.5, bp.KG - T);
  p.free_start.q = Quat(Eigen::AngleAxisd(-0.05, Vec3::UnitX()));
  p.z_water = 0.0;
  Launch L(p, hull, hydro);
  L.run(20.0);
  bool capsized = false;
  for (const auto& e : L.events()) capsized |= e.kind == EventKind::capsize;
  std::printf("[capsize] GM=%.4f m, capsized=%d at t=%.3f s\n", 0.5 * T + 0.04 / (12 * T) - bp.KG,
              capsized, L.time());
  EXPECT_TRUE(capsized);
  EXPECT_TRUE(L.finished());
}

// Keel on the canal bottom: the case 2a launch into a canal only 0.09 m deep (quay 0.10 m above the
// bottom) must report bottom_contact (the heeled box reaches down ≈ 0.13 m) and stop.
TEST(Launch, ShallowCanalKeelOnBottom) {
  geo::CanalParams cp;
  cp.h_lc = 0.10;
  cp.h_w = 0.09;
  const geo::Canal canal(cp);
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p = make_launch_params(geo::BoxHullParams{}, cp, VesselMass{}, SleighParams{}, 0.6);
  Launch L(p, hull, hydro, &canal);
  L.run(3.0);
  bool bottom = false;
  for (const auto& e : L.events()) {
    if (e.kind == EventKind::bottom_contact) {
      bottom = true;
      std::printf("[shallow] t=%.4f %s\n", e.t, e.description.c_str());
    }
    EXPECT_NE(e.kind, EventKind::quay_contact);
  }
  EXPECT_TRUE(bottom);
  EXPECT_TRUE(L.finished());
}

// Wind on the slipway (thesis 5.4 A, `wind.on_quay`): in phase 1 the normal force includes the
// wind's loads, N = P cos α + B_z cos α − B_y sin α (thesis frame), to round-off; without the
// option the wind is ignored until phase 3 (thesis).
TEST(Launch, WindOnTheSlipwayChangesNormalForce) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  for (bool on_quay : {true, false}) {
    LaunchParams p = case2a(canal);
    p.y0 = -0.5;
    p.wind.speed = 26.0;
    p.wind.gamma_a = 1.0;
    p.wind.gamma_b = -0.4;
    p.wind.on_quay = on_quay;
    Launch L(p, hull, [](const RigidState&) { return Wrench{}; }, &canal);
    L.run(0.1);
    const LaunchSample& s = L.samples().back();
    ASSERT_EQ(s.phase, LaunchPhase::slide);
    const PlanarLoads B = to_thesis(s.wind);
    const double P = p.body.mass * p.gravity;
    const double N = P * std::cos(p.alpha) + B.R_z * std::cos(p.alpha) - B.R_y * std::sin(p.alpha);
    std::printf("[wind on slipway %d] B_y=%.3f B_z=%.3f N=%.4f (formula %.4f, P cos a %.4f)\n", on_quay,
                B.R_y, B.R_z, s.N, N, P * std::cos(p.alpha));
    EXPECT_NEAR(s.N, N, 1e-10 * P);
    if (on_quay) EXPECT_GT(std::abs(B.R_z), 1.0);
    else EXPECT_EQ(s.wind.force.norm(), 0.0);
  }
}

// A tolerance the integrator cannot meet (below round-off) ends the run with a failure that says
// why, after one step, instead of creeping on at δt = 1e-12 s (a run with numerics.rk_tol =
// 5e-324 used to hang, its samples filling the memory).
TEST(Launch, UnreachableToleranceFailsAtOnce) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  HydrostaticWrench hydro(hull, hp);
  LaunchParams p = case2a(canal);
  p.rk.tol_abs = p.rk.tol_rel = 5e-324;
  Launch L(p, hull, hydro, &canal);
  L.run(0.05);
  std::printf("[launch tolerance] %s after %zu samples\n", L.failure().c_str(), L.samples().size());
  EXPECT_TRUE(L.finished());
  EXPECT_NE(L.failure().find("Cash-Karp step"), std::string::npos) << L.failure();
  EXPECT_LE(L.samples().size(), 2u);
  EXPECT_FALSE(summarise(L, 0.05).ok());
}

// The unilateral contact of the sleigh with the quay edge (LaunchParams::regain_contact). Case 2a
// with the hydrostatic wrench, coupled steps of 1 ms; an upward force of 3 m g for two steps at
// t = 0.1 s (a one-step spike of the hydrodynamic lift, as the coupled model's waterline cells
// give) takes N (2.43) through zero and ends the tilt. After the spike gravity carries the sleigh
// back into the edge: with regain_contact it is put back on the edge (2.38 to round-off) and
// tilts on until the real end of the tilt; without it the free body sinks through the edge, the
// edge rising above the sleigh bottom by millimetres while the sleigh's end is still on the quay.
TEST(Launch, SleighRegainsTheEdgeAfterASpuriousLoss) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  HydrostaticWrench hydro(hull, hp);
  const double dt = 1e-3, T = 0.6;
  const int n = static_cast<int>(std::lround(T / dt)), spike0 = 100;
  double lost_ref = -1.0;
  {
    Launch ref(case2a(canal), hull, hydro, &canal);
    for (int i = 0; i < n; ++i) ref.step_coupled(dt, hydro);
    for (const auto& e : ref.events())
      if (e.kind == EventKind::contact_lost) lost_ref = e.t;
  }
  ASSERT_GT(lost_ref, 0.2);
  for (const bool regain : {true, false}) {
    LaunchParams p = case2a(canal);
    p.regain_contact = regain;
    int step = 0;
    const double lift = 3.0 * p.body.mass * p.gravity;
    const WrenchFn spiky = [&](const RigidState& s) {
      Wrench w = hydro(s);
      if (step >= spike0 && step < spike0 + 2) w.force.z() += lift;
      return w;
    };
    Launch L(p, hull, spiky, &canal);
    const TiltGeometry tg = L.tilt_geometry();
    const double l_back = L.sleigh_back_length();
    double worst = 0.0;  // largest edge height above the sleigh bottom while the sleigh's end is on the quay
    for (step = 0; step < n; ++step) {
      L.step_coupled(dt, spiky);
      const PlanarState ps = to_thesis(L.state(), p.edge);
      if (L.time() > 0.1 && tilt_chi(tg, ps) - l_back < 0.0) worst = std::max(worst, tilt_constraint(tg, ps));
    }
    double first_lost = -1.0, last_lost = -1.0, regained = -1.0;
    for (const auto& e : L.events()) {
      if (e.kind == EventKind::contact_lost) {
        if (first_lost < 0.0) first_lost = e.t;
        last_lost = e.t;
      }
      if (e.kind == EventKind::contact_regained && regained < 0.0) regained = e.t;
    }
    std::printf("[regain %d] contact lost first %.4f last %.4f (no spike %.4f), regained %.4f, edge above sleigh "
                "bottom at most %.3g m\n", regain, first_lost, last_lost, lost_ref, regained, worst);
    EXPECT_NEAR(first_lost, 0.1, 3.0 * dt);  // the spike ends the tilt
    if (regain) {
      EXPECT_GT(regained, first_lost);
      EXPECT_LT(regained, first_lost + 0.05);
      EXPECT_LT(worst, 1e-4);                      // never more than a step's sinking into the edge
      EXPECT_NEAR(last_lost, lost_ref, 0.02);      // the tilt then ends where it ends without the spike
    } else {
      EXPECT_EQ(regained, -1.0);
      EXPECT_GT(worst, 1e-3);  // the thesis' phases: the free body sinks through the edge
    }
  }
}

// A run that releases its samples once written (the app's models) keeps one and summarises all:
// case 2a hydrostatic in slices of 0.1 s to 3 s, with and without release_samples after each,
// and a third launch taken through a checkpoint at 1.5 s. Asserted: the same steps, the last
// sample, and extrema bitwise those of a scan of the kept samples.
TEST(Launch, ReleasedSamplesSummariseAsKeptOnes) {
  const geo::Canal canal(geo::CanalParams{});
  const geo::BoxHull hull(geo::BoxHullParams{});
  HydrostaticParams hp;
  hp.z_water = canal.water_level();
  hp.damping.diagonal() << 0, 20, 20, 0, 0, 2;
  HydrostaticWrench hydro(hull, hp);
  const LaunchParams p = case2a(canal);
  Launch kept(p, hull, hydro, &canal), released(p, hull, hydro, &canal), restarted(p, hull, hydro, &canal);
  for (int n = 1; n <= 30; ++n) {
    const double t = 0.1 * n;
    kept.run(t);
    released.run(t);
    released.release_samples();
    if (n == 15) {
      Archive a;
      released.save(a, "l.");
      restarted.load(a, "l.");
    }
    if (n > 15) {
      restarted.run(t);
      restarted.release_samples();
    }
  }
  ASSERT_GT(kept.samples().size(), 1000u);
  // the scan the summary made before the extrema were kept
  SampleExtremes scan;
  for (const LaunchSample& x : kept.samples()) {
    if (x.phi_G > scan.max_heel) scan.max_heel = x.phi_G, scan.t_max_heel = x.t, scan.phase_max_heel = static_cast<int>(x.phase);
    if (x.phi_G < scan.min_heel) scan.min_heel = x.phi_G, scan.t_min_heel = x.t, scan.phase_min_heel = static_cast<int>(x.phase);
    scan.max_y_G = std::max(scan.max_y_G, x.y_G);
    if (x.phase != LaunchPhase::free) continue;
    scan.min_left_chine_y = std::min(scan.min_left_chine_y, to_thesis(x.left_chine, p.edge)[0]);
    if (x.keel_clearance < scan.min_keel_clearance) scan.min_keel_clearance = x.keel_clearance, scan.t_min_keel_clearance = x.t;
    if (x.chine_clearance < scan.min_chine_clearance) scan.min_chine_clearance = x.chine_clearance, scan.t_min_chine_clearance = x.t;
  }
  EXPECT_LT(scan.min_keel_clearance, 1e299);  // phase 3 reached
  for (const Launch* L : {&released, &restarted}) {
    EXPECT_EQ(L->samples().size(), 1u);
    EXPECT_EQ(L->sample_count(), kept.samples().size());
    EXPECT_EQ(L->first_sample(), kept.samples().size() - 1);
    EXPECT_EQ(L->samples().back().t, kept.samples().back().t);
    EXPECT_EQ(L->samples().back().phi_G, kept.samples().back().phi_G);
    EXPECT_EQ(L->events().size(), kept.events().size());
    const SampleExtremes& x = L->extremes();
    using X = SampleExtremes;
    for (double X::*m : {&X::max_heel, &X::t_max_heel, &X::min_heel, &X::t_min_heel, &X::max_y_G, &X::min_left_chine_y,
                         &X::min_keel_clearance, &X::t_min_keel_clearance, &X::min_chine_clearance,
                         &X::t_min_chine_clearance})
      EXPECT_EQ(x.*m, scan.*m);
    EXPECT_EQ(x.phase_max_heel, scan.phase_max_heel);
    EXPECT_EQ(x.phase_min_heel, scan.phase_min_heel);
  }
  EXPECT_EQ(format_summary(summarise(released, 3.0), released.events()), format_summary(summarise(kept, 3.0), kept.events()));
}
