// `sidelaunch run`: the output file set (HDF5 + XDMF + CSV, DESIGN.md "Input and output") with
// its metadata and the resolved case, then the case's model (the hydrostatic launch of thesis
// chapter 2 with Archimedes' water forces, or the free-surface flow of chapter 3) driven by the
// one run loop (app/run_loop.hpp).
#include "app/run_case.hpp"

#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/run_models.hpp"
#include "app/version.hpp"
#include "io/h5_output.hpp"

#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>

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
}  // namespace

int run_case(const config::Case& c, const RunOptions& opt) {
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  const std::string& model = c.s("run.model");
  if (model != "hydrostatic" && model != "fluid" && model != "forced" && model != "coupled") {  // config/ refuses these
    std::cerr << "sidelaunch: run.model = \"" << model << "\" is not available in this version\n";
    return kExitInput;
  }
  const Grid g = make_grid(c);
  const std::string stem = opt.stem.empty() ? c.name() : opt.stem;
  io::RunOutput out(opt.out_dir, stem, g);
  out.write_metadata({{"version", version_string()},
                      {"date", utc_now()},
                      {"threads", std::to_string(threads)},
                      {"omp_wait_policy", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "(runtime default)"},
                      {"grid", g.describe()},
                      {"model", model},
                      {"case_name", c.name()},
                      {"case_source", c.source()},
                      {"command_line", opt.command_line}});
  out.write_case(c.canonical_toml());
  out.set_t_end(c.f("run.t_end"));
  try {
    const std::unique_ptr<RunModel> m =
        model == "hydrostatic" ? make_hydrostatic_model(c, opt, out)
        : model == "coupled"   ? make_coupled_model(c, opt, out)
                               : make_flow_model(c, opt, out);
    RunLoopSettings loop;
    loop.t_end = c.f("run.t_end");
    loop.output_interval = c.f("output.interval");
    loop.timeseries_interval = c.f("output.timeseries_interval");
    loop.progress = opt.progress;
    return run_loop(*m, loop, out);
  } catch (const std::exception& e) {
    // An error of the program or the system (run_loop reports the numerical failures itself).
    std::cerr << "sidelaunch: run failed: " << e.what() << "\n";
    try {
      out.set_status("failed", -1.0, std::string("error: ") + e.what());
      out.close();
    } catch (const std::exception&) {
      // the output itself failed (e.g. the disk is full): the destructor marks what it can
    }
    return kExitInternal;
  }
}

}  // namespace sl
