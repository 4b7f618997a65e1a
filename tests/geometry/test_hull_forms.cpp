// Sectioned hulls (geometry/section_hull.hpp), the Wigley, barge, ship and offset forms
// (geometry/hull_forms.hpp) and hydrostatics (geometry/hydrostatics.hpp): the Wigley hull's
// closed-form ∇ = 4/9 LBT, A_wp = 2/3 LB, KB = 5/8 T; second-order convergence of the sectioned
// hull to them; the sectioned box equal to the box; the 2a box's GM = KB + BM − KG and its GZ
// curve against the wall-sided formula; the ship form's coefficients; offset tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "geometry/box_hull.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/hydrostatics.hpp"
#include "geometry/section_hull.hpp"

using namespace sl;
using namespace sl::geo;

namespace {

// A box as two sections (one quad: two triangle pieces).
Sections box_sections(double L, double B, double D) {
  Sections s;
  s.x = {-0.5 * L, 0.5 * L};
  s.z = {{0.0, D}, {0.0, D}};
  s.h = {{0.5 * B, 0.5 * B}, {0.5 * B, 0.5 * B}};
  return s;
}

// ∫∫ 2h over the triangles of the sections: the sectioned hull's exact volume.
double sections_volume(const Sections& s) {
  double v = 0.0;
  for (std::size_t i = 0; i + 1 < s.x.size(); ++i)
    for (std::size_t j = 0; j + 1 < s.z[i].size(); ++j) {
      const double ax = s.x[i], az = s.z[i][j], ah = s.h[i][j];
      const double bx = s.x[i + 1], bz = s.z[i + 1][j], bh = s.h[i + 1][j];
      const double cx = s.x[i + 1], cz = s.z[i + 1][j + 1], ch = s.h[i + 1][j + 1];
      const double dx = s.x[i], dz = s.z[i][j + 1], dh = s.h[i][j + 1];
      auto tri = [](double x0, double z0, double h0, double x1, double z1, double h1, double x2, double z2, double h2) {
        const double area = 0.5 * std::abs((x1 - x0) * (z2 - z0) - (z1 - z0) * (x2 - x0));
        return 2.0 * area * (h0 + h1 + h2) / 3.0;
      };
      v += tri(ax, az, ah, bx, bz, bh, cx, cz, ch) + tri(ax, az, ah, cx, cz, ch, dx, dz, dh);
    }
  return v;
}

}  // namespace

TEST(HullForms, WigleyAnalyticHydrostatics) {
  WigleyParams p;  // L 2, B 0.2, T 0.125
  const Upright u = upright_form([&](double x, double z) { return wigley_half_breadth(p, x, z); }, -0.5 * p.L, 0.5 * p.L, p.T);
  std::printf("Wigley form: V = %.15g (4/9 LBT = %.15g), A_wp = %.15g, KB = %.15g\n", u.volume, 4.0 / 9.0 * p.L * p.B * p.T,
              u.waterplane_area, u.B.z());
  EXPECT_NEAR(u.volume / (4.0 / 9.0 * p.L * p.B * p.T), 1.0, 1e-10);
  EXPECT_NEAR(u.waterplane_area / (2.0 / 3.0 * p.L * p.B), 1.0, 1e-10);
  EXPECT_NEAR(u.B.z() / (5.0 / 8.0 * p.T), 1.0, 1e-10);
  EXPECT_NEAR(u.B.x(), 0.0, 1e-14);
  // BM_T = I_T/∇: I_T = ∫ (2/3) h³ dx = (2/3)(B/2)³ L ∫(1 − s²)³ ds/2 over s ∈ [−1, 1] = (2/3)(B/2)³ L (16/35)
  const double IT = 2.0 / 3.0 * std::pow(0.5 * p.B, 3) * p.L * 16.0 / 35.0;
  EXPECT_NEAR(u.I_T / IT, 1.0, 1e-10);
}

