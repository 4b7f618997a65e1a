// Apertures of sectioned hulls (geometry/section_hull.hpp) and mesh hulls (geometry/mesh_hull.hpp)
// in the canal: the box given as sections or as a mesh gives the box's apertures; Σ of the solid
// volume over the cells equals the hull's volume; every cut cell closes (discrete divergence
// theorem) with the ship form's and a torus' many pieces; the apertures change continuously as
// they move.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <functional>
#include <filesystem>
#include <unistd.h>
#include <cmath>
#include <cstdio>

#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/mesh_hull.hpp"
#include "geometry/section_hull.hpp"
#include "../geometry/mesh_fixtures.hpp"
#include "solver/apertures.hpp"
#include "solver/apertures_builder.hpp"

using namespace sl;
using namespace sl::geo;

namespace {

CanalParams canal_2a() {
  CanalParams c;  // Table A.2
  c.x_lo = -5;
  c.x_hi = 5;
  c.y_lo = -2;
  c.y_hi = 4;
  c.z_floor = -1;
  return c;
}

Grid grid_3d(int nx) {
  return Grid(Axis::uniform(nx, -1.6, 1.6, false), Axis::stretched(40, -0.3, 1.5, 1.013), Axis::stretched(20, -0.246, 0.2, 0.97));
}

// The Flynderborg estimate of the "b" presets (config/presets/generate.py).
SectionHull ship_hull() {
  ShipParams p;
  p.stations = 31;
  p.arc_points = 5;
  return SectionHull("ship", ship_sections(p), Vec3(0.0, 0.0, 0.164));
}

// The largest |Σ ±A S e − ∮ n dS| / face area over the interior cut cells (discrete divergence
// theorem; the pieces' faces inside a cell: faces two pieces share cancel, the surface is left;
// faces of pieces >= n_static only where marked surface, if surface_only), and the count of cells.
std::pair<double, int> closure(const Grid& g, const Apertures& ap, const std::vector<ConvexPiece>& ps, std::size_t n_static = 0,
                               bool surface_only = false) {
  double worst = 0.0;
  int cut = 0;
  for (int k = 1; k < g.nz() - 1; ++k)
    for (int j = 1; j < g.ny() - 1; ++j)
      for (int i = 1; i < g.nx() - 1; ++i) {
        const double F = ap.Fb(i, j, k);
        if (F <= 0.0 || F >= 1.0) continue;
        ++cut;
        const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
        const Vec3 lhs((ap.Ax(i, j, k) - ap.Ax(i - 1, j, k)) * hy * hz, (ap.Ay(i, j, k) - ap.Ay(i, j - 1, k)) * hx * hz,
                       (ap.Az(i, j, k) - ap.Az(i, j, k - 1)) * hx * hy);
        const Aabb cell{Vec3(g.x().face(i), g.y().face(j), g.z().face(k)),
                        Vec3(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1))};
        Vec3 rhs = Vec3::Zero();
        for (std::size_t p = 0; p < ps.size(); ++p) {
          const Polyhedron P = clip_box(cell, ps[p]);
          for (std::size_t f = 0; f < P.faces.size(); ++f)
            if (P.tags[f] >= 0 && (!surface_only || p < n_static || ps[p].surface(P.tags[f]))) rhs += P.area_vector(f);
        }
        worst = std::max(worst, (lhs - rhs).norm() / std::max({hy * hz, hx * hz, hx * hy}));
      }
  return {worst, cut};
}

// Continuity of a moving hull's apertures: D(s) = Σ |F_b(s) − F_b(0)| V over the cells, the
// hull moved by s along a path (pieces_at), for s = 2e-3, 1e-3 and 1e-9 m in that order. D is
// linear in s down to round-off when F_b follows the geometry exactly.
std::array<double, 3> swept_changes(const Grid& g, const Comm& comm, ApertureBuilder& builder,
                                    const std::function<void(double, std::vector<ConvexPiece>&)>& pieces_at) {
  auto fb_at = [&](double s) {
    std::vector<ConvexPiece> mv;
    pieces_at(s, mv);
    return builder.update(mv).Fb;
  };
  const Field f0 = fb_at(0.0);
  std::array<double, 3> d{};
  const double s[3] = {2e-3, 1e-3, 1e-9};
  for (std::size_t n = 0; n < 3; ++n) {
    const Field f1 = fb_at(s[n]);
    d[n] = comm.sum_cells([&](int i, int j, int k) { return std::abs(f1(i, j, k) - f0(i, j, k)) * g.cell_volume(i, j, k); });
  }
  return d;
}

}  // namespace

