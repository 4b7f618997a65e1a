// Wind (thesis (2.53)–(2.62)): for a heeled case-2a box whose waterline crosses both sides, the
// generalised dry-shadow wind load equals the thesis' formulas evaluated by hand with
// A_ξ = l_v (dry side length) = l_v (z_top − z_w)/cos φ, A_ζ = l_v b_v (the dry deck) and the lever
// arms of the centres of those areas.
#include "geometry/box_hull.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/section_hull.hpp"
#include "motion/thesis_frame.hpp"
#include "motion/wind.hpp"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace sl;
using namespace sl::motion;

// Must show 6. Thesis frame (z down, φ toward the water). Hand computation:
//   v_Δ = V_B sin γa cos γb − v,  w_Δ = −V_B sin γa sin γb − w                    (2.54)–(2.55)
//   V_ξ = v_Δ cos φ + w_Δ sin φ,  V_ζ = w_Δ cos φ − v_Δ sin φ                     (2.56)–(2.57)
//   B_ξ = ½ c_D ρ_a A_ξ V_ξ|V_ξ|, B_ζ = ½ c_D ρ_a A_ζ V_ζ|V_ζ|                     (2.58)–(2.59)
//   B_y = B_ξ cos φ − B_ζ sin φ,  B_z = B_ξ sin φ + B_ζ cos φ,  M_Bx = B_ζ a_ζ + B_ξ a_ξ  (2.60)–(2.62)
// with ξ, ζ the axes of (2.56)–(2.57) (ζ = body "down"; the printed (2.60)–(2.61) take ζ upward,
// i.e. B_ζ of the opposite sign), the signed |V|V keeping the force along the relative wind, and
// a_ξ = ζ-lever of the dry side strip's centre, a_ζ = ξ-lever of the deck centre (here −JG).
// Tolerance 1e-10 relative: both are closed-form evaluations of the same areas (round-off only).
TEST(Wind, HeeledBoxMatchesThesisFormulasByHand) {
  geo::BoxHullParams bp;
  bp.JG = 0.03;
  geo::BoxHull hull(bp);
  const double l = bp.l_v, b = bp.b_v, h = bp.h_v, KG = bp.KG, JG = bp.JG;
  WindParams w;
  w.speed = 16.0;           // thesis 4.5: Beaufort 7
  w.gamma_a = 1.2;          // rad
  w.gamma_b = -0.35;        // blowing downward
  w.c_D = 1.0;
  w.rho_air = 1.225;
  const double phi = 0.1, z_w = 0.0;
  RigidState s;
  s.x = Vec3(0.0, 0.2, 0.06);  // G 6 cm above the water: both chines submerged, deck dry
  s.q = Quat(Eigen::AngleAxisd(-phi, Vec3::UnitX()));
  s.v = Vec3(0.0, 0.5, -0.1);
  const WindLoad L = wind_load(hull, s, z_w, w);

  // ---- by hand (thesis frame) ----
  const double v = s.v.y(), ww = -s.v.z();
  const double VB = w.speed, ga = w.gamma_a, gb = w.gamma_b;
  const double vD = VB * std::sin(ga) * std::cos(gb) - v;
  const double wD = -VB * std::sin(ga) * std::sin(gb) - ww;
  const double Vxi = vD * std::cos(phi) + wD * std::sin(phi);
  const double Vze = wD * std::cos(phi) - vD * std::sin(phi);
  ASSERT_GT(Vxi, 0.0);  // from the quay side: hits the quay-side wall
  ASSERT_GT(Vze, 0.0);  // from above (body frame): hits the deck
  // quay-side top corner (body y = −b/2 − JG, z = h − KG) height above the water
  const double z_top = s.x.z() + (0.5 * b + JG) * std::sin(phi) + (h - KG) * std::cos(phi);
  const double side = (z_top - z_w) / std::cos(phi);
  ASSERT_LT(side, h);  // the windward chine is under water
  const double A_xi = l * side, A_ze = l * b;
  const double a_xi = (h - KG) - 0.5 * side;  // centre of the dry strip, along body "up"
  const double a_ze = -JG;                    // deck centre relative to G along ξ
  const double k = 0.5 * w.c_D * w.rho_air;
  const double B_xi = k * A_xi * Vxi * std::abs(Vxi), B_ze = k * A_ze * Vze * std::abs(Vze);
  const double By = B_xi * std::cos(phi) - B_ze * std::sin(phi);
  const double Bz = B_xi * std::sin(phi) + B_ze * std::cos(phi);
  const double MBx = B_ze * a_ze + B_xi * a_xi;

  const PlanarLoads got = to_thesis(L.wrench);
  std::printf("[wind] A_xi=%.6f (hand %.6f) A_zeta=%.6f (hand %.6f)\n", L.area[1], A_xi, L.area[2], A_ze);
  std::printf("[wind] B_y=%.6f (hand %.6f) N  B_z=%.6f (hand %.6f) N  M_Bx=%.6f (hand %.6f) N m\n",
              got.R_y, By, got.R_z, Bz, got.M_x, MBx);
  EXPECT_NEAR(L.area[1], A_xi, 1e-10 * A_xi);
  EXPECT_NEAR(L.area[2], A_ze, 1e-10 * A_ze);
  EXPECT_NEAR(got.R_y, By, 1e-10 * std::abs(By));
  EXPECT_NEAR(got.R_z, Bz, 1e-10 * std::abs(Bz));
  EXPECT_NEAR(got.M_x, MBx, 1e-10 * std::abs(MBx));
  // the wind's x component (γ_a ≠ π/2) acts on the dry end faces: A_x = b (dry end height)
  EXPECT_GT(L.area[0], 0.0);
}

