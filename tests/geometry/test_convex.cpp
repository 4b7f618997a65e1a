// Exact clipping of cells and faces by convex pieces (apertures F_b, A of thesis 3.2.1) and of
// polyhedra (submerged volume/centre for buoyancy), checked against closed-form formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/convex.hpp"

using namespace sl;
using namespace sl::geo;

namespace {

// Independent reference: volume of the box [lo, hi] below the plane n·x <= d, by the
// inclusion–exclusion formula over the corners, in long double (valid for all n_i != 0):
// reflect axes with n_i < 0, then V = Σ_v (−1)^{|v|} max(0, d − n·v)³ / (6 n1 n2 n3).
double ref_box_halfspace_volume(const Vec3& lo, const Vec3& hi, const Vec3& n, double d) {
  long double nn[3], a[3];
  long double dd = static_cast<long double>(d);
  for (int i = 0; i < 3; ++i) {
    a[i] = static_cast<long double>(hi[i]) - static_cast<long double>(lo[i]);
    const long double ni = static_cast<long double>(n[i]);
    dd -= ni * static_cast<long double>(lo[i]);  // shift to lo = 0
    if (ni < 0) { dd -= ni * a[i]; nn[i] = -ni; } else { nn[i] = ni; }
  }
  long double s = 0;
  for (int c = 0; c < 8; ++c) {
    long double nv = 0;
    int bits = 0;
    for (int i = 0; i < 3; ++i)
      if (c & (1 << i)) { nv += nn[i] * a[i]; ++bits; }
    const long double t = std::max(0.0L, dd - nv);
    s += ((bits % 2) ? -1.0L : 1.0L) * t * t * t;
  }
  return static_cast<double>(s / (6.0L * nn[0] * nn[1] * nn[2]));
}

// Area of the rectangle [0,a]×[0,b] with n1 x + n2 y <= d (n1, n2 != 0), same construction.
double ref_rect_halfplane_area(double a, double b, double n1, double n2, double d) {
  long double dd = d, m1 = n1, m2 = n2;
  if (m1 < 0) { dd -= m1 * a; m1 = -m1; }
  if (m2 < 0) { dd -= m2 * b; m2 = -m2; }
  long double s = 0;
  for (int c = 0; c < 4; ++c) {
    long double nv = 0;
    int bits = 0;
    if (c & 1) { nv += m1 * a; ++bits; }
    if (c & 2) { nv += m2 * b; ++bits; }
    const long double t = std::max(0.0L, dd - nv);
    s += ((bits % 2) ? -1.0L : 1.0L) * t * t;
  }
  return static_cast<double>(s / (2.0L * m1 * m2));
}

ConvexPiece half_space_piece(const Vec3& n, double d) {
  ConvexPiece p;
  p.planes = {{n, d}};
  p.bounds = Aabb{Vec3::Constant(-1e3), Vec3::Constant(1e3)};
  return p;
}

// A random unit normal with every component |n_i| >= 0.2 (the reference formula divides by
// n1 n2 n3; axis-aligned cases are tested separately).
Vec3 random_normal(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    Vec3 n(g(rng), g(rng), g(rng));
    n.normalize();
    if (n.cwiseAbs().minCoeff() >= 0.2) return n;
  }
}

}  // namespace

TEST(ClippedVolume, RandomPlanesMatchClosedForm) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Aabb cell{Vec3(1.5, -2.0, 0.25), Vec3(1.6, -1.97, 0.3)};  // 0.1 × 0.03 × 0.05 m
  const double vcell = cell.volume();
  const Vec3 c = 0.5 * (cell.lo + cell.hi);
  const double half_diag = 0.5 * (cell.hi - cell.lo).norm();
  double worst = 0.0;
  int partial = 0;
  for (int t = 0; t < 2000; ++t) {
    const Vec3 n = random_normal(rng) * (0.5 + 3.0 * u(rng));  // unnormalised on purpose
    const double d = n.dot(c) + (2.0 * u(rng) - 1.0) * half_diag * n.norm();
    const double v = clipped_volume(cell, half_space_piece(n, d));
    const double ref = ref_box_halfspace_volume(cell.lo, cell.hi, n, d);
    worst = std::max(worst, std::abs(v - ref) / vcell);
    if (ref > 1e-3 * vcell && ref < (1 - 1e-3) * vcell) ++partial;
  }
  // Exact clipping in double: errors are round-off, a few ulp of the cell volume; 1e-13 leaves
  // two decades of margin, while any wrong face, cap or orientation would give O(1) errors.
  std::printf("one plane: max |V - V_ref| / V_cell = %.3e over %d partial cells\n", worst, partial);
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(partial, 1000);  // the test really exercised cut cells
}

