// Test fixtures for the MPI tests: the whole grid of a problem and this rank's slab of it
// (Comm's slab decomposition over MPI_COMM_WORLD), and values hashed from a cell's global index,
// so that a rank and the serial whole grid fill the same cells with the same numbers.
#pragma once
#include "geometry/convex.hpp"
#include "solver/comm.hpp"
#include "solver/pressure/poisson_operator.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>

#include <cstdint>
#include <vector>

namespace sl::mpitest {

inline int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// A number in [0, 1) from (global i, j, k, salt): splitmix64 of the packed key.
inline double hashed(int i, int j, int k, unsigned salt) {
  std::uint64_t z = (static_cast<std::uint64_t>(i + 4096) << 40) ^ (static_cast<std::uint64_t>(j + 4096) << 20) ^
                    static_cast<std::uint64_t>(k + 4096) ^ (static_cast<std::uint64_t>(salt) << 58);
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// The whole grid, a serial Comm on it, and this rank's slab with the MPI Comm.
struct Slabs {
  Grid whole;
  Comm whole_comm;
  std::vector<int> bounds;
  Grid local;
  Comm comm;
  explicit Slabs(Grid w)
      : whole(std::move(w)),
        whole_comm(whole),
        bounds(slab_bounds(whole.nx(), world_size())),
        local(slab_grid(whole, bounds, world_rank())),
        comm(local, MPI_COMM_WORLD, bounds, whole.x().periodic()) {}
  Slabs(const Slabs&) = delete;
  Slabs& operator=(const Slabs&) = delete;
  int x0() const { return comm.x_offset(); }
};

// Random cut-cell pressure operator (3.18) from hashed global indices, assembled on the cells and
// the +x, +y, +z faces a process owns (the others come from Comm::exchange_ghosts in finalize):
// apertures in [0.05, 1] times face area over centre distance, inactive cells with probability
// `inactive`, ghost-fluid Dirichlet coefficients (θ in [0.05, 1]) with probability `dirichlet`,
// the right-hand side in [-1, 1] on the active cells.
struct RandomOperator {
  double inactive = 0.0;
  double dirichlet = 0.05;
  void assemble(PoissonOperator& A, Field& rhs, int x0) const {
    const Grid& g = *A.grid;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const int gi = i + x0;
          const bool act = hashed(gi, j, k, 1) >= inactive;
          A.active(i, j, k) = act ? 1 : 0;
          const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
          A.cx(i, j, k) = (0.05 + 0.95 * hashed(gi, j, k, 2)) * hy * hz / g.x().dc(i);
          A.cy(i, j, k) = (0.05 + 0.95 * hashed(gi, j, k, 3)) * hx * hz / g.y().dc(j);
          A.cz(i, j, k) = (0.05 + 0.95 * hashed(gi, j, k, 4)) * hx * hy / g.z().dc(k);
          A.dirichlet(i, j, k) =
              hashed(gi, j, k, 5) < dirichlet ? hx * hy / hz / (0.05 + 0.95 * hashed(gi, j, k, 6)) : 0.0;
          rhs(i, j, k) = act ? 2.0 * hashed(gi, j, k, 7) - 1.0 : 0.0;
        }
    A.finalize();
  }
};

// A talus along x near y = 0: the slope of angle th up to y = y1 (its top at z = y1 tan th).
inline geo::ConvexPiece talus(double th, double y1) {
  geo::ConvexPiece t;
  const double s = std::sin(th), c = std::cos(th);
  t.planes = {{Vec3(0, s, c), y1 * s}, {Vec3(0, -1, 0), 1.0}, {Vec3(0, 0, -1), 1.0}, {Vec3(-1, 0, 0), 1.0},
              {Vec3(1, 0, 0), 3.0}};
  t.bounds.lo = Vec3(-1, -1, -1);
  t.bounds.hi = Vec3(3, y1 + 1, y1 * std::tan(th) + 1);
  return t;
}

// A box of half sizes a about x0, its axes the columns of R (bounds: the sphere about it).
inline geo::ConvexPiece rotated_box(const Vec3& x0, const Mat3& R, const Vec3& a) {
  geo::ConvexPiece b;
  for (int d = 0; d < 3; ++d)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const Vec3 n = sgn * R.col(d);
      b.planes.push_back({n, n.dot(x0) + a[d]});
    }
  b.bounds.lo = x0 - Vec3::Constant(a.norm());
  b.bounds.hi = x0 + Vec3::Constant(a.norm());
  return b;
}

// Every stored value of a rank's field (ghosts included) against the whole grid's field at the
// global index (x0: the rank's first global plane); x ghosts across a periodic wrap against their
// image. Returns the number that differ (the first three reported as failures). ghosts = false:
// the owned values only (fields whose ghosts the serial step does not keep current, such as F_s).
template <class T>
int differences(const BasicField<T>& local, const BasicField<T>& whole, int x0, const char* what, bool ghosts = true) {
  const Grid& g = local.grid();
  const Grid& w = whole.grid();
  const int ng = ghosts ? Grid::ng : 0, NX = w.nx();
  int differ = 0;
  for (int k = -ng; k < g.nz() + ng; ++k)
    for (int j = -ng; j < g.ny() + ng; ++j)
      for (int i = -ng; i < g.nx() + ng; ++i) {
        int gi = i + x0;
        if (w.x().periodic()) gi = (gi + NX) % NX;
        if (gi < -ng || gi >= NX + ng) continue;
        const T a = local(i, j, k), b = whole(gi, j, k);
        if (!(a == b) && !(std::isnan(static_cast<double>(a)) && std::isnan(static_cast<double>(b))) && ++differ <= 3)
          ADD_FAILURE() << what << " on rank " << world_rank() << " at (" << i + x0 << ", " << j << ", " << k
                        << "): " << +a << " instead of " << +b;  // (+: a label as a number)
      }
  return differ;
}
template <class T>
int differences(const BasicField<T>& local, const BasicField<T>& whole, const Slabs& s, const char* what, bool ghosts = true) {
  return differences(local, whole, s.x0(), what, ghosts);
}

}  // namespace sl::mpitest
