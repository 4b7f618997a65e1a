// Pressure Poisson (3.18) solver benchmark: SOR (thesis 3.2.3), MG-PCG, CHOLMOD and (when built
// with libhypre-dev) hypre's PFMG-preconditioned PCG on the same free-surface tank operators
// (solver/pressure/test_problems), the same rhs and relative tolerance; STREAM-like triad
// bandwidth and the fraction of it one multigrid cycle reaches; MG-PCG thread scaling at 128³.
#include "benchmarks/bench_common.hpp"
#include "solver/pressure/cholmod_solver.hpp"
#include "solver/pressure/mgpcg.hpp"
#include "solver/pressure/sor.hpp"
#include "solver/pressure/test_problems.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#ifdef SIDELAUNCH_HAVE_HYPRE
#define OMPI_SKIP_MPICXX 1  // C bindings only (hypre is linked against MPI::MPI_C)
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_struct_ls.h>
#include <mpi.h>
#endif

namespace {

using sl::bench::wall_seconds;

// CPU time of the process (all threads). On a shared, oversubscribed machine the wall clock of
// a one-thread run includes time the process waited for a core; its CPU time does not.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  char buf[128] = "?";
  if (f) {
    if (!std::fgets(buf, sizeof buf, f)) buf[0] = 0;
    std::fclose(f);
  }
  std::string s(buf);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Triad a = b + s c over three arrays of n doubles (24 bytes per element, STREAM's count, no
// write-allocate); best of `reps`.
double triad_bandwidth(int threads, double* cpu_bw = nullptr, std::size_t n = std::size_t{1} << 23, int reps = 6) {
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;  // first touch
  double best = 1e300, best_cpu = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double s = 0.5 + r;
    const double t0 = wall_seconds(), c0 = cpu_seconds();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    best = std::min(best, wall_seconds() - t0);
    best_cpu = std::min(best_cpu, (cpu_seconds() - c0) / threads);
  }
  if (cpu_bw) *cpu_bw = 24.0 * static_cast<double>(n) / best_cpu;
  omp_set_num_threads(saved);
  volatile double sink = a[n / 2];
  (void)sink;
  return 24.0 * static_cast<double>(n) / best;
}

struct GridCase {
  int nx, ny, nz;
  double hx, hy, hz;
  const char* label;
};

struct Row {
  std::string grid, solver;
  int iterations = -1;
  double setup = 0, solve = 0, residual = 0, cells = 0;
  std::string note;
};

std::vector<Row> rows;
constexpr int kReps = 3;  // MG-PCG and hypre rows: best of kReps (setup + solve)

void print_row(const Row& r) {
  if (r.iterations < 0) {
    std::printf("%-14s %-14s %s\n", r.grid.c_str(), r.solver.c_str(), r.note.c_str());
  } else {
    std::printf("%-14s %-14s %6d %9.3f %9.3f %10.3e %10.2e  %s\n", r.grid.c_str(), r.solver.c_str(), r.iterations, r.setup,
                r.solve, r.cells / r.solve, r.residual, r.note.c_str());
  }
  std::fflush(stdout);
}

#ifdef SIDELAUNCH_HAVE_HYPRE
// hypre Struct PCG + PFMG (Galerkin RAP, symmetric red-black GS 1/1, one V-cycle per
// application) on the same operator; inactive cells become identity rows with zero rhs.
Row run_hypre(sl::ptest::PoissonProblem& pr, double tol, const std::string& label) {
  const sl::Grid& g = pr.grid;
  const sl::PoissonOperator& A = pr.op;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::size_t N = g.cells();
  Row row{label, "hypre-pfmg-pcg", -1, 0, 0, 0, 0, ""};
  row.cells = static_cast<double>(N);
  const double t0 = wall_seconds();
  HYPRE_StructGrid grid;
  HYPRE_StructGridCreate(MPI_COMM_WORLD, 3, &grid);
  int lo[3] = {0, 0, 0}, hi[3] = {nx - 1, ny - 1, nz - 1};
  HYPRE_StructGridSetExtents(grid, lo, hi);
  HYPRE_StructGridAssemble(grid);
  HYPRE_StructStencil st;
  HYPRE_StructStencilCreate(3, 7, &st);
  int off[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (int e = 0; e < 7; ++e) HYPRE_StructStencilSetElement(st, e, off[e]);
  HYPRE_StructMatrix M;
  HYPRE_StructMatrixCreate(MPI_COMM_WORLD, grid, st, &M);
  HYPRE_StructMatrixInitialize(M);
  std::vector<double> vals(7 * N), bv(N), xv(N, 0.0);
  std::size_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++n) {
        double* v = &vals[7 * n];
        if (!A.active(i, j, k)) {
          v[0] = 1.0;
          for (int e = 1; e < 7; ++e) v[e] = 0.0;
          bv[n] = 0.0;
          continue;
        }
        v[0] = A.diag(i, j, k);
        v[1] = -A.cx(i - 1, j, k), v[2] = -A.cx(i, j, k), v[3] = -A.cy(i, j - 1, k), v[4] = -A.cy(i, j, k);
        v[5] = -A.cz(i, j, k - 1), v[6] = -A.cz(i, j, k);
        if (v[0] == 0.0) v[0] = 1.0;  // isolated cell
        bv[n] = pr.rhs(i, j, k);
        xv[n] = 0.0;
      }
  int entries[7] = {0, 1, 2, 3, 4, 5, 6};
  HYPRE_StructMatrixSetBoxValues(M, lo, hi, 7, entries, vals.data());
  HYPRE_StructMatrixAssemble(M);
  HYPRE_StructVector b, x;
  HYPRE_StructVectorCreate(MPI_COMM_WORLD, grid, &b);
  HYPRE_StructVectorCreate(MPI_COMM_WORLD, grid, &x);
  HYPRE_StructVectorInitialize(b);
  HYPRE_StructVectorInitialize(x);
  HYPRE_StructVectorSetBoxValues(b, lo, hi, bv.data());
  HYPRE_StructVectorSetBoxValues(x, lo, hi, xv.data());
  HYPRE_StructVectorAssemble(b);
  HYPRE_StructVectorAssemble(x);
  HYPRE_StructSolver solver, pre;
  HYPRE_StructPCGCreate(MPI_COMM_WORLD, &solver);
  HYPRE_StructPCGSetTol(solver, tol);
  HYPRE_StructPCGSetTwoNorm(solver, 1);
  HYPRE_StructPCGSetRelChange(solver, 0);
  HYPRE_StructPCGSetMaxIter(solver, 500);
  HYPRE_StructPFMGCreate(MPI_COMM_WORLD, &pre);
  HYPRE_StructPFMGSetMaxIter(pre, 1);
  HYPRE_StructPFMGSetTol(pre, 0.0);
  HYPRE_StructPFMGSetZeroGuess(pre);
  HYPRE_StructPFMGSetRAPType(pre, 0);
  HYPRE_StructPFMGSetRelaxType(pre, 2);
  HYPRE_StructPFMGSetNumPreRelax(pre, 1);
  HYPRE_StructPFMGSetNumPostRelax(pre, 1);
  HYPRE_StructPFMGSetSkipRelax(pre, 0);
  HYPRE_StructPCGSetPrecond(solver, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pre);
  const double t1 = wall_seconds();
  HYPRE_StructPCGSetup(solver, M, b, x);
  const double t2 = wall_seconds(), c2 = cpu_seconds();
  HYPRE_StructPCGSolve(solver, M, b, x);
  const double t3 = wall_seconds(), c3 = cpu_seconds();
  int its = 0;
  HYPRE_StructPCGGetNumIterations(solver, &its);
  HYPRE_StructVectorGetBoxValues(x, lo, hi, xv.data());
  sl::Field p(g, sl::Where::Cell, "p"), r(g, sl::Where::Cell, "r");
  n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++n) p(i, j, k) = A.active(i, j, k) ? xv[n] : 0.0;
  row.residual = A.residual(p, pr.rhs, r) / std::sqrt(A.dot(pr.rhs, pr.rhs));
  row.iterations = its;
  row.setup = t2 - t1;  // hypre's own setup (PFMG hierarchy); matrix assembly below in the note
  row.solve = t3 - t2;
  char buf[96];
  std::snprintf(buf, sizeof buf, "cpu %.3f s; PFMG RAP, RB-GS 1/1 (matrix assembly %.3f s)", c3 - c2, t1 - t0);
  row.note = buf;
  HYPRE_StructPFMGDestroy(pre);
  HYPRE_StructPCGDestroy(solver);
  HYPRE_StructVectorDestroy(x);
  HYPRE_StructVectorDestroy(b);
  HYPRE_StructMatrixDestroy(M);
  HYPRE_StructStencilDestroy(st);
  HYPRE_StructGridDestroy(grid);
  return row;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, do_sor = true, do_hypre = true, scaling_only = false;
  int scaling_reps = 7;
  double cholmod_max = 120000;
  int sor_max = 4000;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--quick")) quick = true;
    else if (!std::strcmp(argv[a], "--no-sor")) do_sor = false;
    else if (!std::strcmp(argv[a], "--no-hypre")) do_hypre = false;
    else if (!std::strcmp(argv[a], "--scaling-only")) scaling_only = true, do_sor = false, do_hypre = false, cholmod_max = 0;
    else if (!std::strcmp(argv[a], "--scaling-reps") && a + 1 < argc) scaling_reps = std::max(1, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--cholmod-max") && a + 1 < argc) cholmod_max = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--sor-max-sweeps") && a + 1 < argc) sor_max = std::atoi(argv[++a]);
    else {
      std::printf("usage: bench_poisson [--quick] [--no-sor] [--no-hypre] [--cholmod-max UNKNOWNS] [--sor-max-sweeps N]\n"
                  "                     [--scaling-only] [--scaling-reps N]\n"
                  "  --scaling-only: only the 128^3 MG-PCG thread scaling (1 and 2 threads alternating, best of --scaling-reps each, default 7)\n"
                  "  --quick: only 32^3, 64^3, 40x100x40 (default also 128^3 and 80x200x80)\n");
      return 2;
    }
  }