TEST(ClippedVolume, TwoPlanesAreAdditive) {
  // V(cell ∩ P1 ∩ P2) + V(cell ∩ P1 ∩ ¬P2) = V(cell ∩ P1) (closed form): exercises the general
  // multi-plane polyhedron path against the single-plane formula.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Aabb cell{Vec3(0, 0, 0), Vec3(1, 2, 0.5)};
  const Vec3 c = 0.5 * (cell.lo + cell.hi);
  double worst = 0.0;
  int both_cut = 0;  // cases where each of the two plane-pairs really cuts the cell
  for (int t = 0; t < 1000; ++t) {
    const Vec3 n1 = random_normal(rng), n2 = random_normal(rng);
    const double d1 = n1.dot(c) + (u(rng) - 0.5) * 1.5, d2 = n2.dot(c) + (u(rng) - 0.5) * 1.5;
    ConvexPiece a, b;
    a.planes = {{n1, d1}, {n2, d2}};
    b.planes = {{n1, d1}, {-n2, -d2}};
    a.bounds = b.bounds = Aabb{Vec3::Constant(-10), Vec3::Constant(10)};
    const double va = clipped_volume(cell, a), vb = clipped_volume(cell, b);
    const double s = va + vb;
    if (va > 1e-3 * cell.volume() && vb > 1e-3 * cell.volume()) ++both_cut;
    const double ref = ref_box_halfspace_volume(cell.lo, cell.hi, n1, d1);
    worst = std::max(worst, std::abs(s - ref) / cell.volume());
    // The same through the Polyhedron type.
    const double sp = clip_box(cell, a).volume() + clip_box(cell, b).volume();
    worst = std::max(worst, std::abs(sp - ref) / cell.volume());
  }
  std::printf("two planes: max additivity error / V_cell = %.3e (%d cases with both parts cut)\n", worst, both_cut);
  EXPECT_GT(both_cut, 300);
  EXPECT_LT(worst, 1e-13);  // round-off only (see above)
}

TEST(ClippedVolume, AxisAlignedAndDegenerateCases) {
  const Aabb cell{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  // Plane exactly on a face, coincident planes, planes through vertices.
  EXPECT_DOUBLE_EQ(clipped_volume(cell, half_space_piece(Vec3(0, 0, 1), 1.0)), 1.0);
  EXPECT_DOUBLE_EQ(clipped_volume(cell, half_space_piece(Vec3(0, 0, 1), 0.0)), 0.0);
  EXPECT_NEAR(clipped_volume(cell, half_space_piece(Vec3(0, 0, 1), 0.3)), 0.3, 1e-15);
  EXPECT_NEAR(clipped_volume(cell, half_space_piece(Vec3(1, 1, 0), 1.0)), 0.5, 1e-15);  // diagonal
  EXPECT_NEAR(clipped_volume(cell, half_space_piece(Vec3(1, 1, 1), 1.0)), 1.0 / 6.0, 1e-15);
  ConvexPiece slab;  // 0.2 <= z <= 0.7 and x + y <= 1 (three planes, one cutting twice)
  slab.planes = {{Vec3(0, 0, 1), 0.7}, {Vec3(0, 0, -1), -0.2}, {Vec3(1, 1, 0), 1.0}, {Vec3(1, 1, 0), 1.0}};
  slab.bounds = Aabb{Vec3::Constant(-5), Vec3::Constant(5)};
  EXPECT_NEAR(clipped_volume(cell, slab), 0.25, 1e-15);
  EXPECT_NEAR(clip_box(cell, slab).volume(), 0.25, 1e-15);
  // A piece whose bounds miss the cell.
  slab.bounds = Aabb{Vec3::Constant(2), Vec3::Constant(3)};
  EXPECT_EQ(clipped_volume(cell, slab), 0.0);
}

TEST(ClippedArea, RandomLinesMatchClosedForm) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    Aabb face{Vec3(0.3, -1.0, 2.0), Vec3(0.34, -0.95, 2.07)};
    face.hi[axis] = face.lo[axis];
    const double area = (face.hi[a] - face.lo[a]) * (face.hi[b] - face.lo[b]);
    const Vec3 c = 0.5 * (face.lo + face.hi);
    for (int t = 0; t < 1000; ++t) {
      const Vec3 n = random_normal(rng);  // n[axis] is irrelevant on the face
      const double r = std::abs(n[a]) * (face.hi[a] - face.lo[a]) + std::abs(n[b]) * (face.hi[b] - face.lo[b]);
      const double d = n.dot(c) + (u(rng) - 0.5) * r;
      const double A = clipped_area(axis, face, half_space_piece(n, d));
      // Reference in the face's 2D coordinates, offset to its lo corner.
      const double dl = d - n.dot(face.lo);
      const double ref = ref_rect_halfplane_area(face.hi[a] - face.lo[a], face.hi[b] - face.lo[b], n[a], n[b], dl);
      worst = std::max(worst, std::abs(A - ref) / area);
    }
  }
  std::printf("faces: max |A - A_ref| / A_face = %.3e\n", worst);
  EXPECT_LT(worst, 1e-13);  // round-off only
}