TEST(SectionHullApertures, SectionedBoxGivesTheBoxApertures) {
  const Canal canal(canal_2a());
  const Grid g = grid_3d(24);
  const Comm comm(g);
  BoxHullParams bp;
  const BoxHull box(bp);
  Sections s;
  s.x = {-0.5 * bp.l_v, 0.5 * bp.l_v};
  s.z = {{0.0, bp.h_v}, {0.0, bp.h_v}};
  s.h = {{0.5 * bp.b_v, 0.5 * bp.b_v}, {0.5 * bp.b_v, 0.5 * bp.b_v}};
  const SectionHull sec("box", s, Vec3(bp.IG, bp.JG, bp.KG));
  // a heeled, trimmed pose in the canal, and an upright one on the grid's planes
  for (const auto& [x, q] : {std::pair{Vec3(0.05, 0.75, 0.0), Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX())) *
                                                               Quat(Eigen::AngleAxisd(0.05, Vec3::UnitY()))},
                             std::pair{Vec3(0.0, 0.75, 0.1), Quat::Identity()}}) {
    std::vector<ConvexPiece> a, b;
    canal.pieces(a);
    canal.pieces(b);
    box.pieces_at(x, q, a);
    sec.pieces_at(x, q, b);
    Apertures apa(g), apb(g);
    compute_apertures(g, comm, a, apa);
    compute_apertures(g, comm, b, apb);
    double worst = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c)
      worst = std::max({worst, std::abs(apa.Fb[c] - apb.Fb[c]), std::abs(apa.Ax[c] - apb.Ax[c]), std::abs(apa.Ay[c] - apb.Ay[c]),
                        std::abs(apa.Az[c] - apb.Az[c])});
    std::printf("box as sections: max |apertures - box's| = %.2e\n", worst);
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(SectionHullApertures, ShipVolumeClosureAndContinuity) {
  const Canal canal(canal_2a());
  const Grid g = grid_3d(64);
  const Comm comm(g);
  const SectionHull ship = ship_hull();
  std::printf("ship hull: %zu pieces, volume %.9g m3\n", ship.body_pieces().size(), ship.volume());
  // Σ (1 − F_b) V over the cells = the hull's volume (hull alone, in the open water above the canal)
  {
    const Quat q = Quat(Eigen::AngleAxisd(0.15, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.03, Vec3::UnitZ()));
    std::vector<ConvexPiece> ps;
    ship.pieces_at(Vec3(0.01, 0.72, 0.0), q, ps);
    Apertures ap(g);
    const auto t0 = std::chrono::steady_clock::now();
    compute_apertures(g, comm, ps, ap);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double solid = comm.sum_cells([&](int i, int j, int k) { return (1.0 - ap.Fb(i, j, k)) * g.cell_volume(i, j, k); });
    std::printf("ship: Σ (1 - F_b) V = %.15g, hull volume %.15g, relative difference %.2e (%.0f ms)\n", solid, ship.volume(),
                solid / ship.volume() - 1.0, ms);
    EXPECT_NEAR(solid / ship.volume(), 1.0, 1e-12);
  }
  // cut-cell closure with the canal
  const Quat q = Quat(Eigen::AngleAxisd(0.25, Vec3::UnitX()));
  std::vector<ConvexPiece> pieces;
  canal.pieces(pieces);
  const std::size_t n_static = pieces.size();
  ship.pieces_at(Vec3(0.0, 0.75, -0.02), q, pieces);
  Apertures ap(g);
  compute_apertures(g, comm, pieces, ap);
  const auto [worst, cut] = closure(g, ap, pieces, n_static, true);
  std::printf("ship closure: %d cut cells, max |Σ ±A S e − ∮ n dS| / face area = %.2e\n", cut, worst);
  EXPECT_GT(cut, 500);
  EXPECT_LT(worst, 1e-12);
  // continuity: Σ |ΔF_b V| is linear in the displacement δ down to δ = 1e-9 m
  std::vector<ConvexPiece> stat;
  canal.pieces(stat);
  ApertureBuilder builder(g, comm, stat);
  const Vec3 x0(0.0, 0.72, 0.0), dir = Vec3(0.2, 1.0, -0.6).normalized();
  const auto [d1, d2, d3] = swept_changes(g, comm, builder, [&](double s, std::vector<ConvexPiece>& mv) {
    ship.pieces_at(x0 + s * dir, Quat(Eigen::AngleAxisd(0.1 + 0.5 * s, Vec3::UnitX())), mv);
  });
  std::printf("ship continuity: D(2e-3)/2e-3 = %.6f, D(1e-3)/1e-3 = %.6f, D(1e-9)/1e-9 = %.6f m^2\n", d1 / 2e-3, d2 / 1e-3,
              d3 / 1e-9);
  EXPECT_NEAR(d1 / d2, 2.0, 0.04);
  EXPECT_NEAR((d3 / 1e-9) / (d2 / 1e-3), 1.0, 0.02);
}

