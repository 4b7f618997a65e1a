// MG-PCG across MPI ranks (MPI builds only): the free-surface tank operator of bench_poisson
// (solver/pressure/test_problems) split into slabs along x, each rank its slab, solved from p = 0
// to the relative residual 1e-8. Prints per run: the ranks and threads, setup and solve time
// (best of --reps, the slowest rank's), iterations, the multigrid's levels and slab levels, and
// each rank's traffic per solve (point-to-point messages, collective calls, bytes sent) for the
// communication model. Every rank builds the whole problem and keeps its slab.
// Usage: mpiexec -n R build/mpi/benchmarks/bench_mpi_poisson [--grid NXxNYxNZ] [--reps N]
//   (default the 80x200x80 tank of bench_poisson: cells 0.06 x 0.005 x 0.005 m)
#include "benchmarks/bench_common.hpp"
#include "benchmarks/bench_mpi.hpp"
#include "solver/pressure/mgpcg.hpp"
#include "solver/pressure/test_problems.hpp"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

// This rank's slab of a whole operator: every field copied with its ghost planes (the whole
// operator's planes beyond the slab are the neighbours' cells).
struct SlabProblem {
  sl::Grid grid;
  sl::Comm comm;
  sl::PoissonOperator op;
  sl::Field rhs;
  SlabProblem(const sl::ptest::PoissonProblem& w, const std::vector<int>& bounds, int rank)
      : grid(sl::slab_grid(w.grid, bounds, rank)),
        comm(grid, MPI_COMM_WORLD, bounds, w.grid.x().periodic()),
        op(grid, comm),
        rhs(grid, sl::Where::Cell, "rhs") {
    const int x0 = bounds[static_cast<std::size_t>(rank)], ng = sl::Grid::ng;
    for (int k = -ng; k < grid.nz() + ng; ++k)
      for (int j = -ng; j < grid.ny() + ng; ++j)
        for (int i = -ng; i < grid.nx() + ng; ++i) {
          op.cx(i, j, k) = w.op.cx(i + x0, j, k);
          op.cy(i, j, k) = w.op.cy(i + x0, j, k);
          op.cz(i, j, k) = w.op.cz(i + x0, j, k);
          op.dirichlet(i, j, k) = w.op.dirichlet(i + x0, j, k);
          op.active(i, j, k) = w.op.active(i + x0, j, k);
          rhs(i, j, k) = w.rhs(i + x0, j, k);
        }
  }
};

using sl::bench::max_over_ranks;

}  // namespace

int main(int argc, char** argv) {
  sl::init_mpi_funneled(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int nx = 80, ny = 200, nz = 80, reps = 5;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--grid") && a + 1 < argc && std::sscanf(argv[a + 1], "%dx%dx%d", &nx, &ny, &nz) == 3) ++a;
    else if (!std::strcmp(argv[a], "--reps") && a + 1 < argc) reps = std::max(1, std::atoi(argv[++a]));
    else {
      if (rank == 0) std::printf("usage: mpiexec -n R bench_mpi_poisson [--grid NXxNYxNZ] [--reps N]\n");
      MPI_Finalize();
      return 2;
    }
  }
  // The tank of bench_poisson's 80x200x80 row: 4.8 x 1 x 0.4 m.
  auto whole = sl::ptest::make_tank_problem(nx, ny, nz, 4.8 / nx, 1.0 / ny, 0.4 / nz);
  const std::vector<int> bounds = sl::slab_bounds(nx, size);
  SlabProblem pr(*whole, bounds, rank);
  whole.reset();
  if (rank == 0) {
    std::printf("bench_mpi_poisson: MG-PCG on the %dx%dx%d free-surface tank, slabs along x\n", nx, ny, nz);
    std::printf("machine: %s\n", sl::bench::machine_description().c_str());
    std::printf("ranks %d x OpenMP threads %d; slabs of", size, omp_get_max_threads());
    for (int r = 0; r < size; ++r) std::printf(" %d", bounds[static_cast<std::size_t>(r) + 1] - bounds[static_cast<std::size_t>(r)]);
    std::printf(" x planes\n");
  }
  sl::MgPcg mg;
  sl::Field p(pr.grid, sl::Where::Cell, "p");
  mg.setup(pr.op);  // the first setup allocates; the timed ones reuse (the per-step cost)
  const sl::SolverOptions opt{1e-8, 1000};
  double best = 1e300, best_setup = 0, best_solve = 0;
  sl::SolveStats st;
  sl::Comm::Traffic tr;
  for (int r = 0; r < reps; ++r) {
    p.fill(0.0);
    MPI_Barrier(MPI_COMM_WORLD);
    const double t0 = sl::bench::wall_seconds();
    mg.setup(pr.op);
    const double t1 = sl::bench::wall_seconds();
    pr.comm.reset_traffic();
    st = mg.solve(pr.op, pr.rhs, p, opt);
    const double t2 = sl::bench::wall_seconds();
    tr = pr.comm.traffic();
    const double setup = max_over_ranks(t1 - t0), solve = max_over_ranks(t2 - t1);
    if (setup + solve < best) best = setup + solve, best_setup = setup, best_solve = solve;
  }
  const double cells = static_cast<double>(nx) * ny * nz;
  if (rank == 0)
    std::printf("setup %.4f s, solve %.4f s (best of %d, slowest rank), %d iterations, residual %.2e, %.3g cells/s; "
                "%d levels, %d of them slabs\n",
                best_setup, best_solve, reps, st.iterations, st.residual, cells / (best_setup + best_solve), mg.levels(),
                mg.slab_levels());
  // each rank's traffic in the last solve, printed in rank order
  for (int r = 0; r < size; ++r) {
    if (r == rank)
      std::printf("  rank %d: %zu messages, %zu collectives, %.3f MB sent per solve (%.1f messages, %.1f collectives, %.1f kB per iteration)\n",
                  rank, tr.messages, tr.collectives, static_cast<double>(tr.bytes) * 1e-6,
                  static_cast<double>(tr.messages) / std::max(1, st.iterations),
                  static_cast<double>(tr.collectives) / std::max(1, st.iterations),
                  static_cast<double>(tr.bytes) * 1e-3 / std::max(1, st.iterations));
    std::fflush(stdout);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  MPI_Finalize();
  return 0;
}
