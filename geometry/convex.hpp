// Convex solid pieces as intersections of half-spaces, and their exact intersection with grid
// cells and cell faces (thesis 3.2.1: the volume aperture F_b and edge apertures A_x, A_y, A_z).
// Exact for planar faces; continuous (hence smooth in time) as a piece moves.
#pragma once
#include "geometry/aabb.hpp"
#include <cstdint>
#include <vector>

namespace sl::geo {

// The half-space {x : n·x <= d}; n need not be normalised.
struct Plane {
  Vec3 n;
  double d;
  double eval(const Vec3& x) const { return n.dot(x) - d; }  // <= 0 inside
};

// A bounded convex piece of solid: the intersection of its planes. `bounds` encloses it.
// A solid made of several pieces (a sectioned hull) marks the planes it shares between its own
// pieces in `interior` (bit i: planes[i]): faces on them are inside the solid, not its surface,
// so the wind's shadow and the pressure integral skip them.
struct ConvexPiece {
  std::vector<Plane> planes;
  Aabb bounds;
  std::uint64_t interior = 0;
  // Is a face with this clip tag (plane index; >= planes.size() for an extra clipping plane such
  // as the water level) part of the solid's surface? Cell faces (tag < 0) are not.
  bool surface(int tag) const { return tag >= 0 && (tag >= 64 || ((interior >> tag) & 1u) == 0); }
  bool inside(const Vec3& x) const {
    for (const auto& p : planes)
      if (p.eval(x) > 0.0) return false;
    return true;
  }
};

// Relative distance (to the cell size) within which a grid face lies on a solid's plane: such a
// face is closed (clipped_area), as an exactly coincident one is, whatever the round-off of the
// grid coordinates.
inline constexpr double kOnPlane = 1e-12;

// |cell ∩ piece|: volume of an axis-aligned box clipped by a convex piece (m³).
// Planes that do not cut the cell are skipped; one cutting plane uses a closed-form surface
// integral over the six clipped faces; more use the general polyhedron clip.
double clipped_volume(const Aabb& cell, const ConvexPiece& piece);

// Area of the axis-aligned rectangle {x_axis = coord, lo <= x <= hi in the two other axes}
// inside the piece (m²). `face` is the rectangle as a degenerate box (lo[axis] == hi[axis]).
double clipped_area(int axis, const Aabb& face, const ConvexPiece& piece);

// A convex polyhedron as a list of planar faces. Each face is a polygon whose vertices run
// counter-clockwise seen from outside (right-hand rule gives the outward normal). tags[f] names
// where face f came from: -1-a for the six faces of the initial box (a = 2*axis + (hi side ? 1:0)),
// or the tag given to clip() (by default the index of the clipping plane).
struct Polyhedron {
  std::vector<std::vector<Vec3>> faces;
  std::vector<int> tags;

  static Polyhedron box(const Aabb& b);  // the six faces of b (empty if b is empty)
  bool empty() const { return faces.empty(); }
  double volume() const;                  // divergence theorem, m³
  Vec3 centroid() const;                  // centre of volume (zero vector if empty)
  // Area of the shadow on the plane normal to dir (half the sum of |A_f · dir/|dir||).
  double projected_area(const Vec3& dir) const;
  // Σ of face area vectors with the given tag (outward normals), m²; area_vector(f) of one face.
  Vec3 area_vector(std::size_t f) const;
  Vec3 tagged_area_vector(int tag) const;
  double surface_area() const;
  Aabb bounds() const;
  // Intersect in place with the half-space p (n·x <= d); the new cap face gets `tag`.
  void clip(const Plane& p, int tag);
};

// The plane of `piece` a face of clip(piece, …) lies on: its tag if that names one of the piece's
// planes, else (a face of the bounds box, tag < 0, that a plane touches without cutting) the first
// plane on which every vertex lies, outward normal along the face's; −1 if none does (then the face
// is a cap of an extra clipping plane or of the box the clip started from).
int face_plane(const ConvexPiece& piece, int tag, const std::vector<Vec3>& face);

// The part of a convex polyhedron (given in its own frame, placed at x + R·v) inside the half-space
// p: its volume, first moment ∫x dV and the area of its cap on p, without building it — every face
// clipped on the fly and fanned into tetrahedra from a point of p, on which the cap's tetrahedra
// vanish; the cap's area vector is minus the sum of the clipped faces' (closure). A face lying on
// p with its outward normal along p.n is part of the cap (a level at one of a sectioned hull's
// waterlines). The same numbers as Polyhedron::clip then volume(), centroid(), area_on_plane, to
// round-off; no allocation.
struct HalfSpaceCut {
  double volume = 0.0;
  Vec3 moment = Vec3::Zero();
  double cap_area = 0.0;
};
HalfSpaceCut cut_by_plane(const Polyhedron& P, const Vec3& x, const Mat3& R, const Plane& p);

// The faces of a clipped piece on the plane p with their outward normal along p.n: the cap a
// clip by p made (tag `cap_tag`), or, where p only touched the piece (a water level at one of a
// sectioned hull's waterlines), the piece's own face lying on p. Σ of their areas.
double area_on_plane(const Polyhedron& P, const Plane& p, int cap_tag);

// The piece (built from its bounds box clipped by its planes) intersected with the extra
// half-spaces, e.g. {z <= h} for the submerged part of a hull below a flat water level.
// Faces from piece.planes[i] get tag i; from extra_planes[j] tag planes.size() + j.
Polyhedron clip(const ConvexPiece& piece, const std::vector<Plane>& extra_planes = {});

// The same starting from an axis-aligned box (e.g. a grid cell) instead of piece.bounds.
Polyhedron clip_box(const Aabb& box, const ConvexPiece& piece);

// |a ∩ b| (m³) of two convex pieces, and Σ over all pairs of two lists: the exact overlap, e.g.
// of a hull with the quay (> 0 means the hull has hit it; continuous in the pose).
double intersection_volume(const ConvexPiece& a, const ConvexPiece& b);
double intersection_volume(const std::vector<ConvexPiece>& a, const std::vector<ConvexPiece>& b);

// The pairwise overlaps of the pieces of `solid` with those of `other` (each `solid` piece clipped
// by the other's planes) that hold more than vol_tol (m³): volume and centroid, in the order of
// `other`'s pieces, then `solid`'s. The contact events of a launch and the start-pose check.
struct Overlap {
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
};
std::vector<Overlap> overlaps(const std::vector<ConvexPiece>& solid, const std::vector<ConvexPiece>& other,
                              double vol_tol);

}  // namespace sl::geo
