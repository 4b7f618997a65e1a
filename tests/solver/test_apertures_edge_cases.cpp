// Apertures (thesis 3.2.1) in degenerate configurations: a hull resting exactly on the quay
// with faces in grid planes (touching solids), thread-count independence, and a 2D section.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "solver/apertures.hpp"

using namespace sl;
using namespace sl::geo;

namespace {
CanalParams flat_quay() {
  CanalParams c;  // case 2a canal, no slipway slope: the left quay top is the plane z = 0
  c.h_lk = 0.0;
  c.x_lo = -2;
  c.x_hi = 2;
  c.y_lo = -2;
  c.y_hi = 4;
  c.z_floor = -1;
  return c;
}
}  // namespace

TEST(AperturesEdge, HullRestingOnQuayInGridPlanes) {
  // Grid faces at y = 0 (quay edge) and z = 0 (quay top), cell size 0.05 m; the box
  // y ∈ [-0.3, 0.1], z ∈ [0, 0.2], x ∈ [-0.5, 0.5] stands on the quay and overhangs the edge.
  const Canal canal(flat_quay());
  const Grid g(Axis::uniform(4, -0.6, 0.6), Axis::uniform(20, -0.5, 0.5), Axis::uniform(10, -0.25, 0.25));
  const Comm comm(g);
  BoxHullParams bp;
  bp.l_v = 1.0;
  bp.b_v = 0.4;
  bp.h_v = 0.2;
  bp.KG = 0.1;
  const BoxHull box(bp);
  std::vector<ConvexPiece> pieces;
  canal.pieces(pieces);
  box.pieces_at(Vec3(0.0, -0.1, 0.1), Quat::Identity(), pieces);
  Apertures ap(g);
  compute_apertures(g, comm, pieces, ap);
  // Open volume: domain minus quay (y < 0, z < 0) minus the 4 mm of bottom above z = −0.246
  // (z from −0.25 is inside the canal bottom) minus the box.
  const double Vdom = 1.2 * 1.0 * 0.5;
  const double quay = 1.2 * 0.5 * 0.25, bottom = 1.2 * 0.5 * (0.25 - 0.246), boxv = 1.0 * 0.4 * 0.2;
  const double V = comm.sum_cells([&](int i, int j, int k) { return ap.Fb(i, j, k) * g.cell_volume(i, j, k); });
  EXPECT_NEAR(V, Vdom - quay - bottom - boxv, 1e-14);
  // The z = 0 faces (index k = 4): closed under the box and over the quay, open elsewhere.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 20; ++j) {
      const double yc = g.y().centre(j), xc = g.x().centre(i);
      const bool under_box = yc > -0.3 && yc < 0.1 && xc > -0.5 && xc < 0.5;
      const double expect = (yc < 0.0 || under_box) ? 0.0 : 1.0;
      // Cells in x straddle the box's ends at ±0.5 (x faces at ±0.3, ±0.6): part open.
      if (yc > 0.0 && yc < 0.1 && (i == 0 || i == 3)) {
        EXPECT_NEAR(ap.Az(i, j, 4), 0.1 / 0.3, 1e-15) << i << " " << j;
      } else {
        EXPECT_NEAR(ap.Az(i, j, 4), expect, 1e-15) << i << " " << j;
      }
    }
  // Labels: solid cells (box, quay) next to an open cell are B, deeper ones X; open cells F.
  EXPECT_EQ(ap.label(1, 4, 5), kGeomB);  // box side facing the open y < -0.3 region
  EXPECT_EQ(ap.label(1, 5, 6), kGeomX);  // inside the box
  EXPECT_EQ(ap.label(1, 5, 8), kGeomB);  // box top layer (open above z = 0.2)
  EXPECT_EQ(ap.label(0, 5, 6), kGeomX);  // F_b = 1/3 at the box end: not F, no F neighbour
  EXPECT_NEAR(ap.Fb(0, 5, 6), 1.0 / 3.0, 1e-15);
  EXPECT_EQ(ap.label(1, 9, 4), kGeomB);  // quay corner cell next to the water
  EXPECT_EQ(ap.label(1, 5, 4), kGeomX);  // quay under the box
  EXPECT_EQ(ap.label(1, 12, 5), kGeomF);  // open, in front of the box
  for (std::size_t n = 0; n < g.size(); ++n) {
    ASSERT_GE(ap.Az[n], 0.0);
    ASSERT_LE(ap.Az[n], 1.0);
  }
}

TEST(AperturesEdge, ThreadCountIndependentAnd2DSection) {
  // 2D grid (one cell in x): the heeled box's section b × h and the canal's, from F_b; the
  // fields are bitwise identical with 1 and 2 OpenMP threads.
  CanalParams p = flat_quay();
  p.h_lk = 0.021;
  const Canal canal(p);
  const Grid g(Axis::uniform(1, -0.5, 0.5), Axis::stretched(150, -0.3, 1.5, 1.004), Axis::uniform(60, -0.246, 0.2));
  const Comm comm(g);
  const BoxHull hull(BoxHullParams{});
  std::vector<ConvexPiece> pieces;
  canal.pieces(pieces);
  hull.pieces_at(Vec3(0.0, 0.7, 0.0), Quat(Eigen::AngleAxisd(-0.25, Vec3::UnitX())), pieces);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Apertures a1(g);
  compute_apertures(g, comm, pieces, a1);
  omp_set_num_threads(2);
  Apertures a2(g);
  compute_apertures(g, comm, pieces, a2);
  omp_set_num_threads(saved);
  for (std::size_t n = 0; n < g.size(); ++n) {
    ASSERT_EQ(a1.Fb[n], a2.Fb[n]);
    ASSERT_EQ(a1.Ay[n], a2.Ay[n]);
    ASSERT_EQ(a1.Az[n], a2.Az[n]);
    ASSERT_EQ(a1.label[n], a2.label[n]);
  }
  const double tana = p.h_lk / p.b_lk;
  const double canal_solid = 0.3 * p.h_lc + 0.5 * tana * 0.3 * 0.3;
  const double ref = 1.0 * (1.8 * 0.446 - canal_solid - 0.47 * 0.228);
  const double V = comm.sum_cells([&](int i, int j, int k) { return a1.Fb(i, j, k) * g.cell_volume(i, j, k); });
  EXPECT_NEAR(V, ref, 1e-12 * ref);  // exact clipping: round-off only
  // In 2D the x faces are walls.
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j) {
      ASSERT_EQ(a1.Ax(-1, j, k), 0.0);
      ASSERT_EQ(a1.Ax(0, j, k), 0.0);
    }
}
