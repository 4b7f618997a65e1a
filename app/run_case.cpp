// First version of the run driver: builds the case's grid and the canal's apertures (thesis
// 3.2.1, Figure A.2) and writes the output file set (HDF5 /grid, /metadata, /case, /timeseries,
// the t = 0 geometry F_b and labels; XDMF; CSV). It does NOT integrate anything yet: the time
// loop (fluid + body, thesis Figure 3.5) replaces the marked part of this function.
#include "app/run_case.hpp"

#include "app/version.hpp"
#include "geometry/canal.hpp"
#include "io/h5_output.hpp"
#include "solver/apertures.hpp"
#include "solver/comm.hpp"
#include "solver/grid.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sl {

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

Grid make_grid(const config::Case& c) {
  auto axis = [&](const char* n, const char* lo, const char* hi, const char* r) {
    const int cells = static_cast<int>(c.i(n));
    return Axis::stretched(cells, c.f(lo), c.f(hi), c.f(r));
  };
  return Grid(axis("grid.nx", "grid.x_lo", "grid.x_hi", "grid.stretch_x"),
              axis("grid.ny", "grid.y_lo", "grid.y_hi", "grid.stretch_y"),
              axis("grid.nz", "grid.z_lo", "grid.z_hi", "grid.stretch_z"));
}

// The canal of the case, its pieces reaching beyond the grid and its ghost cells.
geo::Canal make_canal(const config::Case& c, const Grid& g) {
  geo::CanalParams p;
  p.l_c = c.f("canal.l_c");
  p.b_c = c.f("canal.b_c");
  p.h_lc = c.f("canal.h_lc");
  p.h_rc = c.f("canal.h_rc");
  p.b_lwt = c.f("canal.b_lwt");
  p.h_lwt = c.f("canal.h_lwt");
  p.b_rwt = c.f("canal.b_rwt");
  p.h_rwt = c.f("canal.h_rwt");
  p.h_w = c.f("canal.h_w");
  p.b_lk = c.f("canal.b_lk");
  p.h_lk = c.f("canal.h_lk");
  p.b_rk = c.f("canal.b_rk");
  p.h_rk = c.f("canal.h_rk");
  p.b_rkt = c.f("canal.b_rkt");
  p.h_rkt = c.f("canal.h_rkt");
  const double pad = 1.0;  // m beyond the grid's outer ghost faces
  p.x_lo = g.x().face(-Grid::ng) - pad;
  p.x_hi = g.x().face(g.nx() + Grid::ng) + pad;
  p.y_lo = std::min(g.y().face(-Grid::ng), -p.b_lk) - pad;
  p.y_hi = std::max(g.y().face(g.ny() + Grid::ng), p.b_c + p.b_rkt + p.b_rk) + pad;
  p.z_floor = g.z().face(-Grid::ng) - pad;
  return geo::Canal(p);
}

}  // namespace

int run_case(const config::Case& c, const RunOptions& opt) {
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const Grid g = make_grid(c);
  const std::string stem = opt.stem.empty() ? c.name() : opt.stem;
  io::RunOutput out(opt.out_dir, stem, g);
  out.write_metadata({{"version", version_string()},
                      {"date", utc_now()},
                      {"threads", std::to_string(threads)},
                      {"grid", g.describe()},
                      {"case_name", c.name()},
                      {"case_source", c.source()},
                      {"command_line", opt.command_line},
                      {"time_loop", "not implemented (app/run_case.cpp first version)"}});
  out.write_case(c.canonical_toml());
  out.set_timeseries_columns({"t"});

  // Geometry at t = 0: the canal's volume and edge apertures and labels (no hull yet).
  const geo::Canal canal = make_canal(c, g);
  const Comm comm(g);
  Apertures ap(g);
  compute_apertures(g, comm, canal.convex_pieces(), ap);
  out.write_snapshot({0, 0.0, {{"F_b", &ap.Fb}}, {{"labels", &ap.label}}});

  // ---- time loop: not implemented yet (the integrator replaces this part) ----

  out.close();
  std::cerr << "sidelaunch: wrote " << out.h5_path() << " (grid, metadata, case and the t = 0 canal apertures only)\n"
            << "sidelaunch: run failed: the time loop is not implemented yet (app/run_case.cpp)\n";
  return 1;
}

}  // namespace sl