TEST(HullForms, WigleySectionsConvergeAtSecondOrder) {
  WigleyParams p;
  const double V = 4.0 / 9.0 * p.L * p.B * p.T, Awp = 2.0 / 3.0 * p.L * p.B;
  double prev_v = 0.0, prev_a = 0.0;
  for (int n : {6, 12, 24, 48}) {
    WigleyParams q = p;
    q.stations = 2 * n + 1;
    q.waterlines = n + 1;
    const SectionHull h("wigley", wigley_sections(q), Vec3(0.0, 0.0, 0.1));
    const Upright u = upright_at(h, h.g_hull(), p.T);
    const double ev = std::abs(u.volume - V) / V, ea = std::abs(u.waterplane_area - Awp) / Awp;
    // the pieces give the sectioned surface's volume exactly
    EXPECT_NEAR(h.volume() / sections_volume(h.sections()), 1.0, 1e-13);
    std::printf("Wigley sections %3d x %3d: %4zu pieces, volume error %.3e, waterplane error %.3e", q.stations, q.waterlines,
                h.body_pieces().size(), ev, ea);
    if (prev_v > 0.0) {
      std::printf(", orders %.3f %.3f", std::log2(prev_v / ev), std::log2(prev_a / ea));
      EXPECT_NEAR(std::log2(prev_v / ev), 2.0, 0.1);
      EXPECT_NEAR(std::log2(prev_a / ea), 2.0, 0.1);
    }
    std::printf("\n");
    prev_v = ev;
    prev_a = ea;
  }
}

TEST(HullForms, SectionedBoxIsTheBox) {
  BoxHullParams bp;
  bp.IG = 0.05;
  bp.JG = -0.02;
  const BoxHull box(bp);
  const SectionHull sec("box", box_sections(bp.l_v, bp.b_v, bp.h_v), Vec3(bp.IG, bp.JG, bp.KG));
  EXPECT_EQ(sec.body_pieces().size(), 2u);
  EXPECT_NEAR(sec.volume(), box.volume(), 1e-15);
  EXPECT_LT((sec.body_bounds().lo - box.body_bounds().lo).norm(), 1e-15);
  EXPECT_LT((sec.body_bounds().hi - box.body_bounds().hi).norm(), 1e-15);
  EXPECT_LT((sec.left_chine() - box.left_chine()).norm(), 1e-15);
  EXPECT_LT((sec.right_chine() - box.right_chine()).norm(), 1e-15);
  EXPECT_EQ(sec.keel_points().size(), 4u);
  const Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.05, Vec3::UnitY()));
  const Vec3 x(0.1, 0.7, 0.02);
  const HullCut a = box.cut_at(x, q, 0.0), b = sec.cut_at(x, q, 0.0);
  EXPECT_NEAR(a.volume, b.volume, 1e-15);
  EXPECT_LT((a.centroid - b.centroid).norm(), 1e-14);
  EXPECT_NEAR(a.waterplane_area, b.waterplane_area, 1e-14);
  // the dry shadows: the diagonal plane the two pieces share is inside the hull
  for (const Vec3& d : std::vector<Vec3>{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(0.3, -1.0, 0.2)})
    EXPECT_NEAR(box.dry_projected_area(x, q, 0.0, d), sec.dry_projected_area(x, q, 0.0, d), 1e-14);
}

