// Tests of the PLIC kernels (Scardovelli & Zaleski 2000 volume and inverse) against exact
// polyhedral clipping, and of the reconstruction (height-function normals exact for a straight
// interface, Youngs elsewhere) and the E/S/F labels of thesis 3.2.1.
#include "geometry/convex.hpp"
#include "solver/surface/vof.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace sl {
namespace {

// Exact volume of {n·ξ <= a} ∩ [0,1]³ by the geometry module's polyhedron clipping (independent).
double clipped_reference(const std::array<double, 3>& n, double a) {
  geo::Aabb b;
  b.lo = Vec3::Zero();
  b.hi = Vec3::Ones();
  geo::Polyhedron P = geo::Polyhedron::box(b);
  P.clip(geo::Plane{Vec3(n[0], n[1], n[2]), a}, 0);
  return P.empty() ? 0.0 : P.volume();
}

TEST(SurfacePlic, VolumeMatchesPolyhedronClipping) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double worst = 0.0;
  for (int t = 0; t < 4000; ++t) {
    std::array<double, 3> n{U(rng), U(rng), U(rng)};
    if (t % 4 == 1) n[0] = 0.0;                 // 2D normals
    if (t % 4 == 2) { n[0] = 0.0; n[1] = 0.0; }  // axis-aligned
    const double s = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
    if (s < 1e-3) continue;
    // alpha spanning the whole range of the cube's vertices
    double lo = 0.0, hi = 0.0;
    for (double x : n) (x < 0 ? lo : hi) += x;
    const double a = lo + (hi - lo) * (0.5 + 0.55 * U(rng));
    worst = std::max(worst, std::abs(vof::plane_volume(n, a) - clipped_reference(n, a)));
  }
  // Both exact; the clipping's own round-off is ~1e-15. Normals with a component below
  // kDegenerate = 1e-7 (relative) are treated as 2D, an error <= 5e-8 that random normals do
  // not reach; 1e-12 leaves room for the division by m1 m2 m3 in near-degenerate cases.
  std::printf("plane_volume vs polyhedron clipping: max |diff| %.3e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(SurfacePlic, InverseIsExact) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0), C(0.0, 1.0);
  double worst = 0.0;
  for (int t = 0; t < 20000; ++t) {
    std::array<double, 3> n{U(rng), U(rng), U(rng)};
    if (t % 3 == 1) n[1] = 0.0;
    if (t % 7 == 3) n[2] = 1e-9;  // near-degenerate
    const double c = t % 11 == 0 ? 1e-9 * C(rng) : (t % 13 == 0 ? 1.0 - 1e-9 * C(rng) : C(rng));
    const double a = vof::plane_alpha(n, c);
    worst = std::max(worst, std::abs(vof::plane_volume(n, a) - c));
  }
  // closed forms in the quadratic regions, Newton to 1e-15 in the cubic ones
  std::printf("plane_volume(plane_alpha(c)) - c: max %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);
}

TEST(SurfacePlic, SlabVolumesAddUp) {
  // the fluid in [0, x] plus the fluid in [x, 1] is the cell's fraction (flux consistency)
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0), C(0.0, 1.0);
  double worst = 0.0;
  for (int t = 0; t < 5000; ++t) {
    vof::PlicPlane p;
    p.n = {U(rng), U(rng), U(rng)};
    const double c = C(rng);
    p.alpha = vof::plane_alpha(p.n, c);
    const int d = t % 3;
    const double x = C(rng);
    worst = std::max(worst, std::abs(vof::slab_volume(p, d, 0.0, x) + vof::slab_volume(p, d, x, 1.0) - c));
  }
  EXPECT_LT(worst, 1e-13);
}

// Fill a 2D (y,z) grid with the half-plane z <= z0 + s·y exactly (polyhedron clipping per cell).
void fill_half_plane(const Grid& g, Vof& vof, double z0, double slope) {
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j) {
      geo::Aabb b;
      b.lo = Vec3(g.x().face(0), g.y().face(j), g.z().face(k));
      b.hi = Vec3(g.x().face(1), g.y().face(j + 1), g.z().face(k + 1));
      geo::Polyhedron P = geo::Polyhedron::box(b);
      P.clip(geo::Plane{Vec3(0.0, -slope, 1.0), z0}, 0);
      vof.Fs(0, j, k) = P.empty() ? 0.0 : P.volume() / g.cell_volume(0, j, k);
    }
}

