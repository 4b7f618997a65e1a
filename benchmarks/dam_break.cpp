// Benchmark and validation runner of the free-surface solver on the Martin & Moyce (1952) dam
// break (tank 12a × 4.4a, column a × 2a, CFL 0.5): time per step, steps, wall time, cells/s and
// peak memory (VmHWM) at a/10, a/20, a/40 with 1 and 2 OpenMP threads, to t = 0.3 s; also the
// process CPU time and the mean pressure iterations per step.
// Usage:
//   bench_dam_break [t_end=0.3] [solver=mgpcg] [reps=3] [cells_per_a ...=10 20 40]
//                                                       the benchmark table (best of reps)
//   bench_dam_break front <cells_per_a> <T_end> <out.csv> [solver] [nx]
//                                                       the front series Z(T) (validation)
//   bench_dam_break memory <cells_per_a> <nx> <steps>   peak memory per cell (nx > 1: 3D)
//   front mode, for studies: SL_THETA_MIN (ghost-fluid θ clamp), SL_FREE_SLIP=1 (free-slip
//   walls), SL_REL_TOL (pressure tolerance) override the DamBreakOptions defaults.
// Measured 2026-12-13 late evening (AMD EPYC VM, 2 vCPUs, nothing else running; mgpcg 1e-10;
// to t = 0.3 s; best of 3, 1 and 2 threads alternating; the VM has fast and slow phases of
// minutes (host memory contention), hence the spread of the single runs):
//   grid  cells  steps  wall s 1 thr / 2 thr   single 2-thread runs   ns/cell-step 1 thr  iter  VmHWM
//   a/10   5280    175   0.44 / 0.46            0.47 0.46 0.46         471                 7.9   9.4 MB
//   a/20  21120    349   3.41 / 2.12            2.19 2.12 3.13         463                 8.5   19 MB
//   a/40  84480    694   27.4 / 18.4            22.7 18.4 19.4         468                 8.9   57 MB
// Per phase (a/20, 2 threads, s): solve 0.89, advect 0.44, extrapolate 0.16, momentum 0.14,
// operator 0.14, setup 0.13, correct 0.10, labels 0.06.
// 3D (front mode to T = 0.93 with nx = 8, 16, 32 at a/10, a/20, a/40: 42k, 338k, 2.7M cells),
// ns per cell-step 1 thread 430 / 410 / 409, 2 threads 403 / 312 / 282.
// Peak memory per cell (memory mode, 20 steps, 2 threads): 3D a/20 with nx = 8 / 32 / 64:
// 250 / 204 / 197 B (one ghost layer around 8 cells is 59 % more stored cells); 2D a/20 707 B
// (the x ghosts: 3 stored values per cell row).
#include <omp.h>

#include <time.h>

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benchmarks/bench_common.hpp"
#include "solver/surface/dam_break.hpp"

using namespace sl;

namespace {

// CPU time of the process (all threads), s: with the machine shared, wall time overstates the
// cost; cpu/threads is the wall time the run would take on idle cores.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int front_series(int n, double T_end, const std::string& path, const std::string& solver, int nx) {
  DamBreakOptions o;
  o.cells_per_a = n;
  o.pressure_solver = solver;
  o.nx = nx;
  if (const char* e = std::getenv("SL_THETA_MIN")) o.theta_min = std::atof(e);
  if (const char* e = std::getenv("SL_FREE_SLIP")) o.no_slip = std::atoi(e) == 0;
  if (const char* e = std::getenv("SL_REL_TOL")) o.rel_tol = std::atof(e);
  DamBreak db(o);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::perror(path.c_str());
    return 1;
  }
  std::fprintf(f, "# dam break a/%d, %s, nx=%d: T = t sqrt(2g/a), Z = front/a\nt,T,Z,Z_volume,volume_rel_err,min_Fs,max_excess,iterations\n",
               n, solver.c_str(), nx);
  const double V0 = db.initial_volume();
  DamBreakSample s = db.sample();
  double worst_vol = 0.0, worst_min = 0.0, worst_exc = -1.0;
  const double t0 = bench::wall_seconds();
  while (s.T < T_end) {
    s = db.step();
    const double ve = std::abs(s.volume - V0) / V0;
    worst_vol = std::max(worst_vol, ve);
    worst_min = std::min(worst_min, s.min_Fs);
    worst_exc = std::max(worst_exc, s.max_excess);
    std::fprintf(f, "%.9e,%.9e,%.12e,%.12e,%.3e,%.3e,%.3e,%d\n", s.t, s.T, s.Z, s.Z_volume, ve, s.min_Fs, s.max_excess,
                 s.iterations);
  }
  std::fclose(f);
  std::printf("a/%d: %d steps to T = %.3f in %.2f s; max volume error %.3e, min F_s %.3e, max F_s - F_b %.3e\n", n,
              db.steps(), s.T, bench::wall_seconds() - t0, worst_vol, worst_min, worst_exc);
  std::printf("phases (wall s):");
  for (int q = 0; q < static_cast<int>(FreeSurfacePhase::Count); ++q)
    std::printf(" %s %.2f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)), db.phase_seconds()[static_cast<std::size_t>(q)]);
  std::printf("\n");
  return 0;
}

