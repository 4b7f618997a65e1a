// The free-surface step across MPI ranks (MPI builds only): the 3D dam break of DamBreak with the
// column over half the tank's length (column_x = 0.5, so that the surge crosses the slab ends),
// split into slabs along x. Runs a warm-up of --warm steps, then times --steps steps and prints:
// the ranks and threads, the slowest rank's wall time per step and ns per cell-step, the pressure
// iterations per step, rank 0's time per phase, and each rank's traffic per step (messages,
// collective calls, bytes sent). The step is the same bits on any number of ranks
// (tests/mpi/test_dam_break.cpp), so the runs compare the same work.
// Usage: mpiexec -n R build/mpi/benchmarks/bench_mpi_dam_break [--cells-per-a N] [--nx N] [--warm N] [--steps N]
//          [--column-x F]
//   (default a/20, nx = 32: 32 x 240 x 88 = 675,840 cells; column_x 0.5: the water starts in the
//   west half, on rank 0 of 2, so the ranks' loads differ; 1: the column over the whole length)
#include "benchmarks/bench_common.hpp"
#include "benchmarks/bench_mpi.hpp"
#include "solver/surface/dam_break.hpp"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

using sl::bench::max_over_ranks;

}  // namespace

int main(int argc, char** argv) {
  sl::init_mpi_funneled(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  sl::DamBreakOptions opt;
  opt.cells_per_a = 20;
  opt.nx = 32;
  opt.column_x = 0.5;
  int warm = 20, steps = 40;
  for (int a = 1; a < argc; ++a) {
    auto next = [&](int& v) { v = std::max(1, std::atoi(argv[++a])); };
    if (!std::strcmp(argv[a], "--cells-per-a") && a + 1 < argc) next(opt.cells_per_a);
    else if (!std::strcmp(argv[a], "--nx") && a + 1 < argc) next(opt.nx);
    else if (!std::strcmp(argv[a], "--warm") && a + 1 < argc) next(warm);
    else if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) next(steps);
    else if (!std::strcmp(argv[a], "--column-x") && a + 1 < argc) opt.column_x = std::atof(argv[++a]);
    else {
      if (rank == 0)
        std::printf("usage: mpiexec -n R bench_mpi_dam_break [--cells-per-a N] [--nx N] [--warm N] [--steps N] [--column-x F]\n");
      MPI_Finalize();
      return 2;
    }
  }
  sl::DamBreak db(opt, MPI_COMM_WORLD);
  const sl::Grid& g = db.grid();
  const double cells = static_cast<double>(opt.nx) * g.ny() * g.nz();
  if (rank == 0) {
    std::printf("bench_mpi_dam_break: 3D dam break a/%d, %d x %d x %d = %.0f cells, the column over %.2f of the length\n",
                opt.cells_per_a, opt.nx, g.ny(), g.nz(), cells, opt.column_x);
    std::printf("machine: %s\n", sl::bench::machine_description().c_str());
    std::printf("ranks %d x OpenMP threads %d; slabs of", size, omp_get_max_threads());
    const auto& b = db.comm().bounds();
    for (int r = 0; r < size; ++r) std::printf(" %d", b[static_cast<std::size_t>(r) + 1] - b[static_cast<std::size_t>(r)]);
    std::printf(" x planes\n");
  }
  for (int n = 0; n < warm; ++n) db.step();
  const auto phases0 = db.phase_seconds();
  long iterations = 0;
  MPI_Barrier(MPI_COMM_WORLD);
  db.comm().reset_traffic();
  const double t0 = sl::bench::wall_seconds();
  for (int n = 0; n < steps; ++n) iterations += db.step().iterations;
  const double wall = max_over_ranks(sl::bench::wall_seconds() - t0);
  const sl::Comm::Traffic tr = db.comm().traffic();
  if (rank == 0) {
    std::printf("%d steps from t = %.4f s: %.4f s per step (slowest rank), %.0f ns per cell-step, %.1f pressure iterations per step\n",
                steps, db.time(), wall / steps, wall / steps / cells * 1e9, static_cast<double>(iterations) / steps);
    std::printf("rank 0 per phase (s per step):");
    const auto& ph = db.phase_seconds();
    for (std::size_t q = 0; q < ph.size(); ++q)
      std::printf(" %s %.4f", sl::free_surface_phase_name(static_cast<sl::FreeSurfacePhase>(q)), (ph[q] - phases0[q]) / steps);
    std::printf("\n");
  }
  for (int r = 0; r < size; ++r) {
    if (r == rank)
      std::printf("  rank %d: %.1f messages, %.1f collectives, %.1f kB sent per step\n", rank,
                  static_cast<double>(tr.messages) / steps, static_cast<double>(tr.collectives) / steps,
                  static_cast<double>(tr.bytes) * 1e-3 / steps);
    std::fflush(stdout);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  MPI_Finalize();
  return 0;
}
