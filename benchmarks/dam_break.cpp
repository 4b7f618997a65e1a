// Benchmark and validation runner of the free-surface solver on the Martin & Moyce (1952) dam
// break (tank 12a × 4.4a, column a × 2a, CFL 0.5): time per step, steps, wall time, cells/s and
// peak memory (VmHWM) at a/10, a/20, a/40 with 1 and 2 OpenMP threads, to t = 0.3 s; also the
// process CPU time and the mean pressure iterations per step.
// Usage:
//   bench_dam_break [t_end=0.3] [solver=mgpcg]          the benchmark table
//   bench_dam_break front <cells_per_a> <T_end> <out.csv> [solver] [nx]
//                                                       the front series Z(T) (validation)
// Measured 2026-12-13 (AMD EPYC, 2 cores shared with ~6 other jobs, load ≈ 8, so wall times are
// 2–5× the CPU times; OMP_WAIT_POLICY=PASSIVE), mgpcg, to t = 0.3 s:
//   grid  cells  steps  cpu s (1 thr / 2 thr)  wall s (1 / 2)  cpu ns/cell-step (1 thr)  iter  VmHWM
//   a/10   5280    175   0.73 / 0.82            3.9 / 0.8       791                      7.9   15 MB
//   a/20  21120    349   6.8  / 8.8             33  / 18        925                      8.5   41 MB
//   a/40  84480    694   65.7 / 56.6            264 / 99        1121                     8.9   142 MB
#include <omp.h>

#include <time.h>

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
  if (std::getenv("SL_DEBUG_UMAX")) {
    const Grid& g = db.grid();
    const FreeSurfaceFlow& fl = db.flow();
    for (int d = 1; d < 3; ++d) {
      double m = 0; int jm = 0, km = 0;
      for (int k = 0; k < g.nz(); ++k) for (int j = 0; j < g.ny(); ++j) {
        const double q = std::abs(fl.state().vel(d)(0, j, k));
        if (q > m) { m = q; jm = j; km = k; }
      }
      std::printf("max |q_%d| = %.3f at j=%d k=%d mask=%d\n", d, m, jm, km, fl.wet_faces().at(d)(0, jm, km));
      for (int k = std::min(g.nz() - 1, km + 3); k >= std::max(0, km - 3); --k) {
        for (int j = std::max(0, jm - 4); j <= std::min(g.ny() - 1, jm + 4); ++j)
          std::printf(" %5.2f/%d/%6.2f", fl.vof().Fs(0, j, k), fl.pressure_cells()(0, j, k), fl.state().vel(d)(0, j, k));
        std::printf("\n");
      }
    }
  }
  std::printf("a/%d: %d steps to T = %.3f in %.2f s; max volume error %.3e, min F_s %.3e, max F_s - F_b %.3e\n", n,
              db.steps(), s.T, bench::wall_seconds() - t0, worst_vol, worst_min, worst_exc);
  std::printf("phases (wall s):");
  for (int q = 0; q < static_cast<int>(FreeSurfacePhase::Count); ++q)
    std::printf(" %s %.2f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)), db.phase_seconds()[static_cast<std::size_t>(q)]);
  std::printf("\n");
  return 0;
}

void table(double t_end, const std::string& solver) {
  std::printf("%s\n", bench::machine_description().c_str());
  std::printf("dam break (Martin & Moyce), tank 12a x 4.4a, CFL 0.5, to t = %.2f s, pressure solver %s\n", t_end,
              solver.c_str());
  std::printf("%8s %8s %8s %7s %10s %10s %10s %12s %12s %9s %8s\n", "grid", "cells", "threads", "steps", "ms/step",
              "wall s", "cpu s", "cells/s", "ns/cell-step", "VmHWM MB", "iter");
  for (int n : {10, 20, 40}) {
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      bench::reset_peak_rss();
      DamBreakOptions o;
      o.cells_per_a = n;
      o.pressure_solver = solver;
      DamBreak db(o);
      const double cells = static_cast<double>(db.grid().cells());
      const double t0 = bench::wall_seconds(), c0 = cpu_seconds();
      long iters = 0;
      while (db.time() < t_end) iters += db.step().iterations;
      const double wall = bench::wall_seconds() - t0, cpu = cpu_seconds() - c0;
      const int steps = db.steps();
      std::printf("%8s %8.0f %8d %7d %10.3f %10.3f %10.3f %12.3e %12.1f %9.1f %8.2f\n", ("a/" + std::to_string(n)).c_str(),
                  cells, threads, steps, 1e3 * wall / steps, wall, cpu, cells * steps / wall, 1e9 * wall / (cells * steps),
                  bench::peak_rss_bytes() / 1048576.0, static_cast<double>(iters) / steps);
      std::string br;
      for (int q = 0; q < static_cast<int>(FreeSurfacePhase::Count); ++q) {
        char b[64];
        std::snprintf(b, sizeof b, " %s %.2f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)),
                      db.phase_seconds()[static_cast<std::size_t>(q)]);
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
  table(argc > 1 ? std::atof(argv[1]) : 0.3, argc > 2 ? argv[2] : "mgpcg");
  return 0;
}