// Peak memory per cell of a dam break with nx cells in x (3D when nx > 1): the process's VmHWM
// after `steps` steps minus its resident size before the case was built, over the cells.
int memory_per_cell(int n, int nx, int steps) {
  bench::reset_peak_rss();
  const double base = bench::peak_rss_bytes();
  DamBreakOptions o;
  o.cells_per_a = n;
  o.nx = nx;
  DamBreak db(o);
  const double built = bench::peak_rss_bytes();
  for (int s = 0; s < steps; ++s) db.step();
  const double peak = bench::peak_rss_bytes();
  const Grid& g = db.grid();
  const double cells = static_cast<double>(g.cells());
  std::printf("%s\n", bench::machine_description().c_str());
  std::printf("dam break a/%d, %d x %d x %d = %.0f cells (%.0f stored with ghosts), %d steps: VmHWM %.1f MB, "
              "before the case %.1f MB, after construction %.1f MB\n",
              n, g.nx(), g.ny(), g.nz(), cells, static_cast<double>(g.size()), steps, peak / 1048576.0, base / 1048576.0,
              built / 1048576.0);
  std::printf("peak memory per cell: %.0f B (whole process %.0f B)\n", (peak - base) / cells, peak / cells);
  return 0;
}

struct RunResult {
  double wall = 0, cpu = 0, cells = 0, rss = 0, iters = 0;
  int steps = 0;
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phases{};
};

RunResult run_once(int n, int threads, double t_end, const std::string& solver) {
  omp_set_num_threads(threads);
  bench::reset_peak_rss();
  DamBreakOptions o;
  o.cells_per_a = n;
  o.pressure_solver = solver;
  DamBreak db(o);
  RunResult r;
  r.cells = static_cast<double>(db.grid().cells());
  const double t0 = bench::wall_seconds(), c0 = cpu_seconds();
  long iters = 0;
  while (db.time() < t_end) iters += db.step().iterations;
  r.wall = bench::wall_seconds() - t0;
  r.cpu = cpu_seconds() - c0;
  r.steps = db.steps();
  r.iters = static_cast<double>(iters) / r.steps;
  r.rss = bench::peak_rss_bytes() / 1048576.0;
  r.phases = db.phase_seconds();
  return r;
}

// Each grid runs `reps` times with 1 and 2 threads alternating (a slow phase of the shared
// virtual machine then hits both); the row shows the fastest run, "all" lists every wall time.
void table(double t_end, const std::string& solver, int reps, const std::vector<int>& grids) {
  std::printf("%s\n", bench::machine_description().c_str());
  std::printf("dam break (Martin & Moyce), tank 12a x 4.4a, CFL 0.5, to t = %.2f s, pressure solver %s, best of %d\n", t_end,
              solver.c_str(), reps);
  std::printf("%8s %8s %8s %7s %10s %10s %10s %12s %12s %9s %8s  %s\n", "grid", "cells", "threads", "steps", "ms/step",
              "wall s", "cpu s", "cells/s", "ns/cell-step", "VmHWM MB", "iter", "all wall s");
  for (int n : grids) {
    std::vector<RunResult> res[3];
    for (int k = 0; k < reps; ++k)
      for (int threads : {1, 2}) res[threads].push_back(run_once(n, threads, t_end, solver));
    for (int threads : {1, 2}) {
      const auto& v = res[threads];
      const RunResult& r = *std::min_element(v.begin(), v.end(), [](const RunResult& a, const RunResult& b) { return a.wall < b.wall; });
      std::string all;
      for (const RunResult& x : v) {
        char b[32];
        std::snprintf(b, sizeof b, "%s%.2f", all.empty() ? "" : " ", x.wall);
        all += b;
      }
      std::printf("%8s %8.0f %8d %7d %10.3f %10.3f %10.3f %12.3e %12.1f %9.1f %8.2f  %s\n", ("a/" + std::to_string(n)).c_str(),
                  r.cells, threads, r.steps, 1e3 * r.wall / r.steps, r.wall, r.cpu, r.cells * r.steps / r.wall,
                  1e9 * r.wall / (r.cells * r.steps), r.rss, r.iters, all.c_str());
      std::string br;
      for (int q = 0; q < static_cast<int>(FreeSurfacePhase::Count); ++q) {
        char b[64];
        std::snprintf(b, sizeof b, " %s %.2f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)),
                      r.phases[static_cast<std::size_t>(q)]);
        br += b;
      }
      std::printf("%8s phases (wall s):%s\n", "", br.c_str());
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "front") {
    if (argc < 5) {
      std::fprintf(stderr, "usage: %s front <cells_per_a> <T_end> <out.csv> [solver] [nx]\n", argv[0]);
      return 2;
    }
    return front_series(std::atoi(argv[2]), std::atof(argv[3]), argv[4], argc > 5 ? argv[5] : "mgpcg",
                        argc > 6 ? std::atoi(argv[6]) : 1);
  }
  if (argc >= 2 && std::string(argv[1]) == "memory") {
    if (argc < 5) {
      std::fprintf(stderr, "usage: %s memory <cells_per_a> <nx> <steps>\n", argv[0]);
      return 2;
    }
    return memory_per_cell(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]));
  }
  std::vector<int> grids;
  for (int a = 4; a < argc; ++a) grids.push_back(std::atoi(argv[a]));
  if (grids.empty()) grids = {10, 20, 40};
  table(argc > 1 ? std::atof(argv[1]) : 0.3, argc > 2 ? argv[2] : "mgpcg", argc > 3 ? std::max(1, std::atoi(argv[3])) : 3, grids);
  return 0;
}
