// Box hull (thesis Appendix A, Figure A.1) and canal (Figure A.2): placement, hydrostatic cuts,
// profile queries and the canal's volume, against hand-computed values for case 2a.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"

using namespace sl;
using namespace sl::geo;

TEST(BoxHull, FrameVolumeAndPoints) {
  BoxHullParams bp;  // case 2a: 1.76 × 0.47 × 0.228, KG = 0.162
  bp.IG = 0.1;
  bp.JG = -0.047;
  const BoxHull h(bp);
  EXPECT_NEAR(h.volume(), 1.76 * 0.47 * 0.228, 1e-15);
  EXPECT_EQ(h.body_vertices().size(), 8u);
  const Aabb b = h.body_bounds();
  // G is KG above the keel and (IG, JG) from the centre: box centre at (−IG, −JG) in the body frame.
  EXPECT_NEAR(b.lo.z(), -0.162, 1e-15);
  EXPECT_NEAR(b.hi.z(), 0.228 - 0.162, 1e-15);
  EXPECT_NEAR(0.5 * (b.lo.x() + b.hi.x()), -0.1, 1e-15);
  EXPECT_NEAR(0.5 * (b.lo.y() + b.hi.y()), 0.047, 1e-15);
  EXPECT_NEAR(h.left_chine().y(), 0.047 - 0.235, 1e-15);
  EXPECT_NEAR(h.right_chine().y(), 0.047 + 0.235, 1e-15);
  for (const auto& k : h.keel_points()) EXPECT_NEAR(k.z(), -0.162, 1e-15);
}

TEST(BoxHull, PoseAndHydrostatics) {
  const BoxHull h(BoxHullParams{});
  const double l = 1.76, b = 0.47, hv = 0.228, KG = 0.162;
  // Upright, G at z = 0.05: keel at z = 0.05 − KG; submerged below z_w = 0: draft KG − 0.05.
  const Vec3 xg(0.3, 0.8, 0.05);
  const HullCut sub = h.cut_at(xg, Quat::Identity(), 0.0);
  const double T = KG - 0.05;
  EXPECT_NEAR(sub.volume, l * b * T, 1e-14);
  EXPECT_LT((sub.centroid - Vec3(0.3, 0.8, -T / 2)).norm(), 1e-14);
  EXPECT_NEAR(sub.waterplane_area, l * b, 1e-14);
  // Dry part seen along y (beam wind): l × freeboard; along z: l × b.
  EXPECT_NEAR(h.dry_projected_area(xg, Quat::Identity(), 0.0, Vec3::UnitY()), l * (hv - T), 1e-14);
  EXPECT_NEAR(h.dry_projected_area(xg, Quat::Identity(), 0.0, Vec3::UnitZ()), l * b, 1e-14);
  // Heeled by φ about x through G: the keel corner on the quay side rotates about G.
  const double phi = 0.3;
  const Quat q(Eigen::AngleAxisd(phi, Vec3::UnitX()));
  std::vector<ConvexPiece> ps;
  h.pieces_at(xg, q, ps);
  ASSERT_EQ(ps.size(), 1u);
  const Vec3 chine_w = xg + q * h.left_chine();
  // The chine lies on two of the piece's planes (<= 1e-15 m from them) and inside the rest.
  int on = 0;
  for (const auto& p : ps[0].planes) {
    const double s = p.eval(chine_w) / p.n.norm();
    EXPECT_LE(s, 1e-15);
    if (std::abs(s) <= 1e-15) ++on;
  }
  EXPECT_EQ(on, 2);
  EXPECT_NEAR(clip(ps[0]).volume(), l * b * hv, 1e-14);
  // Tight bounds: the heeled section's z-extent is b sinφ + h cosφ.
  EXPECT_NEAR(ps[0].bounds.hi.z() - ps[0].bounds.lo.z(), b * std::sin(phi) + hv * std::cos(phi), 1e-15);
}

namespace {
CanalParams case_2a_with_taluses() {
  CanalParams c;  // Table A.2 (case 2a) plus a slanted left talus and right talus/slope
  c.b_lwt = 0.2;
  c.h_lwt = 0.1;
  c.b_rwt = 0.15;
  c.h_rwt = 0.05;
  c.b_rk = 0.4;
  c.h_rk = 0.1;
  c.b_rkt = 0.05;
  c.h_rkt = 0.02;
  c.y_lo = -1.0;
  c.y_hi = 3.0;
  c.z_floor = -0.5;
  return c;
}
}  // namespace