TEST(MeshHullApertures, BoxMeshGivesTheBoxApertures) {
  const Canal canal(canal_2a());
  const Grid g = grid_3d(24);
  const Comm comm(g);
  const BoxHullParams bp;
  const BoxHull box(bp);
  // the box as an ASCII STL file (17 digits: the coordinates read back exactly)
  const TriMesh box_mesh = fixtures::box_mesh(Vec3(-0.5 * bp.l_v, -0.5 * bp.b_v, 0.0), Vec3(0.5 * bp.l_v, 0.5 * bp.b_v, bp.h_v));
  const auto path = std::filesystem::temp_directory_path() / ("sl_box_apertures_" + std::to_string(::getpid()) + ".stl");
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "solid box\n");
    for (const auto& t : box_mesh.t) {
      std::fprintf(f, "facet normal 0 0 0\nouter loop\n");
      for (int c : t) {
        const Vec3& v = box_mesh.v[static_cast<std::size_t>(c)];
        std::fprintf(f, "vertex %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      }
      std::fprintf(f, "endloop\nendfacet\n");
    }
    std::fprintf(f, "endsolid box\n");
    std::fclose(f);
  }
  const MeshHull mh("stl", read_stl(path.string()), Vec3(bp.IG, bp.JG, bp.KG));
  std::filesystem::remove(path);
  for (const auto& [x, q] : {std::pair{Vec3(0.05, 0.75, 0.0), Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX())) *
                                                               Quat(Eigen::AngleAxisd(0.05, Vec3::UnitY()))},
                             std::pair{Vec3(0.0, 0.75, 0.1), Quat::Identity()}}) {
    std::vector<ConvexPiece> a, b;
    canal.pieces(a);
    canal.pieces(b);
    box.pieces_at(x, q, a);
    mh.pieces_at(x, q, b);
    Apertures apa(g), apb(g);
    compute_apertures(g, comm, a, apa);
    compute_apertures(g, comm, b, apb);
    double worst = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c)
      worst = std::max({worst, std::abs(apa.Fb[c] - apb.Fb[c]), std::abs(apa.Ax[c] - apb.Ax[c]), std::abs(apa.Ay[c] - apb.Ay[c]),
                        std::abs(apa.Az[c] - apb.Az[c])});
    std::printf("box as a mesh (%zu pieces): max |apertures - box's| = %.2e\n", mh.body_pieces().size(), worst);
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(MeshHullApertures, TunnelHullVolumeAndClosure) {
  // A hull whose tunnel runs along its bottom, 8 cm high at the stern and 2 cm at the bow, heeled
  // and trimmed in the grid: its non-convex pieces sum to its volume and every cut cell closes.
  const Grid g = grid_3d(64);
  const Comm comm(g);
  const MeshHull hull("tunnel", fixtures::tunnel_mesh(2.0, 0.4, 0.2, 0.15, 0.08, 0.02), Vec3(0.0, 0.0, 0.1));
  std::vector<ConvexPiece> ps;
  hull.pieces_at(Vec3(0.021, 0.74, -0.013), Quat(Eigen::AngleAxisd(0.15, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.04, Vec3::UnitY())), ps);
  Apertures ap(g);
  compute_apertures(g, comm, ps, ap);
  const double solid = comm.sum_cells([&](int i, int j, int k) { return (1.0 - ap.Fb(i, j, k)) * g.cell_volume(i, j, k); });
  std::printf("tunnel hull (%zu pieces): Σ (1 - F_b) V = %.15g, mesh volume %.15g, relative difference %.2e\n", ps.size(), solid,
              hull.mesh().volume(), solid / hull.mesh().volume() - 1.0);
  EXPECT_NEAR(solid / hull.mesh().volume(), 1.0, 1e-12);
  const auto [worst, cut] = closure(g, ap, ps);
  std::printf("tunnel hull closure: %d cut cells, max |Σ ±A S e − ∮ n dS| / face area = %.2e\n", cut, worst);
  EXPECT_GT(cut, 1000);
  EXPECT_LT(worst, 1e-12);
}

