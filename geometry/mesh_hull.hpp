// A hull from a closed triangle mesh (an STL export): read (ASCII or binary STL), checked (closed,
// consistently oriented outward, not self-intersecting; what is wrong is named with the triangle
// indices), and cut exactly into convex pieces by a solid binary space partition of the mesh's own
// planes (Thibault & Naylor 1987, "Set operations on polyhedra using binary space partitioning
// trees"): every inside leaf of the tree is the intersection of the half-spaces on its path, so the
// pieces tile the polyhedron with disjoint interiors, exact for it — non-convex hulls included —
// and geo::Hull's apertures, cuts and overlaps are exact and continuous as it moves.
#pragma once
#include "geometry/hull.hpp"

#include <array>
#include <string>
#include <vector>

namespace sl::geo {

struct TriMesh {
  std::vector<Vec3> v;                  // vertices
  std::vector<std::array<int, 3>> t;    // triangles, counter-clockwise seen from outside
  std::vector<int> stl_index;           // t[k] is triangle stl_index[k] of the file (0-based)
  double volume() const;                // divergence theorem (positive for outward normals)
  Aabb bounds() const;
};

// Read an STL file (binary, or ASCII "solid … facet … endsolid"), coordinates times `scale`
// (e.g. 0.001 for millimetres); vertices with identical coordinates are one vertex. Throws
// std::runtime_error naming the file and what is wrong with it.
TriMesh read_stl(const std::string& path, double scale = 1.0);
// Write the mesh as a binary STL (tests, conversions).
void write_stl(const std::string& path, const TriMesh& m);

// The problems that make a mesh no closed solid, each with the (file) indices of the triangles
// concerned (at most 10 listed): degenerate triangles; open edges (one triangle); edges of more
// than two triangles; neighbours of opposite orientation; inward normals (negative volume);
// triangles that cross each other. Empty: the mesh bounds a solid.
struct MeshProblem {
  std::string what;
  std::vector<int> triangles;
  std::string format() const;  // "open edges (3 edges): triangles 4, 7, 9"
};
std::vector<MeshProblem> check_mesh(const TriMesh& m);

// The exact convex decomposition (hull coordinates). At most `max_planes` planes per piece: a leaf
// of more faces is split by axis planes through its centre (the pieces stay exact).
std::vector<ConvexPiece> mesh_pieces(const TriMesh& m, int max_planes = 24);

class MeshHull : public Hull {
 public:
  // The mesh in hull coordinates (x forward, y across, z up, keel at z = 0 if placed so), G at
  // g_hull. Throws std::invalid_argument with check_mesh's problems if the mesh is no solid.
  MeshHull(std::string name, TriMesh mesh, const Vec3& g_hull);
  std::unique_ptr<Hull> clone() const override { return std::make_unique<MeshHull>(*this); }
  std::string name() const override { return name_; }
  const std::vector<ConvexPiece>& body_pieces() const override { return body_; }
  const TriMesh& mesh() const { return mesh_; }  // hull coordinates
  std::vector<Vec3> keel_points() const override;
  // The points of the mesh's section through G (x_body = 0) nearest the lower outboard corners of
  // its bounding rectangle (∓y at the keel): the chines of a box, the bilge of a round form.
  Vec3 left_chine() const override { return chine(-1.0); }
  Vec3 right_chine() const override { return chine(1.0); }

 private:
  Vec3 chine(double side) const;
  std::string name_;
  TriMesh mesh_;
  Vec3 g_;
  std::vector<ConvexPiece> body_;
};

}  // namespace sl::geo
