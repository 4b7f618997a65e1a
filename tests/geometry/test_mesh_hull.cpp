// Mesh hulls (geometry/mesh_hull.hpp): the BSP pieces of non-convex meshes (a torus, a hull with a
// tunnel) tile them exactly (Σ of the pieces' volumes = the mesh's own to 1e-12); a box mesh is the
// box; the Wigley hull as binary STL meshes of increasing resolution converges at second order;
// meshes that bound no solid are refused with the triangles named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/box_hull.hpp"
#include "geometry/mesh_hull.hpp"
#include "mesh_fixtures.hpp"

using namespace sl;
using namespace sl::geo;
using namespace sl::geo::fixtures;

namespace {

double pieces_volume(const std::vector<ConvexPiece>& ps) {
  double v = 0.0;
  for (const auto& p : ps) v += clip(p).volume();
  return v;
}

}  // namespace

TEST(MeshHull, NonConvexMeshesAreTiledExactly) {
  struct Case {
    const char* name;
    TriMesh m;
  };
  for (const Case& c : {Case{"torus", torus_mesh(Vec3(0.1, -0.2, 0.3), 0.3, 0.1, 24, 12)},
                        Case{"tunnel hull", tunnel_mesh(2.0, 0.4, 0.2, 0.15, 0.08, 0.02)}}) {
    ASSERT_TRUE(check_mesh(c.m).empty()) << c.name << ": " << check_mesh(c.m).front().format();
    const std::vector<ConvexPiece> ps = mesh_pieces(c.m);
    const double V = c.m.volume(), Vp = pieces_volume(ps);
    std::size_t most = 0;
    for (const auto& p : ps) most = std::max(most, p.planes.size());
    std::printf("%s: %zu triangles, %zu convex pieces (at most %zu planes), volume %.15g, pieces %.15g, rel. diff %.2e\n", c.name,
                c.m.t.size(), ps.size(), most, V, Vp, Vp / V - 1.0);
    EXPECT_NEAR(Vp / V, 1.0, 1e-12) << c.name;
    EXPECT_LE(most, 24u);
    // The faces marked surface are the mesh's surface, no more, no less: their area equals the
    // triangles' (a face half inside the hull — a concave edge's plane extended — would break it).
    double mesh_area = 0.0, surface = 0.0;
    for (const auto& t : c.m.t)
      mesh_area += 0.5 * (c.m.v[static_cast<std::size_t>(t[1])] - c.m.v[static_cast<std::size_t>(t[0])])
                             .cross(c.m.v[static_cast<std::size_t>(t[2])] - c.m.v[static_cast<std::size_t>(t[0])])
                             .norm();
    for (const auto& p : ps) {
      const Polyhedron P = clip(p);
      for (std::size_t f = 0; f < P.faces.size(); ++f) {
        const int on = face_plane(p, P.tags[f], P.faces[f]);
        if (on >= 0 && p.surface(on)) surface += P.area_vector(f).norm();
      }
    }
    std::printf("%s: surface-marked faces %.15g m2, the mesh's triangles %.15g m2, rel. diff %.2e\n", c.name, surface, mesh_area,
                surface / mesh_area - 1.0);
    EXPECT_NEAR(surface / mesh_area, 1.0, 1e-12) << c.name;
  }
  const TriMesh t = tunnel_mesh(2.0, 0.4, 0.2, 0.15, 0.08, 0.02);
  EXPECT_NEAR(t.volume(), 2.0 * (0.4 * 0.2 - 0.15 * 0.05), 1e-15);
}

TEST(MeshHull, BoxMeshIsTheBox) {
  const BoxHullParams bp;
  const BoxHull box(bp);
  const Vec3 lo(-0.5 * bp.l_v, -0.5 * bp.b_v, 0.0), hi(0.5 * bp.l_v, 0.5 * bp.b_v, bp.h_v);
  const MeshHull mh("stl", box_mesh(lo, hi), Vec3(bp.IG, bp.JG, bp.KG));
  EXPECT_NEAR(mh.volume(), box.volume(), 1e-15);
  EXPECT_LT((mh.body_bounds().lo - box.body_bounds().lo).norm(), 1e-15);
  EXPECT_LT((mh.left_chine() - box.left_chine()).norm(), 1e-15);
  EXPECT_LT((mh.right_chine() - box.right_chine()).norm(), 1e-15);
  EXPECT_EQ(mh.keel_points().size(), 4u);
  const Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.05, Vec3::UnitY()));
  const Vec3 x(0.1, 0.7, 0.02);
  const HullCut a = box.cut_at(x, q, 0.0), b = mh.cut_at(x, q, 0.0);
  EXPECT_NEAR(a.volume, b.volume, 1e-15);
  EXPECT_LT((a.centroid - b.centroid).norm(), 1e-14);
  EXPECT_NEAR(a.waterplane_area, b.waterplane_area, 1e-14);
  for (const Vec3& d : std::vector<Vec3>{Vec3::UnitX(), Vec3::UnitY(), Vec3(0.3, -1.0, 0.2)})
    EXPECT_NEAR(box.dry_projected_area(x, q, 0.0, d), mh.dry_projected_area(x, q, 0.0, d), 1e-14);
}

