// Cost of a moving hull (issue 11 must-show 7): the free-surface step with the 2a box floating at
// its draft held fixed (apertures computed once) against the same box heaving harmonically
// (amplitude 1 cm, period 1 s: apertures re-clipped around it, swept-volume source, wrench) on the
// same grid with the same steps, per cell-step, at 2D 160x60 and 3D 40x100x40; and the peak
// resident memory per cell of the moving run (the process measured alone, one grid per process).
// Usage: bench_moving_body [2d|3d] [steps] [repeats]   (OMP_NUM_THREADS chooses the threads)
#include "benchmarks/bench_common.hpp"
#include "geometry/box_hull.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace sl;

namespace {

struct Result {
  double seconds = 0.0;
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phases{};
  long iterations = 0;
};

Result run(bool moving, int nx, int ny, int nz, int steps) {
  const double rho = 999.63, L = 1.76, B = 0.47, H = 0.228, m = 47.8, KG = 0.162, T = m / (rho * L * B);
  const double xh = nx == 1 ? 0.05 : 1.2;
  const Grid g(Axis::uniform(nx, -xh, xh), Axis::uniform(ny, -0.75, 0.75), Axis::uniform(nz, -0.25, 0.2));
  Comm comm(g);
  FluidProps fluid;
  fluid.rho = rho;
  FreeSurfaceOptions opt;
  geo::BoxHullParams bp;
  bp.l_v = L;
  bp.b_v = B;
  bp.h_v = H;
  bp.KG = KG;
  const geo::BoxHull hull(bp);
  RigidState s0;
  s0.x = Vec3(0.0, 0.0, -T + KG);
  auto state = [&](double t) {
    RigidState r = s0;
    r.x.z() += 0.01 * std::sin(2.0 * M_PI * t);
    r.v.z() = 0.01 * 2.0 * M_PI * std::cos(2.0 * M_PI * t);
    return r;
  };
  std::vector<geo::ConvexPiece> pieces;
  Apertures ap;
  std::unique_ptr<FreeSurfaceFlow> flow;
  if (moving) {
    flow = std::make_unique<FreeSurfaceFlow>(g, comm, std::vector<geo::ConvexPiece>{},
                                             MovingBody{hull.body_pieces(), hull.body_piece_vertices()}, s0,
                                             FlowBoundary::walls(g), fluid, opt);
    fill_water_level(g, flow->apertures(), 0.0, flow->solid_pieces(), flow->vof());
  } else {
    hull.pieces_at(s0.x, s0.q, pieces);
    ap = Apertures(g);
    compute_apertures(g, comm, pieces, ap);
    flow = std::make_unique<FreeSurfaceFlow>(g, comm, ap, FlowBoundary::walls(g), fluid, opt);
    flow->vof().pieces = &pieces;
    fill_water_level(g, ap, 0.0, pieces, flow->vof());
  }
  flow->initialise();
  const double dt = 2e-3;  // CFL ~ 0.1 at the heave speed: both runs take the same steps
  Result r;
  const double t0 = bench::wall_seconds();
  for (int n = 0; n < steps; ++n) {
    const FreeSurfaceStats st = moving ? flow->step(dt, state((n + 1) * dt)) : flow->step(dt);
    for (std::size_t q = 0; q < r.phases.size(); ++q) r.phases[q] += st.phase_seconds[q];
    r.iterations += st.pressure.iterations;
  }
  r.seconds = bench::wall_seconds() - t0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool three = argc > 1 && std::strcmp(argv[1], "3d") == 0;
  const int steps = argc > 2 ? std::atoi(argv[2]) : (three ? 40 : 400);
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const int nx = three ? 40 : 1, ny = three ? 100 : 160, nz = three ? 40 : 60;
  const double cells = static_cast<double>(nx) * ny * nz;
  std::printf("%s\n", bench::machine_description().c_str());
  std::printf("grid %dx%dx%d (%.0f cells), %d steps of 2 ms, best of %d alternating runs\n", nx, ny, nz, cells, steps, repeats);
  Result best[2];
  best[0].seconds = best[1].seconds = 1e300;
  for (int rep = 0; rep < repeats; ++rep)
    for (int mv = 0; mv < 2; ++mv) {
      const Result r = run(mv == 1, nx, ny, nz, steps);
      if (r.seconds < best[mv].seconds) best[mv] = r;
    }
  for (int mv = 0; mv < 2; ++mv) {
    const Result& r = best[mv];
    std::printf("%-7s %8.3f s  %7.1f ns/cell-step  %5.1f iter/step  phases:", mv ? "moving" : "fixed", r.seconds,
                r.seconds * 1e9 / (cells * steps), static_cast<double>(r.iterations) / steps);
    for (std::size_t q = 0; q < r.phases.size(); ++q)
      if (r.phases[q] > 0.0) std::printf(" %s %.3f", free_surface_phase_name(static_cast<FreeSurfacePhase>(q)), r.phases[q]);
    std::printf("\n");
  }
  std::printf("moving / fixed cost per cell-step: %.2f\n", best[1].seconds / best[0].seconds);
  std::printf("peak resident memory of this process: %.0f B per cell (both flows were alive one at a time)\n",
              bench::peak_rss_bytes() / cells);
  return 0;
}
