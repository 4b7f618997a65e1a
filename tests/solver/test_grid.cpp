// Grid, axes and the serial communicator: face positions, stretching, ghost layout, periodic
// exchange and slab-ordered reductions.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/comm.hpp"
#include "solver/grid.hpp"

using namespace sl;

TEST(Axis, UniformAndStretched) {
  const Axis a = Axis::uniform(10, -1.0, 2.0);
  EXPECT_DOUBLE_EQ(a.face(0), -1.0);
  EXPECT_DOUBLE_EQ(a.face(10), 2.0);
  EXPECT_NEAR(a.h(3), 0.3, 1e-15);
  EXPECT_NEAR(a.h(-1), a.h(0), 1e-15);  // mirrored ghost spacing
  const Axis s = Axis::stretched(8, 0.0, 1.0, 1.2);
  double sum = 0;
  for (int i = 0; i < 8; ++i) sum += s.h(i);
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_NEAR(s.h(5) / s.h(4), 1.2, 1e-12);
  EXPECT_EQ(s.locate(0.999), 7);
  EXPECT_EQ(s.locate(-3.0), 0);
  EXPECT_THROW(Axis::uniform(0, 0, 1), std::invalid_argument);
}

TEST(Comm, PeriodicExchangeAndOrderedSum) {
  Grid g(Axis::uniform(1, 0, 1), Axis::uniform(6, 0, 1, true), Axis::uniform(5, 0, 1));
  Comm comm(g);
  Field f(g, Where::Cell, "f");
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 6; ++j) f(0, j, k) = 10 * j + k;
  comm.exchange_ghosts(f);
  for (int gj = 1; gj <= Grid::ng; ++gj) {  // every ghost layer is the periodic image
    EXPECT_EQ(f(0, -gj, 2), f(0, 6 - gj, 2));
    EXPECT_EQ(f(0, 5 + gj, 3), f(0, gj - 1, 3));
  }
  EXPECT_NE(f(0, -1, 2), 0.0);
  const double s = comm.sum_cells([&](int i, int j, int k) { return f(i, j, k); });
  EXPECT_DOUBLE_EQ(s, 5 * 10 * 15 + 6 * 10);  // Σ_j Σ_k (10 j + k)
  EXPECT_EQ(g.cells(), 30u);
  EXPECT_TRUE(g.is_2d());
}
