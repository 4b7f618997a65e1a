// The moving solid's geometry on x slabs (thesis 3.2.1, DESIGN.md step 2): ApertureBuilder
// re-clips only the cells the previous and the new pose touch. A rotated box moves along x across
// every slab end, heaving and rolling, over a static talus; after each update, on 1 to 4 ranks,
// F_b, A_x, A_y, A_z and the geometry labels (ghosts included) are bitwise the serial whole
// grid's, the recomputed cells add up to the serial count, and the static face apertures at the
// slab ends are the serial ones.
#include "solver/apertures_builder.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sl::mpitest {
namespace {

using geo::ConvexPiece;

// A box of half sizes a about x0, rolled by phi about x and pitched by theta about y.
ConvexPiece box(const Vec3& x0, double phi, double theta) {
  const Mat3 R = (Eigen::AngleAxisd(phi, Vec3::UnitX()) * Eigen::AngleAxisd(theta, Vec3::UnitY())).toRotationMatrix();
  return rotated_box(x0, R, Vec3(0.17, 0.21, 0.09));
}

void check_moving(bool px) {
  SCOPED_TRACE(px ? "periodic x" : "walled x");
  Slabs s(Grid(Axis::stretched(px ? 16 : 15, 0.0, 1.5, 1.03, px), Axis::uniform(10, 0.0, 1.0), Axis::stretched(9, 0.0, 0.7, 0.98)));
  ApertureBuilder W(s.whole, s.whole_comm, {talus(0.5, 0.4)}), L(s.local, s.comm, {talus(0.5, 0.4)});
  long recomputed = 0;
  for (int n = 0; n <= 12; ++n) {
    SCOPED_TRACE("pose " + std::to_string(n));
    // along x from x = 0.15 to 1.35 (every slab end), heaving and rolling; the last pose outside
    const double t = n / 11.0;
    std::vector<ConvexPiece> moving;
    if (n < 12) moving.push_back(box(Vec3(0.15 + 1.2 * t, 0.55 + 0.05 * std::sin(5 * t), 0.35 - 0.1 * t), 0.3 * std::sin(4 * t), 0.1 * t));
    const Apertures& aw = W.update(moving);
    const Apertures& al = L.update(moving);
    EXPECT_EQ(differences(al.Fb, aw.Fb, s, "F_b"), 0);
    EXPECT_EQ(differences(al.Ax, aw.Ax, s, "A_x"), 0);
    EXPECT_EQ(differences(al.Ay, aw.Ay, s, "A_y"), 0);
    EXPECT_EQ(differences(al.Az, aw.Az, s, "A_z"), 0);
    EXPECT_EQ(differences(al.label, aw.label, s, "label"), 0);
    EXPECT_EQ(s.comm.sum_count(static_cast<long>(L.last_recomputed_cells())), static_cast<long>(W.last_recomputed_cells()));
    recomputed += static_cast<long>(W.last_recomputed_cells());
    if (::testing::Test::HasFailure()) break;
  }
  // the static face apertures across the west slab end (the neighbour's face n - 1)
  for (int k = 0; k < s.local.nz(); ++k)
    for (int j = 0; j < s.local.ny(); ++j) {
      const int gi = s.x0() - 1;
      const int wi = px ? (gi + s.whole.nx()) % s.whole.nx() : gi;
      EXPECT_EQ(L.static_face_aperture(0, {-1, j, k}), W.static_face_aperture(0, {wi, j, k})) << "face (" << gi << ", " << j << ", " << k << ")";
    }
  if (world_rank() == 0) std::printf("[ moving geometry ] %s: %ld cells re-clipped over 13 updates\n", px ? "periodic x" : "walled x", recomputed);
}

// An axis-aligned box with exact bounds, [lo, hi].
ConvexPiece aligned_box(const Vec3& lo, const Vec3& hi) {
  ConvexPiece b;
  for (int d = 0; d < 3; ++d) {
    Vec3 n = Vec3::Zero();
    n[d] = 1.0;
    b.planes.push_back({n, hi[d]});
    b.planes.push_back({-n, -lo[d]});
  }
  b.bounds.lo = lo;
  b.bounds.hi = hi;
  return b;
}

// A label across a slab end: the two planes east of rank 0's last are walled off (F_b < 1/2),
// so the label of the first of them is B exactly while its west neighbour, rank 0's last plane,
// is open. A box that closes that plane and ends short of the slab end turns it X, although the
// box touches none of rank 1's cells: rank 1 must relabel it (its reach extends beyond its end).
TEST(MpiMovingGeometry, ALabelAcrossTheSlabEndFollowsTheNeighboursCells) {
  Slabs s(Grid(Axis::stretched(15, 0.0, 1.5, 1.03), Axis::uniform(10, 0.0, 1.0), Axis::uniform(9, 0.0, 0.7)));
  const int b1 = s.bounds.size() > 2 ? s.bounds[1] : 8;  // the first plane of rank 1 (any plane on one rank)
  const Axis& X = s.whole.x();
  const ConvexPiece wall = aligned_box(Vec3(X.face(b1), -1.0, -1.0), Vec3(X.face(b1 + 2) - 0.1 * X.h(b1 + 1), 2.0, 2.0));
  ApertureBuilder W(s.whole, s.whole_comm, {wall}), L(s.local, s.comm, {wall});
  const ConvexPiece hull =
      aligned_box(Vec3(X.face(b1 - 1) + 0.05 * X.h(b1 - 1), 0.3, 0.2), Vec3(X.face(b1) - 0.01 * X.h(b1 - 1), 0.6, 0.5));
  int changed = 0;
  for (int n = 0; n < 3; ++n) {
    SCOPED_TRACE("pose " + std::to_string(n));
    const Apertures& aw = W.update(n == 1 ? std::vector<ConvexPiece>{hull} : std::vector<ConvexPiece>{});
    const Apertures& al = L.update(n == 1 ? std::vector<ConvexPiece>{hull} : std::vector<ConvexPiece>{});
    EXPECT_EQ(differences(al.Fb, aw.Fb, s, "F_b"), 0);
    EXPECT_EQ(differences(al.label, aw.label, s, "label"), 0);
    if (n == 1)
      for (int k = 0; k < s.whole.nz(); ++k)
        for (int j = 0; j < s.whole.ny(); ++j) changed += aw.label(b1, j, k) == kGeomX ? 1 : 0;
  }
  EXPECT_GT(changed, 0);  // the box did turn labels beyond the slab end X
}

TEST(MpiMovingGeometry, ReclippedAperturesAreBitwiseTheSerialOnes) { check_moving(false); }
TEST(MpiMovingGeometry, ReclippedAperturesAcrossThePeriodicWrapAreBitwiseTheSerialOnes) { check_moving(true); }

}  // namespace
}  // namespace sl::mpitest
