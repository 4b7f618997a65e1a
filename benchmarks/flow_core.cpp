// Benchmark of the filled-domain flow core (thesis Figure 3.5 without the free surface): time
// per step and cells/s of FilledFlow::step (predict (3.11), pressure (3.18), correct (3.17)) for
// a lid-driven cavity at 128² (2D) and 64³ (3D), with 1 and 2 OpenMP threads, and the share of
// the momentum predictor. Usage: bench_flow_core [pressure_solver] [steps].
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benchmarks/bench_common.hpp"
#include "solver/flow/filled_flow.hpp"
#include "solver/flow/open_apertures.hpp"

using namespace sl;

namespace {

struct Result {
  double ms_step, ms_predict, cells_per_s, mean_iterations;
};

Result run(int nx, int n, const std::string& solver, int steps, int threads) {
  omp_set_num_threads(threads);
  Grid g(Axis::uniform(nx, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0), Axis::uniform(n, 0.0, 1.0));
  Comm comm(g);
  Apertures ap(g);
  fill_open_box_apertures(g, comm, ap);
  FlowBoundary bc = FlowBoundary::walls(g);
  if (nx == 1) bc.at(0, 0).kind = bc.at(0, 1).kind = SideKind::FreeSlip;
  bc.at(2, 1).kind = SideKind::MovingLid;
  bc.at(2, 1).wall_velocity = Vec3(0.0, 1.0, 0.0);
  FluidProps fl;
  fl.rho = 1.0;
  fl.nu = 0.01;  // Re = 100
  fl.g = Vec3::Zero();
  FlowOptions opt;
  opt.pressure_solver = solver;
  opt.pressure.rel_tol = 1e-8;
  FilledFlow flow(g, comm, ap, bc, fl, opt);
  flow.apply_bc();
  const double dt = 0.9 * std::min(diffusive_dt_limit(g, fl.nu), 0.5 * g.y().min_h());
  for (int s = 0; s < 20; ++s) flow.step(dt);  // leave the impulsive start
  long its = 0;
  const double t0 = bench::wall_seconds();
  for (int s = 0; s < steps; ++s) its += flow.step(dt).pressure.iterations;
  const double t1 = bench::wall_seconds();
  // the predictor alone, same state
  FlowState star(g);
  const FaceMask& mask = flow.momentum_mask();
  const double t2 = bench::wall_seconds();
  for (int s = 0; s < steps; ++s)
    predict_velocity(g, comm, ap, flow.state(), fl, opt.momentum, mask, dt, star);
  const double t3 = bench::wall_seconds();
  Result r;
  r.ms_step = 1e3 * (t1 - t0) / steps;
  r.ms_predict = 1e3 * (t3 - t2) / steps;
  r.cells_per_s = static_cast<double>(g.cells()) * steps / (t1 - t0);
  r.mean_iterations = static_cast<double>(its) / steps;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string solver = argc > 1 ? argv[1] : "mgpcg";
  const auto names = pressure_solver_names();
  if (std::find(names.begin(), names.end(), solver) == names.end()) {
    std::fprintf(stderr, "pressure solver '%s' not available, using pcg-jacobi\n", solver.c_str());
    solver = "pcg-jacobi";
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 50;
  std::printf("# flow core benchmark: lid-driven cavity Re = 100, central convection, forward Euler, pressure "
              "solver '%s' (rel_tol 1e-8, warm start), %d timed steps after 20\n# %s\n",
              solver.c_str(), steps, bench::machine_description().c_str());
  std::printf("%-14s %8s %8s %12s %12s %14s %10s\n", "grid", "cells", "threads", "ms/step", "predict ms", "cells/s",
              "p-iters");
  const int grids[2][2] = {{1, 128}, {64, 64}};
  for (const auto& gr : grids)
    for (int threads = 1; threads <= 2; ++threads) {
      const Result r = run(gr[0], gr[1], solver, steps, threads);
      char name[32];
      std::snprintf(name, sizeof name, "%dx%dx%d", gr[0], gr[1], gr[1]);
      std::printf("%-14s %8d %8d %12.3f %12.3f %14.3e %10.1f\n", name, gr[0] * gr[1] * gr[1], threads, r.ms_step,
                  r.ms_predict, r.cells_per_s, r.mean_iterations);
    }
  return 0;
}
