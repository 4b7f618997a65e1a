// First version of the run driver: builds the case's grid and writes the output file set
// (HDF5 /grid, /metadata, /case, /timeseries; XDMF; CSV). It does NOT integrate anything yet:
// the time loop (fluid + body, thesis Figure 3.5) replaces the marked part of this function.
#include "app/run_case.hpp"

#include "app/version.hpp"
#include "io/h5_output.hpp"
#include "solver/grid.hpp"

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

  // ---- time loop: not implemented yet (the integrator replaces this part) ----

  out.close();
  std::cerr << "sidelaunch: wrote " << out.h5_path() << " (grid, metadata and case only)\n"
            << "sidelaunch: run failed: the time loop is not implemented yet (app/run_case.cpp)\n";
  return 1;
}

}  // namespace sl