TEST(Hydrostatics, Box2aGMAndTheWallSidedGZ) {
  const BoxHullParams bp;  // case 2a
  const BoxHull box(bp);
  const double rho = 1000.0, m = 47.8, V = m / rho;
  const Vec3 g(0.0, 0.0, bp.KG);  // G over the box's middle, KG above the keel
  const Floating f = float_at(box, g, V);
  ASSERT_TRUE(f.converged);
  const double T = V / (bp.l_v * bp.b_v);
  EXPECT_NEAR(f.T_mid, T, 1e-12);
  EXPECT_NEAR(f.trim, 0.0, 1e-12);
  const Upright u = upright_at(box, g, f.T_mid);
  const double KB = T / 2, BM = bp.b_v * bp.b_v / (12.0 * T), GM = KB + BM - bp.KG;
  const double GM_num = u.B.z() + u.BM_T() - bp.KG;
  std::printf("2a box: T = %.6f m, KB = %.6f, BM_T = %.6f, GM = %.9f m (KB + BM - KG = %.9f)\n", f.T_mid, u.B.z(), u.BM_T(),
              GM_num, GM);
  EXPECT_NEAR(GM_num, GM, 1e-9);
  EXPECT_NEAR(GM_num, 0.185, 5e-4);  // Appendix A's box: GM = 0.185 m
  // The wall-sided formula holds until the deck edge immerses (atan(2(h_v − T)/b_v) = 36°) or the
  // bilge emerges (atan(2T/b_v) = 13.8°), whichever comes first.
  const double phi_max = std::min(std::atan(2.0 * (bp.h_v - T) / bp.b_v), std::atan(2.0 * T / bp.b_v));
  double worst = 0.0;
  for (int k = 1; k <= 20; ++k) {
    const double phi = phi_max * k / 20.0;
    const GzPoint p = gz_at(box, V, 0.0, phi);
    worst = std::max(worst, std::abs(p.GZ - gz_wall_sided(GM, BM, phi)));
  }
  std::printf("2a box: max |GZ - wall-sided| over (0, %.2f deg] = %.2e m\n", phi_max * 180 / std::numbers::pi, worst);
  EXPECT_LT(worst, 1e-9);
  // beyond the bilge emergence the wall-sided formula overestimates GZ
  const double phi = 0.4;
  EXPECT_LT(gz_at(box, V, 0.0, phi).GZ, gz_wall_sided(GM, BM, phi));
}

TEST(HullForms, ShipFormHasItsCoefficients) {
  ShipParams p;  // the Flynderborg estimate's dimensions
  p.lcb = -0.01;
  const ShipEnds e = ship_ends(p);
  const double xf = 0.5 * p.midbody * p.L;
  const Upright form = upright_form([&](double x, double z) { return ship_half_breadth(p, e, x, z); }, -0.5 * p.L, 0.5 * p.L,
                                    p.T, {-xf, xf}, {e.r_bilge}, 16);
  const double CB = form.volume / (p.L * p.B * p.T);
  std::printf("ship form: C_PE %.4f C_PR %.4f, r_bilge %.4f m; C_B %.10f (%.2f), LCB %.8f L (%.3f)\n", e.C_PE, e.C_PR, e.r_bilge,
              CB, p.C_B, form.B.x() / p.L, p.lcb);
  EXPECT_NEAR(CB, p.C_B, 1e-7);
  EXPECT_NEAR(form.B.x() / p.L, p.lcb, 1e-7);
  // midship area: the section's integral
  double Am = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) Am += 2.0 * ship_half_breadth(p, e, 0.0, (k + 0.5) * p.T / n) * p.T / n;
  EXPECT_NEAR(Am / (p.B * p.T), p.C_M, 1e-6);
  // the sectioned hull converges to the form
  double prev = 0.0;
  for (int s : {31, 61, 121}) {
    ShipParams q = p;
    q.stations = s;
    q.arc_points = (s - 1) / 6 + 1;
    const SectionHull h("ship", ship_sections(q), Vec3(0.0, 0.0, 0.1));
    const double err = std::abs(upright_at(h, h.g_hull(), p.T).volume - form.volume) / form.volume;
    std::printf("ship sections %d: %zu pieces, volume error %.3e\n", s, h.body_pieces().size(), err);
    if (prev > 0.0) {
      EXPECT_GT(prev / err, 3.0);  // ~4: second order
    }
    prev = err;
  }
}