TEST(MeshHullApertures, TorusVolumeClosureAndContinuity) {
  const Grid g = grid_3d(64);
  const Comm comm(g);
  const MeshHull torus("torus", fixtures::torus_mesh(Vec3::Zero(), 0.3, 0.1, 24, 12), Vec3::Zero());
  const Quat q = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(0.1, Vec3::UnitY()));
  const Vec3 x0(0.013, 0.71, -0.03);  // wholly inside the grid (z from -0.246 to 0.2)
  std::vector<ConvexPiece> ps;
  torus.pieces_at(x0, q, ps);
  Apertures ap(g);
  compute_apertures(g, comm, ps, ap);
  const double solid = comm.sum_cells([&](int i, int j, int k) { return (1.0 - ap.Fb(i, j, k)) * g.cell_volume(i, j, k); });
  std::printf("torus (%zu pieces): Σ (1 - F_b) V = %.15g, mesh volume %.15g, relative difference %.2e\n", ps.size(), solid,
              torus.mesh().volume(), solid / torus.mesh().volume() - 1.0);
  EXPECT_NEAR(solid / torus.mesh().volume(), 1.0, 1e-12);
  const auto [worst, cut] = closure(g, ap, ps);
  std::printf("torus closure: %d cut cells, max |Σ ±A S e − ∮ n dS| / face area = %.2e\n", cut, worst);
  EXPECT_GT(cut, 300);
  EXPECT_LT(worst, 1e-12);
  ApertureBuilder builder(g, comm, {});
  const Vec3 dir = Vec3(0.2, 1.0, -0.6).normalized();
  const auto [d1, d2, d3] = swept_changes(g, comm, builder, [&](double s, std::vector<ConvexPiece>& mv) {
    torus.pieces_at(x0 + s * dir, Quat(Eigen::AngleAxisd(0.5 * s, Vec3::UnitX())) * q, mv);
  });
  std::printf("torus continuity: D(2e-3)/2e-3 = %.6f, D(1e-3)/1e-3 = %.6f, D(1e-9)/1e-9 = %.6f m^2 (surface %.4f m^2)\n", d1 / 2e-3,
              d2 / 1e-3, d3 / 1e-9, 4.0 * std::pow(std::acos(-1.0), 2) * 0.3 * 0.1);
  EXPECT_NEAR(d1 / d2, 2.0, 0.04);
  EXPECT_NEAR((d3 / 1e-9) / (d2 / 1e-3), 1.0, 0.02);
  EXPECT_LT(d2 / 1e-3, 4.0 * std::pow(std::acos(-1.0), 2) * 0.3 * 0.1);  // at most the surface (|dir·n| <= 1)
  // Every aperture, step by step. A move in which no point of the hull travels more than δ changes
  // a cell's solid volume by at most δ times the hull's surface in it, below the cell's own surface
  // 2(h_x h_y + h_y h_z + h_z h_x) for a hull curved on scales above the cell; a face's solid area
  // by δ times the cut's length over sin θ (θ: the angle at which the surface meets the face; near
  // a tangency the area grows linearly with a rate set by the curvature): the bound stated here is
  // 10 δ times the face's perimeter. Ten steps of 0.2 mm and of 2 µm: a jump would break the bound at
  // the small step by orders of magnitude.
  const double r_max = 0.4;  // the torus' points lie within 0.4 m of its centre
  for (const double step : {2e-4, 2e-6}) {
    double worst_cell = 0.0, worst_face = 0.0;
    std::vector<ConvexPiece> mv0;
    torus.pieces_at(x0, q, mv0);
    Apertures prev = builder.update(mv0);
    const double delta = step * (1.0 + 0.5 * (r_max + 0.05));  // translation + rotation·radius
    for (int n = 1; n <= 10; ++n) {
      const double s1 = step * n;
      std::vector<ConvexPiece> mv;
      torus.pieces_at(x0 + s1 * dir, Quat(Eigen::AngleAxisd(0.5 * s1, Vec3::UnitX())) * q, mv);
      const Apertures& now = builder.update(mv);
      for (int k = 0; k < g.nz(); ++k)
        for (int j = 0; j < g.ny(); ++j)
          for (int i = 0; i < g.nx(); ++i) {
            const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
            const double dV = std::abs(now.Fb(i, j, k) - prev.Fb(i, j, k)) * hx * hy * hz;
            worst_cell = std::max(worst_cell, dV / (delta * 2.0 * (hx * hy + hy * hz + hz * hx)));
            const double dA[3] = {std::abs(now.Ax(i, j, k) - prev.Ax(i, j, k)) * hy * hz,
                                  std::abs(now.Ay(i, j, k) - prev.Ay(i, j, k)) * hx * hz,
                                  std::abs(now.Az(i, j, k) - prev.Az(i, j, k)) * hx * hy};
            const double perim[3] = {2 * (hy + hz), 2 * (hx + hz), 2 * (hx + hy)};
            for (int a = 0; a < 3; ++a) worst_face = std::max(worst_face, dA[a] / (10.0 * delta * perim[a]));
          }
      prev = now;
    }
    std::printf("torus, 10 steps of %.0e m: largest change / bound: cells %.3f, faces %.3f\n", step, worst_cell, worst_face);
    EXPECT_LT(worst_cell, 1.0);
    EXPECT_LT(worst_face, 1.0);
    EXPECT_GT(worst_cell, 0.01);  // the bound is not vacuous
  }
}
