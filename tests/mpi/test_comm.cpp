// Comm across MPI ranks: the slab decomposition, the halo exchange of every field location
// (with periodic wraps and their corners), and reductions bitwise equal to the serial whole grid.
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace sl::mpitest {
namespace {

Grid test_grid(bool px, bool py, bool pz) {
  // 13 stretched x cells: uneven slabs on 2, 3 and 4 ranks (7+6, 5+4+4, 4+3+3+3).
  return Grid(Axis::stretched(13, 0.0, 2.0, 1.07, px), Axis::uniform(9, -0.5, 0.4, py), Axis::stretched(7, 0.0, 0.7, 0.93, pz));
}

// Balanced, and aligned to 2^m planes where that costs no slab more than the plain balance's
// largest (or 10 % over the mean), so that the multigrid's levels stay slabs through m halvings.
TEST(MpiComm, SlabBoundsBalanceThePlanes) {
  EXPECT_EQ(slab_bounds(13, 4), (std::vector<int>{0, 4, 7, 10, 13}));  // pairs would leave a slab of 2 (< 3): plain
  EXPECT_EQ(slab_bounds(17, 4), (std::vector<int>{0, 4, 8, 12, 17}));  // 4-plane units, the last 5 <= the plain largest
  EXPECT_EQ(slab_bounds(13, 1), (std::vector<int>{0, 13}));
  EXPECT_EQ(slab_bounds(4, 4), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(slab_bounds(26, 4), (std::vector<int>{0, 7, 14, 20, 26}));  // pairs would give 8: plain
  EXPECT_EQ(slab_bounds(62, 2), (std::vector<int>{0, 32, 62}));         // 16-plane units
  EXPECT_EQ(slab_bounds(80, 2), (std::vector<int>{0, 40, 80}));
  EXPECT_EQ(slab_bounds(80, 3), (std::vector<int>{0, 28, 56, 80}));  // 4-plane units, 28 < 29.3
  EXPECT_EQ(slab_bounds(64, 3), (std::vector<int>{0, 22, 44, 64}));
  try {
    slab_bounds(1, 2);
    ADD_FAILURE() << "a 2D grid split over 2 ranks was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a 2D grid runs on one rank"), std::string::npos) << e.what();
  }
}

TEST(MpiComm, SlabAxisKeepsTheWholeAxisFacesInItsGhosts) {
  const Grid whole = test_grid(false, false, false);
  Slabs s(test_grid(false, false, false));
  const int x0 = s.x0(), n = s.local.nx();
  for (int i = -Grid::ng; i <= n + Grid::ng; ++i) EXPECT_EQ(s.local.x().face(i), whole.x().face(x0 + i)) << i;
  EXPECT_FALSE(s.local.x().periodic() && world_size() > 1);
}

// Owned cells hold code(global i, j, k); ghosts -1 before the exchange. After it, every ghost that
// is the image of a cell (x across slabs or wrapped, y and z wrapped, their corners) holds that
// cell's code; the other ghosts stay -1.
void check_exchange(bool px, bool py, bool pz, Where where) {
  Slabs s(test_grid(px, py, pz));
  const Grid& g = s.local;
  const int ng = Grid::ng, nx = g.nx(), ny = g.ny(), nz = g.nz(), NX = s.comm.nx_global(), x0 = s.x0();
  auto code = [](int gi, int j, int k) { return 10000.0 * gi + 100.0 * j + k + 0.5; };
  Field f(g, where, "f", -1.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) f(i, j, k) = code(i + x0, j, k);
  s.comm.exchange_ghosts(f);
  // The cell a (global) index images, or -1 when it is outside a non-periodic direction.
  auto image = [&](int gi, int j, int k) {
    auto wrap = [](int a, int n, bool p, bool& ok) {
      if (a >= 0 && a < n) return a;
      if (!p) ok = false;
      return (a % n + n) % n;
    };
    bool ok = true;
    gi = wrap(gi, NX, px, ok);
    j = wrap(j, ny, py, ok);
    k = wrap(k, nz, pz, ok);
    return ok ? code(gi, j, k) : -1.0;
  };
  int bad = 0;
  for (int k = -ng; k < nz + ng; ++k)
    for (int j = -ng; j < ny + ng; ++j)
      for (int i = -ng; i < nx + ng; ++i)
        if (f(i, j, k) != image(i + x0, j, k) && ++bad <= 5)
          ADD_FAILURE() << "rank " << world_rank() << " (" << i << ", " << j << ", " << k << "): " << f(i, j, k)
                        << " instead of " << image(i + x0, j, k);
  EXPECT_EQ(bad, 0);
}

TEST(MpiComm, ExchangeFillsSlabAndPeriodicGhosts) {
  for (Where w : {Where::Cell, Where::FaceX, Where::FaceY, Where::FaceZ}) {
    check_exchange(false, false, false, w);
    check_exchange(true, false, false, w);
    check_exchange(true, true, false, w);
    check_exchange(false, true, true, w);
    check_exchange(true, true, true, w);
  }
}

TEST(MpiComm, ExchangeOfLabelsAndFloats) {
  Slabs s(test_grid(true, false, false));
  LabelField a(s.local, Where::Cell, "a", 0);
  for (int k = 0; k < s.local.nz(); ++k)
    for (int j = 0; j < s.local.ny(); ++j)
      for (int i = 0; i < s.local.nx(); ++i) a(i, j, k) = static_cast<std::uint8_t>((i + s.x0()) % 200 + 1);
  s.comm.exchange_ghosts(a);
  const int NX = s.comm.nx_global();
  EXPECT_EQ(a(-1, 3, 2), static_cast<std::uint8_t>((s.x0() - 1 + NX) % NX % 200 + 1));
  EXPECT_EQ(a(s.local.nx(), 3, 2), static_cast<std::uint8_t>((s.x0() + s.local.nx()) % NX % 200 + 1));
}

// Sums of values that round differently in every order: the slabs' sum is bitwise the serial
// whole grid's, whatever the number of ranks.
TEST(MpiComm, SumCellsIsBitwiseTheSerialSum) {
  Slabs s(test_grid(false, false, false));
  auto fn = [](int gi, int j, int k) { return (hashed(gi, j, k, 11) - 0.3) / (1.0 + gi + 7 * j + 13 * k) * 1e3; };
  const double serial = s.whole_comm.sum_cells([&](int i, int j, int k) { return fn(i, j, k); });
  const int x0 = s.x0();
  const double split = s.comm.sum_cells([&](int i, int j, int k) { return fn(i + x0, j, k); });
  EXPECT_EQ(split, serial);
  const double mx = s.comm.max_cells([&](int i, int j, int k) { return fn(i + x0, j, k); });
  EXPECT_EQ(mx, s.whole_comm.max_cells([&](int i, int j, int k) { return fn(i, j, k); }));
  EXPECT_EQ(s.comm.min(static_cast<double>(world_rank())), 0.0);
  EXPECT_EQ(s.comm.max(static_cast<double>(world_rank())), static_cast<double>(world_size() - 1));
}

}  // namespace
}  // namespace sl::mpitest