TEST(ClippedArea, FaceOnASolidPlaneUpToRoundOffIsClosed) {
  // A grid face meant to lie on a box's side, its coordinate off by the round-off of
  // lo + k·h (−1 + 55·0.02 = 0.10000000000000009 against the side at 0.1): the face is closed
  // on either side of the plane, as the exactly coincident one, so that it agrees with the zero
  // volume of the cell behind it; a face a real distance outside stays open.
  ConvexPiece box;
  box.planes = {{Vec3(0, 0, 1), 0.1}, {Vec3(0, 0, -1), 0.1}, {Vec3(0, 1, 0), 0.1}, {Vec3(0, -1, 0), 0.1},
                {Vec3(1, 0, 0), 1.0}, {Vec3(-1, 0, 0), 1.0}};
  box.bounds = Aabb{Vec3(-1, -0.1, -0.1), Vec3(1, 0.1, 0.1)};
  const double zf = -1.0 + 55 * 0.02;
  ASSERT_GT(zf, 0.1);  // the round-off this test is about
  for (double z : {0.1, zf, std::nextafter(0.1, 0.0)}) {
    const Aabb face{Vec3(-0.05, 0.0, z), Vec3(0.05, 0.02, z)};
    EXPECT_DOUBLE_EQ(clipped_area(2, face, box), 0.1 * 0.02) << "z = " << z;
  }
  const Aabb outside{Vec3(-0.05, 0.0, 0.1 + 1e-9), Vec3(0.05, 0.02, 0.1 + 1e-9)};
  EXPECT_EQ(clipped_area(2, outside, box), 0.0);
}

TEST(Polyhedron, TiltedBoxCutByWaterLevel) {
  // Box L × B × H (centre at origin) heeled by θ about x, cut by z <= z0: the submerged part is
  // a prism whose section is the rectangle below the line ζ = (z0 − η sinθ)/cosθ in body
  // coordinates (η across, ζ up). Closed form: A = 2 b (z0/cosθ + h) with b = B/2, h = H/2;
  // η̄ = −tanθ·2b³/(3A), ζ̄ = [2b (z0/cosθ)² + 2b³tan²θ/3 − 2b h²] / (2A).
  const double L = 3.0, B = 2.0, H = 1.0, th = 0.2, z0 = 0.1, xc = 0.7;
  const double b = B / 2, h = H / 2, cs = std::cos(th), sn = std::sin(th), tn = std::tan(th);
  const Quat q(Eigen::AngleAxisd(th, Vec3::UnitX()));
  const Vec3 centre(xc, 0.0, 0.0);
  ConvexPiece box;
  for (int a = 0; a < 3; ++a) {
    const double half = a == 0 ? L / 2 : (a == 1 ? b : h);
    const Vec3 e = q * Vec3::Unit(a);
    box.planes.push_back({e, e.dot(centre) + half});
    box.planes.push_back({-e, -e.dot(centre) + half});
  }
  box.bounds = Aabb{Vec3(xc - L / 2, -2, -2), Vec3(xc + L / 2, 2, 2)};
  const Polyhedron full = clip(box);
  EXPECT_NEAR(full.volume(), L * B * H, 1e-14 * L * B * H);
  EXPECT_LT((full.centroid() - centre).norm(), 1e-14);
  // Shadow on the plane normal to y (wind area): the tilted section's y-extent projection.
  EXPECT_NEAR(full.projected_area(Vec3::UnitY()), L * (B * sn + H * cs), 1e-13);

  const Polyhedron sub = clip(box, {{Vec3::UnitZ(), z0}});
  // The cut stays within the long sides: |z0/cosθ ∓ b tanθ| < h.
  ASSERT_LT(std::abs(z0 / cs) + b * tn, h);
  const double A = 2 * b * (z0 / cs + h);
  const double eta = -tn * 2 * b * b * b / (3 * A);
  const double zeta = (2 * b * (z0 / cs) * (z0 / cs) + 2 * b * b * b * tn * tn / 3 - 2 * b * h * h) / (2 * A);
  const Vec3 cref(xc, eta * cs - zeta * sn, eta * sn + zeta * cs);
  EXPECT_NEAR(sub.volume(), L * A, 1e-13 * L * A);  // round-off only
  EXPECT_LT((sub.centroid() - cref).norm(), 1e-13);
  // Closed surface: Σ area vectors = 0; the waterplane cap area = L · B / cosθ.
  Vec3 sum = Vec3::Zero();
  for (std::size_t f = 0; f < sub.faces.size(); ++f) sum += sub.area_vector(f);
  EXPECT_LT(sum.norm(), 1e-13);
  const Vec3 cap = sub.tagged_area_vector(static_cast<int>(box.planes.size()));
  EXPECT_NEAR(cap.z(), L * B / cs, 1e-13);
  EXPECT_NEAR(cap.x(), 0.0, 1e-14);
  EXPECT_NEAR(cap.y(), 0.0, 1e-14);
}

