// Apertures of sectioned hulls (geometry/section_hull.hpp) in the canal: the box given as
// sections gives the box's apertures; Σ of the solid volume over the cells equals the hull's
// volume; every cut cell closes (discrete divergence theorem) with the ship form's many pieces;
// the apertures change continuously as it moves.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/section_hull.hpp"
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
        // the solid's surface in the cell: the pieces' faces on the surface, minus the hull's
        // surface inside the quay (the union's boundary) — here the hull does not reach the canal
        Vec3 rhs = Vec3::Zero();
        for (std::size_t p = 0; p < pieces.size(); ++p) {
          const Polyhedron P = clip_box(cell, pieces[p]);
          for (std::size_t f = 0; f < P.faces.size(); ++f)
            if (P.tags[f] >= 0 && (p < n_static || pieces[p].surface(P.tags[f]))) rhs += P.area_vector(f);
        }
        const double scale = std::max({hy * hz, hx * hz, hx * hy});
        worst = std::max(worst, (lhs - rhs).norm() / scale);
      }
  std::printf("ship closure: %d cut cells, max |Σ ±A S e − ∮ n dS| / face area = %.2e\n", cut, worst);
  EXPECT_GT(cut, 500);
  EXPECT_LT(worst, 1e-12);
  // continuity: Σ |ΔF_b V| is linear in the displacement δ down to δ = 1e-9 m
  std::vector<ConvexPiece> stat;
  canal.pieces(stat);
  ApertureBuilder builder(g, comm, stat);
  const Vec3 x0(0.0, 0.72, 0.0), dir = Vec3(0.2, 1.0, -0.6).normalized();
  auto fb_at = [&](double s) {
    std::vector<ConvexPiece> mv;
    ship.pieces_at(x0 + s * dir, Quat(Eigen::AngleAxisd(0.1 + 0.5 * s, Vec3::UnitX())), mv);
    return builder.update(mv).Fb;
  };
  const Field f0 = fb_at(0.0);
  auto change = [&](double s) {
    const Field f1 = fb_at(s);
    return comm.sum_cells([&](int i, int j, int k) { return std::abs(f1(i, j, k) - f0(i, j, k)) * g.cell_volume(i, j, k); });
  };
  const double d1 = change(2e-3), d2 = change(1e-3), d3 = change(1e-9);
  std::printf("ship continuity: D(2e-3)/2e-3 = %.6f, D(1e-3)/1e-3 = %.6f, D(1e-9)/1e-9 = %.6f m^2\n", d1 / 2e-3, d2 / 1e-3,
              d3 / 1e-9);
  EXPECT_NEAR(d1 / d2, 2.0, 0.04);
  EXPECT_NEAR((d3 / 1e-9) / (d2 / 1e-3), 1.0, 0.02);
}