// The shadow of the dry part for an upright box at draft T in a beam wind is l (h − T); a box
// entirely under water feels no wind.
TEST(Wind, DryAreaOfUprightBox) {
  geo::BoxHull hull(geo::BoxHullParams{});
  WindParams w;
  w.speed = 10.0;
  RigidState s;
  s.x.z() = 0.162 - 0.058;  // keel 0.058 below z = 0
  const WindLoad L = wind_load(hull, s, 0.0, w);
  EXPECT_NEAR(L.area[1], 1.76 * (0.228 - 0.058), 1e-12);
  EXPECT_NEAR(L.wrench.force.y(), 0.5 * 1.225 * 1.76 * (0.228 - 0.058) * 100.0, 1e-9);
  s.x.z() = -1.0;
  EXPECT_EQ(wind_load(hull, s, 0.0, w).wrench.force.norm(), 0.0);
}

// Any hull: the sectioned box's wind load equals the box's at a heeled, yawed pose (the plane its
// two pieces share is inside the hull, not a windward face); the ship form's dry shadows are its
// dry profile l_v (h_v − z_w) across and the midship section's dry part b_v (h_v − z_w) ahead
// (every section spans keel to deck; the midbody holds the largest one), with the water above
// the bilge.
TEST(Wind, AnyHullSectionedBoxAndShip) {
  const geo::BoxHullParams bp;
  const geo::BoxHull box(bp);
  geo::Sections sec;
  sec.x = {-0.5 * bp.l_v, 0.5 * bp.l_v};
  sec.z = {{0.0, bp.h_v}, {0.0, bp.h_v}};
  sec.h = {{0.5 * bp.b_v, 0.5 * bp.b_v}, {0.5 * bp.b_v, 0.5 * bp.b_v}};
  const geo::SectionHull sbox("box", sec, Vec3(bp.IG, bp.JG, bp.KG));
  WindParams w;
  w.speed = 12.0;
  w.gamma_a = 1.2;
  w.gamma_b = 0.3;
  RigidState s;
  s.x = Vec3(0.0, 0.5, 0.1);
  s.q = Quat(Eigen::AngleAxisd(0.25, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.1, Vec3::UnitZ()));
  s.v = Vec3(0.1, 0.3, 0.0);
  const WindLoad a = wind_load(box, s, 0.0, w), b = wind_load(sbox, s, 0.0, w);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.area[i], b.area[i], 1e-14) << i;
  EXPECT_LT((a.wrench.force - b.wrench.force).norm(), 1e-12);
  EXPECT_LT((a.wrench.torque - b.wrench.torque).norm(), 1e-12);

  geo::ShipParams p;  // 2.85 x 0.472 x 0.228, T 0.15: bilge radius 0.07 m
  const geo::SectionHull ship("ship", geo::ship_sections(p), Vec3(0.0, 0.0, 0.164));
  RigidState u;
  u.x = Vec3(0.0, 0.0, 0.164 - 0.1);  // keel at z = -0.1: the water 0.1 m above the keel
  WindParams beam;
  beam.speed = 10.0;
  beam.gamma_a = 0.5 * std::acos(-1.0);  // across (+y)
  const WindLoad L = wind_load(ship, u, 0.0, beam);
  EXPECT_NEAR(L.area[1], p.L * (p.D - 0.1), 1e-12);
  WindParams head;
  head.speed = 10.0;  // gamma_a = 0: along x
  const WindLoad H = wind_load(ship, u, 0.0, head);
  EXPECT_NEAR(H.area[0], p.B * (p.D - 0.1), 1e-12);
  std::printf("ship dry shadows: across %.6f m2 (l_v (h_v - 0.1) = %.6f), ahead %.6f m2 (b_v (h_v - 0.1) = %.6f)\n", L.area[1],
              p.L * (p.D - 0.1), H.area[0], p.B * (p.D - 0.1));
}
