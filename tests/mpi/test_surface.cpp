// The free surface on x slabs: the geometric advection (below) and the PLIC reconstruction (thesis 3.2.1; height-function
// normals from 7-cell columns, Youngs' gradient elsewhere). The columns along x reach 3 cells
// beyond a slab's end into the neighbours' planes (Comm::exchange_band); every owned interface
// cell gets bitwise the serial whole grid's plane, and the method counts add up to the serial ones.
// The cell labels (relabel) and the face labels across the slab ends are the serial ones too.
#include "solver/apertures.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/flow/open_apertures.hpp"
#include "solver/surface/vof.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace sl::mpitest {
namespace {

// The fraction of cell (global i, j, k) below a wavy surface: an oblique front x = xs(y, z) (its
// columns run along x, and it crosses the slab ends) or a level z = zs(x, y) (columns along z),
// as the height fraction of the cell's centre column, with a little hashed noise in the
// interface cells so that Youngs' and the height functions both see uneven data.
double fraction(const Grid& g, int gi, int j, int k, bool front) {
  const double x = g.x().centre(gi), y = g.y().centre(j), z = g.z().centre(k);
  double lo, hi, s;
  if (front) {
    s = 0.6 + 0.6 * (y - 0.5) + 0.05 * std::sin(5.0 * y) * std::cos(3.0 * z);  // x 0.3 .. 0.9: across every slab end
    lo = g.x().face(gi);
    hi = g.x().face(gi + 1);
  } else {
    s = 0.41 + 0.07 * std::sin(4.0 * x + 1.0) * std::cos(3.0 * y);
    lo = g.z().face(k);
    hi = g.z().face(k + 1);
  }
  double c = std::clamp((s - lo) / (hi - lo), 0.0, 1.0);
  if (front) c = 1.0 - c;  // water on the high-x side
  if (c > 0.0 && c < 1.0) c = std::clamp(c + 0.02 * (hashed(gi, j, k, 31) - 0.5), 1e-3, 1.0 - 1e-3);
  return c;
}

Grid surface_grid(bool px) {
  return Grid(Axis::stretched(px ? 16 : 15, 0.0, 1.2, 1.03, px), Axis::uniform(10, 0.0, 1.0), Axis::stretched(12, 0.0, 0.9, 0.97));
}

// A block with a slanted top cut into the grid, so that the reconstruction meets closed and cut
// cells at the slab ends.
std::vector<geo::ConvexPiece> block() {
  geo::ConvexPiece b;
  const Vec3 lo(0.45, 0.2, 0.1), hi(0.75, 0.45, 0.5);
  b.planes = {{Vec3(-1, 0, 0), -lo.x()}, {Vec3(1, 0, 0), hi.x()}, {Vec3(0, -1, 0), -lo.y()},
              {Vec3(0, 1, 0), hi.y()},   {Vec3(0, 0, -1), -lo.z()}, {Vec3(0.3, 0.2, 1).normalized(), Vec3(0.3, 0.2, 1).normalized().dot(hi)}};
  b.bounds.lo = lo;
  b.bounds.hi = hi;
  return {b};
}

// The apertures of the whole grid and of the slab: the cut block, or an open box.
void apertures(const Slabs& s, bool cut, Apertures& aw, Apertures& al) {
  if (cut) {
    compute_apertures(s.whole, s.whole_comm, block(), aw);
    compute_apertures(s.local, s.comm, block(), al);
  } else {
    fill_open_box_apertures(s.whole, s.whole_comm, aw);
    fill_open_box_apertures(s.local, s.comm, al);
  }
}

void check_reconstruction(bool front, bool px, bool cut) {
  SCOPED_TRACE(std::string(front ? "front along x" : "level in z") + (px ? ", periodic x" : "") + (cut ? ", cut cells" : ""));
  Slabs s(surface_grid(px));
  Apertures aw(s.whole), al(s.local);
  apertures(s, cut, aw, al);
  Vof vw(s.whole), vl(s.local);
  auto fill = [&](const Grid& g, int x0, const Apertures& ap, Vof& v) {
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) v.Fs(i, j, k) = ap.Fb(i, j, k) * fraction(s.whole, i + x0, j, k, front);
  };
  fill(s.whole, 0, aw, vw);
  fill(s.local, s.x0(), al, vl);
  equivalent_fraction(s.whole, aw, vw);
  equivalent_fraction(s.local, al, vl);
  s.whole_comm.exchange_ghosts(vw.c);
  s.comm.exchange_ghosts(vl.c);
  reconstruct(s.whole, aw, vw, &s.whole_comm);
  reconstruct(s.local, al, vl, &s.comm);
  int differ = 0, planes = 0;
  for (int k = 0; k < s.local.nz(); ++k)
    for (int j = 0; j < s.local.ny(); ++j)
      for (int i = 0; i < s.local.nx(); ++i) {
        const int gi = i + s.x0();
        const bool has_l = vl.plane_id(i, j, k) >= 0, has_w = vw.plane_id(gi, j, k) >= 0;
        if (has_l != has_w) {
          if (++differ <= 3) ADD_FAILURE() << "cell (" << gi << ", " << j << ", " << k << "): plane " << has_l << " vs " << has_w;
          continue;
        }
        if (!has_l) continue;
        ++planes;
        const vof::PlicPlane a = vl.plane(i, j, k), b = vw.plane(gi, j, k);
        if (!(a.n[0] == b.n[0] && a.n[1] == b.n[1] && a.n[2] == b.n[2] && a.alpha == b.alpha) && ++differ <= 3)
          ADD_FAILURE() << "rank " << world_rank() << " cell (" << gi << ", " << j << ", " << k << "): normal (" << a.n[0]
                        << ", " << a.n[1] << ", " << a.n[2] << ") alpha " << a.alpha << " instead of (" << b.n[0] << ", "
                        << b.n[1] << ", " << b.n[2] << ") " << b.alpha;
      }
  EXPECT_EQ(differ, 0);
  // the ghost cells across the slab ends hold their owners' planes
  int ghost_planes = 0;
  for (int side = 0; side < 2 && world_size() > 1; ++side) {
    if (s.comm.domain_edge(0, side)) continue;
    const int i = side == 0 ? -1 : s.local.nx(), NXW = s.whole.nx();
    const int gi = (i + s.x0() + NXW) % NXW;
    for (int k = 0; k < s.local.nz(); ++k)
      for (int j = 0; j < s.local.ny(); ++j) {
        const bool has_l = vl.plane_id(i, j, k) >= 0, has_w = vw.plane_id(gi, j, k) >= 0;
        const vof::PlicPlane a = vl.plane(i, j, k), b = vw.plane(gi, j, k);
        ghost_planes += has_l ? 1 : 0;
        if ((has_l != has_w || !(a.n == b.n && a.alpha == b.alpha)) && ++differ <= 3)
          ADD_FAILURE() << "ghost cell (" << gi << ", " << j << ", " << k << "): plane " << has_l << " vs " << has_w;
      }
  }
  EXPECT_EQ(differ, 0);
  int all_ghost_planes = 0;
  MPI_Allreduce(&ghost_planes, &all_ghost_planes, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (world_size() > 1 && front) {
    EXPECT_GT(all_ghost_planes, 4);  // the front crosses the slab ends
  }
  // the E/S/F/X labels of the owned cells and the ghost planes, and the face labels of the owned
  // faces and the slab's west face
  relabel(s.whole, aw, vw, &s.whole_comm);
  relabel(s.local, al, vl, &s.comm);
  int label_differ = 0, surface = 0;
  const int NX = s.whole.nx();
  for (int k = 0; k < s.local.nz(); ++k)
    for (int j = 0; j < s.local.ny(); ++j)
      for (int i = -1; i <= s.local.nx(); ++i) {
        int gi = i + s.x0();
        if (px) gi = (gi + NX) % NX;
        if (gi < 0 || gi >= NX) continue;
        const bool ghost = i < 0 || i >= s.local.nx();  // an image of a neighbour's cell only across a slab end
        if (ghost && (world_size() == 1 || s.comm.domain_edge(0, i < 0 ? 0 : 1))) continue;
        if (vl.cell_label(i, j, k) != vw.cell_label(gi, j, k) && ++label_differ <= 3)
          ADD_FAILURE() << "label of cell (" << gi << ", " << j << ", " << k << "): " << int(vl.cell_label(i, j, k))
                        << " instead of " << int(vw.cell_label(gi, j, k));
        if (i < s.local.nx() && vw.cell_label(gi, j, k) == kCellS) ++surface;
        for (int d = 0; d < 3; ++d) {
          if (i == s.local.nx() || (i == -1 && d != 0)) continue;
          if (i == -1 && !px && gi < 0) continue;
          const int fj = j, fk = k;
          if (face_label(s.local, al, vl, d, i, fj, fk, &s.comm) != face_label(s.whole, aw, vw, d, i == -1 && px && s.x0() == 0 ? -1 : gi, fj, fk, &s.whole_comm) &&
              ++label_differ <= 3)
            ADD_FAILURE() << "face label (" << d << "; " << gi << ", " << j << ", " << k << ")";
        }
      }
  EXPECT_EQ(label_differ, 0);
  int surfaces = 0;
  MPI_Allreduce(&surface, &surfaces, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_GT(surfaces, 20);  // S cells, whose neighbours across the slab ends decide them
  int counts[3] = {planes, vl.stats.hf_normals, vl.stats.youngs_normals}, total[3] = {0, 0, 0};
  MPI_Allreduce(counts, total, 3, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(total[1], vw.stats.hf_normals);
  EXPECT_EQ(total[2], vw.stats.youngs_normals);
  EXPECT_EQ(total[0], vw.stats.hf_normals + vw.stats.youngs_normals);
  EXPECT_GT(vw.stats.hf_normals, 40);
  if (cut) {
    EXPECT_GT(vw.stats.youngs_normals, 5);  // the closed cells break columns: Youngs there
  }
  if (world_rank() == 0)
    std::printf("reconstruction (%s%s%s): %d planes, %d height-function and %d Youngs normals\n",
                front ? "front along x" : "level in z", px ? ", periodic x" : "", cut ? ", cut cells" : "", total[0],
                total[1], total[2]);
}

// Six advection steps (Weymouth & Yue's split sweeps, the x sweep's fluxes through the slab ends
// from the donor's rank) in a velocity field with hashed, divergent face values, so that the bounds
// are violated and redistributed (gathered onto rank 0) in most steps: F_s in every owned cell, the
// water volume and the redistribution counts are bitwise the serial whole grid's.
void check_advection(bool front, bool px, bool cut) {
  SCOPED_TRACE(std::string(front ? "front along x" : "level in z") + (px ? ", periodic x" : "") + (cut ? ", cut cells" : ""));
  Slabs s(surface_grid(px));
  Apertures aw(s.whole), al(s.local);
  apertures(s, cut, aw, al);
  const int NX = s.whole.nx();
  Vof vw(s.whole), vl(s.local);
  FlowState fw(s.whole), fl(s.local);
  auto fill = [&](const Grid& g, int x0, const Apertures& ap, Vof& v, FlowState& f) {
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) v.Fs(i, j, k) = ap.Fb(i, j, k) * fraction(s.whole, i + x0, j, k, front);
    // a swirl plus hashed noise of the same size: divergent, |u| dt / h below 1/2
    for (int k = -1; k <= g.nz(); ++k)
      for (int j = -1; j <= g.ny(); ++j)
        for (int i = -1; i <= g.nx(); ++i) {
          int gi = i + x0;
          if (px) gi = (gi + NX) % NX;
          const double y = s.whole.y().centre(j), z = s.whole.z().centre(k);
          f.u(i, j, k) = 0.3 * std::cos(3.0 * y) + 0.3 * (hashed(gi, j, k, 41) - 0.5);
          f.v(i, j, k) = 0.2 * std::sin(4.0 * z) + 0.3 * (hashed(gi, j, k, 42) - 0.5);
          f.w(i, j, k) = 0.2 * std::sin(5.0 * y) + 0.3 * (hashed(gi, j, k, 43) - 0.5);
        }
  };
  fill(s.whole, 0, aw, vw, fw);
  fill(s.local, s.x0(), al, vl, fl);
  for (Vof* v : {&vw, &vl}) v->pieces = nullptr;
  const double dt = 0.04;
  int redistributed = 0;
  for (int n = 0; n < 6; ++n) {
    SCOPED_TRACE("step " + std::to_string(n + 1));
    advect(s.whole, s.whole_comm, aw, fw.u, fw.v, fw.w, dt, vw);
    advect(s.local, s.comm, al, fl.u, fl.v, fl.w, dt, vl);
    int differ = 0;
    for (int k = 0; k < s.local.nz(); ++k)
      for (int j = 0; j < s.local.ny(); ++j)
        for (int i = 0; i < s.local.nx(); ++i)
          if (vl.Fs(i, j, k) != vw.Fs(i + s.x0(), j, k) && ++differ <= 3)
            ADD_FAILURE() << "rank " << world_rank() << " F_s(" << i + s.x0() << ", " << j << ", " << k
                          << ") = " << vl.Fs(i, j, k) << " instead of " << vw.Fs(i + s.x0(), j, k);
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(water_volume(s.local, s.comm, vl), water_volume(s.whole, s.whole_comm, vw));
    EXPECT_EQ(vl.stats.redistributed_cells, vw.stats.redistributed_cells);
    EXPECT_EQ(vl.stats.max_violation, vw.stats.max_violation);
    EXPECT_EQ(vl.stats.residual_violation, vw.stats.residual_violation);
    redistributed += vw.stats.redistributed_cells;
  }
  EXPECT_GT(redistributed, 10);  // the bounds were violated and repaired across the slab ends
  if (world_rank() == 0)
    std::printf("advection (%s%s%s): 6 steps, %d cells redistributed, volume %.17g m^3\n", front ? "front along x" : "level in z",
                px ? ", periodic x" : "", cut ? ", cut cells" : "", redistributed, water_volume(s.whole, s.whole_comm, vw));
}

TEST(MpiSurface, AdvectionIsBitwiseTheSerialAdvection) {
  check_advection(true, false, true);
  check_advection(true, true, false);
  check_advection(false, false, false);
}

TEST(MpiSurface, FrontAcrossSlabEndsReconstructsAsSerial) {
  check_reconstruction(true, false, false);
  check_reconstruction(true, false, true);
  check_reconstruction(true, true, false);
}

TEST(MpiSurface, LevelReconstructsAsSerial) {
  check_reconstruction(false, false, true);
  check_reconstruction(false, true, false);
}

}  // namespace
}  // namespace sl::mpitest