TEST(MeshHull, WigleyStlConvergesAtSecondOrder) {
  const double L = 2.0, B = 0.2, T = 0.125, D = 0.2;
  const double exact = 4.0 / 9.0 * L * B * T + 2.0 / 3.0 * L * B * (D - T);
  const auto path = std::filesystem::temp_directory_path() / ("sl_wigley_" + std::to_string(::getpid()) + ".stl");
  double prev = 0.0;
  for (int n : {6, 12, 24}) {  // 48: 19004 triangles, 16216 pieces, error 1.656e-04, order 2.000 (2.4 s)
    write_stl(path.string(), wigley_mesh(L, B, T, D, 2 * n + 1, n + 1));
    const TriMesh m = read_stl(path.string());
    ASSERT_TRUE(check_mesh(m).empty()) << check_mesh(m).front().format();
    const MeshHull h("wigley.stl", m, Vec3(0.0, 0.0, 0.1));
    const double err = std::abs(h.volume() - exact) / exact;
    std::printf("Wigley STL %3d x %3d: %5zu triangles, %5zu pieces, volume error %.3e", 2 * n + 1, n + 1, m.t.size(),
                h.body_pieces().size(), err);
    if (prev > 0.0) {
      std::printf(", order %.3f", std::log2(prev / err));
      EXPECT_NEAR(std::log2(prev / err), 2.0, 0.1);
    }
    std::printf("\n");
    prev = err;
  }
  std::filesystem::remove(path);
}

TEST(MeshHull, BadMeshesNamedByTriangle) {
  const TriMesh good = box_mesh(Vec3::Zero(), Vec3(1, 1, 1));
  auto first = [](const TriMesh& m) { return check_mesh(m).empty() ? std::string() : check_mesh(m).front().format(); };
  TriMesh open = good;  // triangle 5 removed: its three neighbours have open edges
  open.t.erase(open.t.begin() + 5);
  open.stl_index.erase(open.stl_index.begin() + 5);
  EXPECT_NE(first(open).find("not closed: open edges (3 edges): triangles 0, 4, 10"), std::string::npos) << first(open);
  TriMesh flip = good;  // triangle 7 reversed
  std::swap(flip.t[7][1], flip.t[7][2]);
  EXPECT_NE(first(flip).find("inconsistent normals"), std::string::npos) << first(flip);
  EXPECT_NE(first(flip).find("7"), std::string::npos) << first(flip);
  TriMesh inward = good;
  for (auto& t : inward.t) std::swap(t[1], t[2]);
  EXPECT_NE(first(inward).find("point inward"), std::string::npos) << first(inward);
  // two overlapping boxes in one file: each closed, together crossing
  TriMesh two = good;
  const TriMesh other = box_mesh(Vec3(0.3, 0.45, 0.6), Vec3(1.3, 1.45, 1.6));
  for (const auto& t : other.t) {
    two.t.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
    two.stl_index.push_back(static_cast<int>(two.t.size()) - 1);
  }
  two.v.insert(two.v.end(), other.v.begin(), other.v.end());
  EXPECT_NE(first(two).find("intersects itself"), std::string::npos) << first(two);
  EXPECT_THROW(MeshHull("bad", open, Vec3::Zero()), std::invalid_argument);
  // files: an ASCII STL read, a truncated binary refused
  const auto dir = std::filesystem::temp_directory_path();
  const auto ascii = dir / ("sl_box_" + std::to_string(::getpid()) + ".stl");
  {
    std::ofstream o(ascii);
    o << "solid box\n";
    for (const auto& t : good.t) {
      o << " facet normal 0 0 0\n  outer loop\n";
      for (int c : t) o << "   vertex " << good.v[static_cast<std::size_t>(c)].x() << " " << good.v[static_cast<std::size_t>(c)].y() << " "
                        << good.v[static_cast<std::size_t>(c)].z() << "\n";
      o << "  endloop\n endfacet\n";
    }
    o << "endsolid box\n";
  }
  const TriMesh r = read_stl(ascii.string(), 0.001);  // millimetres
  EXPECT_EQ(r.t.size(), 12u);
  EXPECT_EQ(r.v.size(), 8u);
  EXPECT_NEAR(r.volume(), 1e-9, 1e-24);
  {
    std::ofstream o(ascii, std::ios::binary);
    o << std::string(80, ' ') << std::string("\x05\x00\x00\x00", 4) << std::string(60, '\0');
  }
  EXPECT_THROW(read_stl(ascii.string()), std::runtime_error);
  std::filesystem::remove(ascii);
}