TEST(Canal, ProfileQueries) {
  const CanalParams p = case_2a_with_taluses();
  const Canal c(p);
  EXPECT_NEAR(c.water_level(), 0.24 - 0.246, 1e-15);
  EXPECT_NEAR(c.bottom_z(-0.15), 0.5 * 0.021, 1e-15);      // half way up the slipway
  EXPECT_NEAR(c.bottom_z(-0.5), 0.021, 1e-15);             // behind the slipway
  EXPECT_NEAR(c.bottom_z(0.1), -0.246 + 0.05, 1e-15);      // half way down the left talus
  EXPECT_NEAR(c.bottom_z(0.75), -0.246, 1e-15);            // bottom
  EXPECT_NEAR(c.bottom_z(0.0), 0.0, 1e-15);                // top of the wall at the edge
  EXPECT_NEAR(c.bottom_z(1.5 + 0.025), -0.01, 1e-15);      // half way up the right edge talus
  EXPECT_NEAR(c.bottom_z(1.5 + 0.05 + 0.2), 0.05, 1e-15);  // half way up the right slope
  // Signed distances: open point 0.1 m in front of the wall above the talus, a point above the
  // bottom, a point inside the quay 0.05 m behind the wall, a point on the slipway's normal.
  Vec3 n;
  EXPECT_NEAR(c.signed_distance(Vec3(0, 0.1, -0.05), &n), 0.1, 1e-15);
  EXPECT_LT((n - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_NEAR(c.signed_distance(Vec3(0, 0.75, -0.2)), 0.046, 1e-15);
  EXPECT_NEAR(c.signed_distance(Vec3(0, -0.05, -0.1), &n), -0.05, 1e-15);
  EXPECT_LT((n - Vec3::UnitY()).norm(), 1e-15);  // out of the solid = toward the water (+y)
  const double tana = 0.021 / 0.3, ca = 1 / std::sqrt(1 + tana * tana);
  const Vec3 foot(0, -0.15, 0.0105), nn(0, tana * ca, ca);  // slipway normal (sin α, cos α)
  EXPECT_NEAR(c.signed_distance(foot + 0.01 * nn), 0.01, 1e-15);
}

TEST(Canal, PiecesAreDisjointAndSumToTheProfileArea) {
  const CanalParams p = case_2a_with_taluses();
  const Canal c(p);
  // Solid cross-section below the profile, above z_floor, for y in [y_lo, y_hi], by hand:
  const double zf = p.z_floor, zr = p.h_rc - p.h_lc;
  const double A =
      (-p.b_lk - p.y_lo) * (p.h_lk - zf)                               // flat quay
      + p.b_lk * (0.5 * p.h_lk - zf)                                   // slipway (trapezoid)
      + p.b_lwt * (-p.h_lc - zf) + 0.5 * p.b_lwt * p.h_lwt             // left talus
      + (p.b_c - p.b_lwt - p.b_rwt) * (-p.h_lc - zf)                   // bottom
      + p.b_rwt * (-p.h_lc - zf) + 0.5 * p.b_rwt * p.h_rwt             // right talus
      + p.b_rkt * (zr - 0.5 * p.h_rkt - zf)                            // right edge talus
      + p.b_rk * (zr + 0.5 * p.h_rk - zf)                              // right slope
      + (p.y_hi - p.b_c - p.b_rkt - p.b_rk) * (zr + p.h_rk - zf);      // flat quay
  double V = 0.0;
  for (const auto& piece : c.convex_pieces()) V += clip(piece).volume();
  EXPECT_NEAR(V, A * (p.x_hi - p.x_lo), 1e-13 * V);  // round-off of the clips only
  EXPECT_EQ(c.convex_pieces().size(), 8u);          // 8 non-vertical segments
  // Pairwise: intersections have zero volume.
  const auto& ps = c.convex_pieces();
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = i + 1; j < ps.size(); ++j) {
      ConvexPiece both = ps[i];
      both.planes.insert(both.planes.end(), ps[j].planes.begin(), ps[j].planes.end());
      EXPECT_NEAR(clip(both).volume(), 0.0, 1e-15) << i << " " << j;
    }
  // open_area below the still water over the canal: water area of the cross-section.
  const double zw = c.water_level();
  const double water = (zw + p.h_lc) * p.b_c - 0.5 * p.b_lwt * p.h_lwt - 0.5 * p.b_rwt * p.h_rwt;
  EXPECT_NEAR(c.open_area(0.0, p.b_c, zw), water, 1e-15);
}

TEST(Canal, HullOverlapVolume) {
  // Box y ∈ [-0.1, 0.3], z ∈ [-0.15, 0.05], 1 m long, pushed into the case 2a quay with a left
  // talus (0.2 wide, 0.1 high). Overlap cross-section by hand: with the slipway block
  // ∫_{-0.1}^{0} (−tanα y + 0.15) dy; with the talus (top z = −0.146 − 0.5 y) ½·0.008·0.004.
  CanalParams p;
  p.b_lwt = 0.2;
  p.h_lwt = 0.1;
  const Canal c(p);
  BoxHullParams bp;
  bp.l_v = 1.0;
  bp.b_v = 0.4;
  bp.h_v = 0.2;
  bp.KG = 0.1;
  const BoxHull box(bp);
  std::vector<ConvexPiece> hp;
  box.pieces_at(Vec3(0.0, 0.1, -0.05), Quat::Identity(), hp);
  const double tana = 0.021 / 0.3;
  const double ref = 0.015 + 0.5 * tana * 0.01 + 0.5 * 0.008 * 0.004;
  EXPECT_NEAR(intersection_volume(hp, c.convex_pieces()), ref, 1e-15);
  // Moved clear of the wall (y from 0.21, above the talus toe): no overlap.
  hp.clear();
  box.pieces_at(Vec3(0.0, 0.41, -0.05), Quat::Identity(), hp);
  EXPECT_EQ(intersection_volume(hp, c.convex_pieces()), 0.0);
}