TEST(HullForms, ShipAndBargeRefuseImpossibleForms) {
  ShipParams p;
  p.C_B = 0.99;  // C_P > 1
  EXPECT_THROW(ship_ends(p), std::invalid_argument);
  p = ShipParams{};
  p.lcb = 0.2;
  try {
    ship_ends(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LCB"), std::string::npos) << e.what();
  }
  BargeParams b;
  b.rake_height = 0.3;  // above the deck
  EXPECT_THROW(barge_sections(b), std::invalid_argument);
  Sections s = box_sections(1, 1, 1);
  s.z[1] = {0.5, 0.2};
  EXPECT_NE(check_sections(s).find("station 1"), std::string::npos);
}

TEST(HullForms, BargeWithBilgeAndRake) {
  BargeParams p;
  p.bilge_radius = 0.05;
  p.rake_length = 0.4;
  p.rake_height = 0.08;
  p.arc_points = 33;
  const SectionHull h("barge", barge_sections(p), Vec3(0.0, 0.0, 0.12));
  // volume: box minus the bilge corners, minus the rake wedges (the corner arcs sampled by 32 chords)
  const double chord_area = 0.5 * 32 * p.bilge_radius * p.bilge_radius * std::sin(0.5 * std::numbers::pi / 32);
  const double corner = p.bilge_radius * p.bilge_radius - chord_area;  // the part of r² outside the chords
  const double section = p.B * p.D - 2.0 * corner;
  const double rake = 2.0 * 0.5 * p.rake_length * p.rake_height * p.B;  // two wedges, full breadth
  EXPECT_NEAR(h.volume() / (section * p.L - rake), 1.0, 1e-12);
  EXPECT_NEAR(h.keel_points().front().z(), -0.12, 1e-15);
  // the chine: the turn of the bilge at 45 degrees
  const double r = p.bilge_radius;
  EXPECT_NEAR(h.left_chine().y(), -(0.5 * p.B - r + r * std::sqrt(0.5)), 2e-5);
  EXPECT_NEAR(h.left_chine().z() + 0.12, r - r * std::sqrt(0.5), 2e-5);
}

TEST(HullForms, OffsetTableRoundTrip) {
  // The Wigley hull's offsets on a coarse table, read back from CSV and refined by splines.
  WigleyParams p;
  const auto path = std::filesystem::temp_directory_path() / "sl_offsets_test.csv";
  OffsetTable t;
  {
    std::ofstream o(path);
    o << "# Wigley hull offsets\nx";
    for (int j = 0; j <= 5; ++j) o << ", " << p.T * j / 5;
    o << "\n";
    for (int i = 0; i <= 10; ++i) {
      const double x = -0.5 * p.L + p.L * i / 10;
      o << x;
      for (int j = 0; j <= 5; ++j) o << ", " << wigley_half_breadth(p, x, p.T * j / 5);
      o << "\n";
    }
  }
  t = read_offsets_csv(path.string());
  ASSERT_EQ(t.x.size(), 11u);
  ASSERT_EQ(t.z.size(), 6u);
  const Sections s1 = offset_sections(t, 1), s4 = offset_sections(t, 4);
  ASSERT_EQ(s4.x.size(), 41u);
  ASSERT_EQ(s4.z[0].size(), 21u);
  for (std::size_t i = 0; i < t.x.size(); ++i)
    for (std::size_t j = 0; j < t.z.size(); ++j) {
      EXPECT_NEAR(s1.h[i][j], t.y[i][j], 1e-15);
      EXPECT_NEAR(s4.h[4 * i][4 * j], t.y[i][j], 1e-15);
    }
  const double V = 4.0 / 9.0 * p.L * p.B * p.T;
  const double e1 = std::abs(SectionHull("o", s1, Vec3::Zero()).volume() - V) / V;
  const double e4 = std::abs(SectionHull("o", s4, Vec3::Zero()).volume() - V) / V;
  std::printf("offsets 11 x 6: volume error %.3e linear, %.3e with splines (x4)\n", e1, e4);
  EXPECT_LT(e4, 0.2 * e1);
  // bad files
  {
    std::ofstream o(path);
    o << "x, 0, 0.1\n0, 0.1, 0.2\n1, 0.1\n";
  }
  try {
    read_offsets_csv(path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}
