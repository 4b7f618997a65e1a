// Cost of the apertures F_b, A_x, A_y, A_z (thesis 3.2.1) for the Appendix A canal (case 2a) and
// the box hull heeled in the water: full compute_apertures, and the per-step ApertureBuilder
// update of a moving hull on top of the cached canal, on 2D and 3D grids, 1 and 2 threads.
#include <omp.h>

#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include "benchmarks/bench_common.hpp"
#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "solver/apertures.hpp"
#include "solver/apertures_builder.hpp"

using namespace sl;
using namespace sl::geo;

namespace {

struct Case {
  const char* name;
  int nx, ny, nz;
  double x_lo, x_hi;
};

// Domain of the default case (config/schema.cpp): y from min(-b_lk, Y0 - b_v), z from the bottom.
constexpr double kYlo = -0.47, kYhi = 1.5, kZlo = -0.246, kZhi = 0.338;

void pose(double t, Vec3& x, Quat& q) {
  x = Vec3(0.0, 0.1 + 0.5 * t, 0.05 - 0.1 * t);
  q = Quat(Eigen::AngleAxisd(0.3 - 0.4 * t, Vec3::UnitX()));
}

void run(const Case& c, int threads) {
  omp_set_num_threads(threads);
  const Grid g(Axis::uniform(c.nx, c.x_lo, c.x_hi), Axis::uniform(c.ny, kYlo, kYhi), Axis::uniform(c.nz, kZlo, kZhi));
  const Comm comm(g);
  CanalParams cp;
  cp.x_lo = c.x_lo - 1.0;
  cp.x_hi = c.x_hi + 1.0;
  const Canal canal(cp);
  const BoxHull hull(BoxHullParams{});
  std::vector<ConvexPiece> stat;
  canal.pieces(stat);

  // Full compute (canal + hull), best of 3.
  double full = 1e300, full_cpu = 0.0;
  Apertures ap(g);
  for (int r = 0; r < 3; ++r) {
    Vec3 x;
    Quat q;
    pose(0.3, x, q);
    std::vector<ConvexPiece> all = stat;
    hull.pieces_at(x, q, all);
    const double t0 = bench::wall_seconds();
    const std::clock_t c0 = std::clock();
    compute_apertures(g, comm, all, ap);
    if (bench::wall_seconds() - t0 < full) {
      full = bench::wall_seconds() - t0;
      full_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    }
  }
  // Builder: static cache once, then a moving hull (20 steps along a launch-like path).
  const double t0 = bench::wall_seconds();
  ApertureBuilder builder(g, comm, stat);
  const double t_static = bench::wall_seconds() - t0;
  const int steps = 20;
  double t_upd = 0.0;
  std::size_t cells = 0;
  for (int s = 0; s < steps; ++s) {
    Vec3 x;
    Quat q;
    pose(s / double(steps - 1), x, q);
    std::vector<ConvexPiece> mv;
    hull.pieces_at(x, q, mv);
    const double t1 = bench::wall_seconds();
    builder.update(mv);
    t_upd += bench::wall_seconds() - t1;
    cells += builder.last_recomputed_cells();
  }
  std::printf("%-3s %3dx%4dx%3d %7zu cells  threads %d  full %8.4f s (CPU %8.4f s, %6.3f us/cell)  static cache %8.4f s"
              "  update %8.5f s (%zu cells/update)\n",
              c.name, c.nx, c.ny, c.nz, g.cells(), threads, full, full_cpu, 1e6 * full / double(g.cells()), t_static,
              t_upd / steps, cells / steps);
}

}  // namespace

// Per-call cost of clipped_volume on a unit cell cut by 1 plane (closed-form fast path) and by
// 2 and 3 planes (general polyhedron clip), and of clipped_area by 1 plane.
void micro() {
  std::mt19937 rng(1);
  std::normal_distribution<double> nd;
  const Aabb cell{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  for (int np : {1, 2, 3}) {
    std::vector<ConvexPiece> ps(1000);
    for (auto& p : ps) {
      for (int k = 0; k < np; ++k) {
        const Vec3 n = Vec3(nd(rng), nd(rng), nd(rng)).normalized();
        p.planes.push_back({n, n.dot(Vec3::Constant(0.5)) + 0.2 * nd(rng)});
      }
      p.bounds = Aabb{Vec3::Constant(-10), Vec3::Constant(10)};
    }
    double sum = 0.0;
    const int reps = 200;
    // Single-threaded: CPU time, robust to other processes on the machine.
    const std::clock_t t0 = std::clock();
    for (int r = 0; r < reps; ++r)
      for (const auto& p : ps) sum += clipped_volume(cell, p);
    const double t = double(std::clock() - t0) / CLOCKS_PER_SEC / (reps * double(ps.size()));
    double suma = 0.0;
    const std::clock_t t1 = std::clock();
    for (int r = 0; r < reps; ++r)
      for (const auto& p : ps) suma += clipped_area(2, Aabb{Vec3(0, 0, 0.5), Vec3(1, 1, 0.5)}, p);
    const double ta = double(std::clock() - t1) / CLOCKS_PER_SEC / (reps * double(ps.size()));
    std::printf("clipped_volume, %d random plane(s): %7.3f us/call; clipped_area: %7.3f us/call (CPU; checksum %.6f)\n", np,
                1e6 * t, 1e6 * ta, (sum + suma) / (reps * 1000.0));
  }
}

int main() {
  std::printf("bench_apertures: %s\n", bench::machine_description().c_str());
  std::printf("(wall-clock seconds; the CPU column is process CPU time, which shows oversubscription)\n");
  micro();
  const Case cases[] = {{"2D", 1, 200, 100, -0.5, 0.5}, {"3D", 64, 128, 64, -4.25, 4.25}};
  for (const auto& c : cases)
    for (int th : {1, 2}) run(c, th);
  return 0;
}