TEST(SurfacePlic, HeightFunctionNormalExactForStraightLine) {
  // 2D, 24 × 24 cells on [0,1]², interface z = 0.41 + 0.3 y (slope < 1: vertical columns of 7
  // contain it). Height functions are exact for a straight line (the column heights are linear
  // in y), so every interface cell away from the side walls must get the exact normal.
  const int n = 24;
  Grid g(Axis::uniform(1, 0.0, 1.0 / n), Axis::uniform(n, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0));
  Apertures ap(g);
  Vof vof(g);
  fill_half_plane(g, vof, 0.41, 0.3);
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof);
  double worst = 0.0;
  int checked = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 1; j < n - 1; ++j) {
      const double c = vof.c(0, j, k);
      if (c <= 1e-12 || c >= 1 - 1e-12) continue;
      const double ny = vof.plane(0, j, k).n[1], nz = vof.plane(0, j, k).n[2];
      // exact normal (−0.3, 1) normalised to |ny| + |nz| = 1
      worst = std::max(worst, std::abs(ny - (-0.3 / 1.3)) + std::abs(nz - 1.0 / 1.3));
      ++checked;
    }
  EXPECT_GT(checked, 15);
  std::printf("height-function normal of a straight line: %d cells, max error %.3e\n", checked, worst);
  EXPECT_LT(worst, 1e-12);  // exact up to round-off
  EXPECT_GT(vof.stats.hf_normals, 15);
}

TEST(SurfacePlic, SmallDropNormalAndLabels) {
  // A small square drop (3×3 full cells and one half cell): the half cell's normal and the
  // labels of thesis 3.2.1.
  const int n = 12;
  Grid g(Axis::uniform(1, 0.0, 1.0), Axis::uniform(n, 0.0, 12.0), Axis::uniform(n, 0.0, 12.0));
  Apertures ap(g);
  Vof vof(g);
  for (int k = 4; k < 7; ++k)
    for (int j = 4; j < 7; ++j) vof.Fs(0, j, k) = 1.0;
  vof.Fs(0, 7, 5) = 0.5;  // a partial cell on the right
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof);
  relabel(g, ap, vof);
  EXPECT_EQ(vof.stats.hf_normals + vof.stats.youngs_normals, 1);
  // the partial cell's normal points out of the fluid (+y), symmetric in z
  EXPECT_GT(vof.plane(0, 7, 5).n[1], 0.99);
  EXPECT_NEAR(vof.plane(0, 7, 5).n[2], 0.0, 1e-15);
  EXPECT_EQ(vof.cell_label(0, 5, 5), kCellF);  // interior
  EXPECT_EQ(vof.cell_label(0, 4, 4), kCellS);  // corner next to empty cells
  EXPECT_EQ(vof.cell_label(0, 7, 5), kCellS);
  EXPECT_EQ(vof.cell_label(0, 0, 0), kCellE);
  EXPECT_EQ(vof.cell_label(0, 6, 5), kCellF);  // its neighbour (7,5) is not empty
  // faces: v-face between (5,5) F and (6,5) F → FF; (6,5) F – (7,5) S → FS; (7,5) S – (8,5) E → SE
  EXPECT_EQ(face_label(g, ap, vof, 1, 0, 5, 5), kFaceFF);
  EXPECT_EQ(face_label(g, ap, vof, 1, 0, 6, 5), kFaceFS);
  EXPECT_EQ(face_label(g, ap, vof, 1, 0, 7, 5), kFaceSE);
  EXPECT_EQ(face_label(g, ap, vof, 1, 0, 1, 1), kFaceEE);
  EXPECT_EQ(face_label(g, ap, vof, 2, 0, 5, -1), kFaceEB);  // bottom wall below an empty cell
  EXPECT_EQ(face_label(g, ap, vof, 2, 0, 5, 4), kFaceFS);   // (5,4) S (empty below it) – (5,5) F
}

}  // namespace
}  // namespace sl