#ifdef SIDELAUNCH_HAVE_HYPRE
  MPI_Init(&argc, &argv);
  HYPRE_Init();
#else
  do_hypre = false;
#endif
  std::printf("bench_poisson: pressure Poisson (3.18) on free-surface tanks with a box hull\n");
  std::printf("machine: %s\n", sl::bench::machine_description().c_str());
  const int maxt = omp_get_max_threads();
  std::printf("load average at start: %s (2 cores shared with other jobs: wall times are inflated)\n", load_average().c_str());
  double bw1_cpu = 0, bw2_cpu = 0;
  const double bw1 = triad_bandwidth(1, &bw1_cpu), bw2 = triad_bandwidth(std::max(2, maxt), &bw2_cpu);
  std::printf("triad bandwidth (3 x 64 MiB, 24 B/element), best of 6: 1 thread %.2f GB/s (by CPU time %.2f), %d threads %.2f GB/s\n",
              bw1 * 1e-9, bw1_cpu * 1e-9, std::max(2, maxt), bw2 * 1e-9);
  const double bw = maxt >= 2 ? bw2 : bw1;
  const double bw_cpu = maxt >= 2 ? bw2 : bw1_cpu;
  const double tol = 1e-8;
  std::printf("relative residual tolerance %.0e; rhs uniform random in [-1,1]; threads %d\n\n", tol, maxt);
  std::vector<GridCase> grids = {{32, 32, 32, 1.0 / 32, 1.0 / 32, 1.0 / 32, "32^3"},
                                 {64, 64, 64, 1.0 / 64, 1.0 / 64, 1.0 / 64, "64^3"},
                                 {128, 128, 128, 1.0 / 128, 1.0 / 128, 1.0 / 128, "128^3"},
                                 {40, 100, 40, 12.0 / 100, 1.0 / 100, 1.0 / 100, "40x100x40"},
                                 {80, 200, 80, 6.0 / 100, 0.5 / 100, 0.5 / 100, "80x200x80"}};
  if (quick) grids = {grids[0], grids[1], grids[3]};
  if (scaling_only) grids = {grids[2]};
  std::printf("%-14s %-14s %6s %9s %9s %10s %10s  %s\n", "grid", "solver", "iters", "setup_s", "solve_s", "cells/s",
              "rel_resid", "note");
  struct CycleRow {
    std::string grid;
    int levels;
    double bytes, time, cpu, cells;
  };
  std::vector<CycleRow> cycles;
  double mg128[3] = {0, 0, 0};
  for (const GridCase& gc : grids) {
    auto pr = sl::ptest::make_tank_problem(gc.nx, gc.ny, gc.nz, gc.hx, gc.hy, gc.hz);
    const double cells = static_cast<double>(pr->grid.cells());
    const std::size_t unknowns = pr->op.unknowns();
    const sl::SolverOptions opt{tol, 100000};
    // MG-PCG
    {
      sl::MgPcg mg;
      mg.setup(pr->op);  // first setup allocates; time the later ones (the per-step cost)
      sl::Field p(pr->grid, sl::Where::Cell, "p");
      // best of kReps (setup + solve from p = 0), as for hypre below: a single run on this VM
      // can take a 10–20 ms stall
      double best_t = 1e300, setup_t = 0, solve_t = 0, cpu_t = 0;
      sl::SolveStats s;
      for (int rep = 0; rep < kReps; ++rep) {
        p.fill(0.0);
        const double t0 = wall_seconds();
        mg.setup(pr->op);
        const double t1 = wall_seconds(), c1 = cpu_seconds();
        s = mg.solve(pr->op, pr->rhs, p, opt);
        const double t2 = wall_seconds(), c2 = cpu_seconds();
        if (t2 - t0 < best_t) best_t = t2 - t0, setup_t = t1 - t0, solve_t = t2 - t1, cpu_t = c2 - c1;
      }
      Row r{gc.label, "mgpcg", s.iterations, setup_t, solve_t, s.residual, cells, ""};
      char buf[160];
      std::snprintf(buf, sizeof buf, "cpu %.3f s; %d levels, %zu unknowns, MG work arrays %.0f B/cell", cpu_t, mg.levels(),
                    unknowns, mg.memory_bytes() / cells);
      r.note = buf;
      print_row(r);
      // time one cycle (preconditioner application) on the final residual
      sl::Field z(pr->grid, sl::Where::Cell, "z");
      sl::Field res(pr->grid, sl::Where::Cell, "res");
      pr->op.residual(p, pr->rhs, res);
      mg.apply_preconditioner(pr->rhs, z);
      const int reps = cells > 1e6 ? 3 : 10;
      double best = 1e300, best_cpu = 1e300;
      for (int k = 0; k < reps; ++k) {
        const double a = wall_seconds(), ac = cpu_seconds();
        mg.apply_preconditioner(pr->rhs, z);
        best = std::min(best, wall_seconds() - a);
        best_cpu = std::min(best_cpu, cpu_seconds() - ac);
      }
      cycles.push_back({gc.label, mg.levels(), mg.vcycle_bytes(), best, best_cpu, cells});
      if (gc.nx == 128) {
        // 1 and 2 threads alternate, best of each: a slow phase of the (virtual) machine then
        // hits both counts alike instead of one of them
        sl::Field q(pr->grid, sl::Where::Cell, "q");
        mg128[1] = mg128[2] = 1e300;
        for (int k = 0; k < scaling_reps; ++k)
          for (int t = 1; t <= 2; ++t) {
            omp_set_num_threads(t);
            q.fill(0.0);
            const double a = wall_seconds();
            mg.setup(pr->op);
            mg.solve(pr->op, pr->rhs, q, opt);
            mg128[t] = std::min(mg128[t], wall_seconds() - a);
            if (std::getenv("SL_SCALING_TRACE")) std::printf("  rep %d threads %d: %.3f s\n", k, t, wall_seconds() - a);
          }
        omp_set_num_threads(maxt);
      }
    }
    // SOR
    if (do_sor) {
      sl::RedBlackSor sor;
      sl::Field p(pr->grid, sl::Where::Cell, "p");
      const double t1 = wall_seconds(), c1 = cpu_seconds();
      sl::SolveStats s = sor.solve(pr->op, pr->rhs, p, {tol, sor_max});
      const double t2 = wall_seconds(), c2 = cpu_seconds();
      Row r{gc.label, "sor", s.iterations, 0.0, t2 - t1, s.residual, cells, ""};
      char buf[96];
      std::snprintf(buf, sizeof buf, "cpu %.3f s; final omega %.4f%s", c2 - c1, sor.omega(),
                    s.converged ? "" : " NOT CONVERGED (--sor-max-sweeps)");
      r.note = buf;
      print_row(r);
    }
    // CHOLMOD
    if (static_cast<double>(unknowns) <= cholmod_max) {
      sl::CholmodSolver ch;
      sl::Field p(pr->grid, sl::Where::Cell, "p");
      const double t0 = wall_seconds();
      ch.setup(pr->op);
      const double t1 = wall_seconds();
      sl::SolveStats s = ch.solve(pr->op, pr->rhs, p, opt);
      const double t2 = wall_seconds();
      print_row({gc.label, "cholmod", s.iterations, t1 - t0, t2 - t1, s.residual, cells, "direct (setup = analyse + factor)"});
    } else {
      char buf[128];
      std::snprintf(buf, sizeof buf, "skipped: %zu unknowns > --cholmod-max %.0f (3D fill-in: memory and time)", unknowns,
                    cholmod_max);
      print_row({gc.label, "cholmod", -1, 0, 0, 0, cells, buf});
    }
#ifdef SIDELAUNCH_HAVE_HYPRE
    if (do_hypre) {
      Row best = run_hypre(*pr, tol, gc.label);
      for (int rep = 1; rep < kReps; ++rep) {
        Row h = run_hypre(*pr, tol, gc.label);
        if (h.setup + h.solve < best.setup + best.solve) best = h;
      }
      print_row(best);
    }
#endif
  }
  if (!do_hypre) std::printf("(hypre PFMG-PCG not run: built without libhypre-dev or --no-hypre)\n");
  std::printf("\nMG cycle (preconditioner application) vs the triad bandwidth bound (%.2f GB/s, %d threads):\n", bw * 1e-9, maxt);
  std::printf("(wall: fraction of the wall-clock triad bound; cpu: 1-thread runs only, cycle CPU time against the triad's\n"
              " CPU-time bandwidth, both free of waiting for a core; grids <= 64^3 fit the last-level cache: > 100%%)\n");
  std::printf("%-14s %6s %12s %11s %11s %11s %9s %11s %9s\n", "grid", "levels", "bytes/cycle", "bound_s", "wall_s", "wall_GB/s",
              "fraction", "cpu_s", "fraction");
  for (const CycleRow& c : cycles) {
    const double per_thread_cpu = c.cpu / std::max(1, maxt);
    std::printf("%-14s %6d %12.3e %11.4e %11.4e %11.2f %8.0f%% %11.4e %8.0f%%\n", c.grid.c_str(), c.levels, c.bytes, c.bytes / bw,
                c.time, c.bytes / c.time * 1e-9, 100.0 * (c.bytes / bw) / c.time, per_thread_cpu,
                maxt == 1 ? 100.0 * (c.bytes / bw_cpu) / per_thread_cpu : 0.0);
  }
  if (mg128[1] > 0)
    std::printf("\nMG-PCG 128^3 setup+solve: 1 thread %.3f s, 2 threads %.3f s, speed-up %.2fx (goal >= 1.6x)\n", mg128[1],
                mg128[2], mg128[1] / mg128[2]);
  std::printf("peak RSS %.0f MB; load average at end: %s\n", sl::bench::peak_rss_bytes() / 1048576.0, load_average().c_str());
#ifdef SIDELAUNCH_HAVE_HYPRE
  HYPRE_Finalize();
  MPI_Finalize();
#endif
  return 0;
}