TEST(Polyhedron, RandomSplitsAreAdditiveAndClosed) {
  // Random rotated boxes split by random planes, a third of them through a vertex, an edge
  // direction or parallel to a face (degenerate caps): V(P ∩ H) + V(P ∩ ¬H) = V(P), centroids
  // recombine, and each part's surface closes (Σ area vectors = 0).
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  double worst_v = 0.0, worst_c = 0.0, worst_s = 0.0;
  for (int t = 0; t < 3000; ++t) {
    const Quat q = Quat(Eigen::Vector4d(g(rng), g(rng), g(rng), g(rng)).normalized());
    const Vec3 c(u(rng), u(rng), u(rng)), h(0.2 + 0.5 * std::abs(u(rng)), 0.2 + 0.5 * std::abs(u(rng)), 0.2 + 0.5 * std::abs(u(rng)));
    ConvexPiece box;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = q * Vec3::Unit(a);
      box.planes.push_back({e, e.dot(c) + h[a]});
      box.planes.push_back({-e, -e.dot(c) + h[a]});
    }
    box.bounds = Aabb{c - Vec3::Constant(2), c + Vec3::Constant(2)};
    const Polyhedron P = clip(box);
    const double V = P.volume();
    Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    double d = n.dot(c) + 0.5 * u(rng);
    const int kind = t % 6;
    const Vec3 vtx = c + q * Vec3(h.x(), -h.y(), h.z());
    if (kind == 1) d = n.dot(vtx);                                      // through a vertex
    if (kind == 2) { n = q * Vec3(1, 1, 0).normalized(); d = n.dot(vtx); }  // through an edge
    if (kind == 3) { n = q * Vec3::UnitZ(); d = n.dot(c) + 0.3 * h.z(); }    // parallel to faces
    const Polyhedron A = clip(box, {{n, d}}), B = clip(box, {{-n, -d}});
    const double va = A.volume(), vb = B.volume();
    worst_v = std::max(worst_v, std::abs(va + vb - V) / V);
    worst_c = std::max(worst_c, (va * A.centroid() + vb * B.centroid() - V * P.centroid()).norm() / V);
    for (const Polyhedron* X : {&A, &B}) {
      Vec3 s = Vec3::Zero();
      for (std::size_t f = 0; f < X->faces.size(); ++f) s += X->area_vector(f);
      worst_s = std::max(worst_s, s.norm() / std::max(X->surface_area(), 1e-300));
    }
  }
  std::printf("random splits: volume %.2e, centroid %.2e, closure %.2e (relative)\n", worst_v, worst_c, worst_s);
  EXPECT_LT(worst_v, 1e-13);  // round-off only: any misordered or missing cap gives O(1)
  EXPECT_LT(worst_c, 1e-13);
  EXPECT_LT(worst_s, 1e-13);
}
