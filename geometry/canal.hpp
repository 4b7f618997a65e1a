// The canal of Van Hooren's experiments (thesis Appendix A, Figure A.2, Table A.2) as a solid
// made of disjoint convex x-invariant columns under a piecewise-linear cross-section profile:
// the left (launching) quay with its slipway slope and underwater talus, the bottom, the right
// quay with its underwater talus, its edge talus and its slope.
//
// Internal frame (used everywhere in sidelaunch): x along the quay edge, y across the canal
// toward the water with y = 0 at the left quay's edge, z up with z = 0 at the top of the left
// quay's edge. Hence the canal bottom is at z = −h_lc, the still water at z = h_w − h_lc, the
// right quay's wall at y = b_c with its top at z = h_rc − h_lc.
//
// Cross-section profile (top of the solid), left to right, as read from Figure A.2 (the figure
// itself is not in the text; this is the interpretation used, see Canal::profile_from):
//   (y_lo, h_lk) → (−b_lk, h_lk)                 flat quay behind the slipway
//   → (0, 0)                                     left slope (slipway), tan α = h_lk / b_lk
//   → (0, −h_lc + h_lwt)                         left quay wall (vertical)
//   → (b_lwt, −h_lc)                             left underwater talus
//   → (b_c − b_rwt, −h_lc)                       canal bottom
//   → (b_c, −h_lc + h_rwt)                       right underwater talus
//   → (b_c, z_r − h_rkt)                         right quay wall, z_r = h_rc − h_lc
//   → (b_c + b_rkt, z_r)                         talus of the right slope (chamfered edge)
//   → (b_c + b_rkt + b_rk, z_r + h_rk)           right slope, rising away from the canal
//   → (y_hi, z_r + h_rk)                         flat quay behind it
// Zero-size segments are dropped; each remaining non-vertical segment gives one convex column
// {y_a <= y <= y_b, z_floor <= z <= line}, bounded in x by [x_lo, x_hi].
#pragma once
#include "geometry/solid.hpp"

#include <string>
#include <vector>

namespace sl::geo {

struct CanalParams {
  double b_c = 1.5;    // m, width between the quay edges
  double h_lc = 0.246;  // m, height of the left quay above the bottom
  double h_rc = 0.246;  // m, height of the right quay above the bottom
  double b_lwt = 0.0, h_lwt = 0.0;  // m, left underwater talus: width along the bottom, height on the wall
  double b_rwt = 0.0, h_rwt = 0.0;  // m, right underwater talus
  double h_w = 0.24;   // m, still-water depth above the bottom
  double b_lk = 0.3, h_lk = 0.021;  // m, left slope (slipway): width, rise away from the edge
  double b_rk = 0.0, h_rk = 0.0;    // m, right slope
  double b_rkt = 0.0, h_rkt = 0.0;  // m, talus of the right slope (at the right quay's edge)
  // Extent of the solid (only to bound the pieces; choose it to enclose the grid with ghosts).
  double x_lo = -4.25, x_hi = 4.25;  // m
  double y_lo = -10.0, y_hi = 11.5;  // m
  double z_floor = -10.0;            // m, lower face of the solid
};

struct ProfilePoint {
  double y, z;
};

class Canal : public Solid {
 public:
  explicit Canal(const CanalParams& p);
  // A canal with any cross-section profile (y non-decreasing; vertical steps allowed).
  Canal(std::vector<ProfilePoint> profile, double x_lo, double x_hi, double z_floor, double water_level);
  static std::vector<ProfilePoint> profile_from(const CanalParams& p);

  void pieces(std::vector<ConvexPiece>& out) const override;
  std::string name() const override { return "canal"; }
  const std::vector<ConvexPiece>& convex_pieces() const { return pieces_; }
  const std::vector<ProfilePoint>& profile() const { return profile_; }

  // z of the solid's top at y (the highest point at a vertical wall).
  double bottom_z(double y) const;
  // The launching quay's edge (y = 0, z = 0) at the given x.
  Vec3 quay_edge(double x = 0.0) const { return Vec3(x, 0.0, 0.0); }
  double water_level() const { return water_level_; }  // z of still water
  // Signed distance in the cross-section from p to the profile (> 0 in the open, < 0 inside the
  // solid, m); `normal` (if given) gets the unit direction from the closest profile point to p
  // (pointing out of the solid).
  double signed_distance(const Vec3& p, Vec3* normal = nullptr) const;
  // Open cross-section area between the profile and the level z = z_top over [y_a, y_b] (m²).
  double open_area(double y_a, double y_b, double z_top) const;

 private:
  void build();
  std::vector<ProfilePoint> profile_;
  double x_lo_, x_hi_, z_floor_, water_level_;
  std::vector<ConvexPiece> pieces_;
};

}  // namespace sl::geo
