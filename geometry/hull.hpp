// Hull interface: a rigid body's solid as convex pieces in its body frame (origin at the CoG G),
// placed at a pose (x_G, q) for the apertures (thesis 3.2.1), hydrostatics and wind areas
// (2.53–2.62), and body points for the launch events (keel on the bottom, chine on the quay).
#pragma once
#include "geometry/convex.hpp"
#include "geometry/solid.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sl::geo {

// A convex piece given in body coordinates, moved to the internal frame: x = x_cog + q·x_body.
// `body_vertices` (the piece's corners in body coordinates) give the exact world bounds.
ConvexPiece transform_piece(const ConvexPiece& body, const std::vector<Vec3>& body_vertices, const Vec3& x_cog,
                            const Quat& q);

// Part of a posed hull below (or above) the flat level z = z_w: volume, centroid and, for the
// dry part, the shadow area seen along a direction (wind, eqs. 2.53–2.62).
struct HullCut {
  double volume = 0.0;        // m³
  Vec3 centroid = Vec3::Zero();  // centre of that volume (internal frame); zero if volume == 0
  double waterplane_area = 0.0;  // area of the cut plane inside the hull, m²
};

// The points of pts within tol of their lowest z, each once (points closer than tol count as
// one): the keel of a hull form, for keel_points().
std::vector<Vec3> lowest_points(const std::vector<Vec3>& pts, double tol);

class Hull : public Solid {
 public:
  // A copy (the same pieces, pose and all): a hull is built once and copied where it is needed.
  virtual std::unique_ptr<Hull> clone() const = 0;
  // Convex pieces in body coordinates (disjoint interiors), and the corners of each.
  virtual const std::vector<ConvexPiece>& body_pieces() const = 0;
  const std::vector<std::vector<Vec3>>& body_piece_vertices() const { return vertices_; }
  // All corners of all pieces, body frame (contact and event checks).
  std::vector<Vec3> body_vertices() const;
  // Lowest points of the hull in the body frame (keel): for events "keel on the canal bottom".
  virtual std::vector<Vec3> keel_points() const = 0;
  // Quay-side (−y, "left") and water-side (+y, "right") chines in the CoG's section x_body = 0.
  virtual Vec3 left_chine() const = 0;
  virtual Vec3 right_chine() const = 0;
  double volume() const;  // displaced volume when fully submerged, m³
  Aabb body_bounds() const;

  // Piece i as a polyhedron at the pose (rotation R = q's matrix): its body-frame polyhedron
  // (clip(body_pieces()[i]), kept from construction) moved rigidly, faces tagged as there.
  Polyhedron piece_polyhedron_at(std::size_t i, const Vec3& x_cog, const Mat3& R) const;
  // Pieces at the pose (x_G, q): appended to out.
  void pieces_at(const Vec3& x_cog, const Quat& q, std::vector<ConvexPiece>& out) const;
  // Solid interface: the pieces at the pose set by set_pose (identity at the origin by default).
  void set_pose(const Vec3& x_cog, const Quat& q) { x_ = x_cog; q_ = q; }
  void pieces(std::vector<ConvexPiece>& out) const override { pieces_at(x_, q_, out); }

  // Submerged part {z <= z_w} (below = true) or dry part {z >= z_w} at the pose. Pieces wholly
  // on one side of the level are counted whole or not at all; only those it cuts are clipped.
  HullCut cut_at(const Vec3& x_cog, const Quat& q, double z_w, bool below = true) const;
  // Shadow area of the dry part {z >= z_w} on the plane normal to dir (exact when every line
  // along dir meets the hull's surface at most twice: a convex hull, a ship's sections).
  double dry_projected_area(const Vec3& x_cog, const Quat& q, double z_w, const Vec3& dir) const;

 protected:
  // Derived classes call this after filling their body pieces.
  void finish_pieces();

 private:
  // The pieces' corners at the pose, and the z-range they span.
  std::vector<std::vector<Vec3>> vertices_;
  std::vector<double> piece_volume_;  // body frame, each piece's volume and centre
  std::vector<Vec3> piece_centroid_;
  std::vector<Polyhedron> piece_poly_;
  Vec3 x_ = Vec3::Zero();
  Quat q_ = Quat::Identity();
};

}  // namespace sl::geo
