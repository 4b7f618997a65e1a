// `sidelaunch run`: the output file set (HDF5 + XDMF + CSV, DESIGN.md "Input and output") with
// its metadata and the resolved case, then the case's model (the hydrostatic launch of thesis
// chapter 2 with Archimedes' water forces, or the free-surface flow of chapter 3) driven by the
// one run loop (app/run_loop.hpp).
#include "app/run_case.hpp"

#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/run_models.hpp"
#include "app/version.hpp"
#include "io/checkpoint.hpp"
#include "io/h5_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sl {

namespace {
// The default thread count (neither --threads nor OMP_NUM_THREADS given): one thread per
// kCellsPerThread cells, at least one, at most the cores. With passive waiting (app/main.cpp) a
// second thread is woken at every parallel region, which costs more than it gains on small grids.
// Measured, case 2a coupled (2-vCPU AMD EPYC VM, idle, to 0.2 s), since the multigrid keeps
// levels under 32768 cells on one thread: two threads took 1.23 times one thread's wall time at
// 9600 cells (2D 160 x 60 to 3 s: 7.2 s against 5.85 s), 0.99 at 72k cells (30x80x30) and 0.90 at
// 160k (40x100x40: 4.47 s against 4.95 s); with the other core busy with another job, 1.06 at 72k
// and at 160k (not many times slower: the threads wait passively).
constexpr double kCellsPerThread = 100000.0;

int default_threads(double cells, int cores) {
  const double n = std::floor(cells / kCellsPerThread);
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(std::max(1, cores))));
}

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
  if (opt.threads > 0) {
    omp_set_num_threads(opt.threads);
  } else if (std::getenv("OMP_NUM_THREADS") == nullptr) {
    // the processors, not omp_get_max_threads(): a study runs its members in this process, and an
    // earlier member's default must not cap a later, larger one's
    const int cores = omp_get_num_procs();
    const double cells = static_cast<double>(c.i("grid.nx")) * static_cast<double>(c.i("grid.ny")) *
                         static_cast<double>(c.i("grid.nz"));
    const int n = default_threads(cells, cores);
    omp_set_num_threads(n);
    if (n < cores)
      std::cerr << "sidelaunch: " << n << (n == 1 ? " thread" : " threads") << " of " << cores << " cores for "
                << static_cast<long long>(cells) << " cells (one per " << static_cast<long long>(kCellsPerThread)
                << " cells: more are slower on smaller grids); --threads N or OMP_NUM_THREADS sets it\n";
  }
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
  namespace fs = std::filesystem;
  const std::string base = (fs::path(opt.out_dir) / stem).string();
  // A restart: the checkpoint, and the previous output moved aside (its snapshots are adopted
  // below; a restart killed before that finds it there again).
  std::optional<Archive> resume;
  const std::string prev_h5 = base + ".h5.prev";
  std::string chain = "run: " + opt.command_line + " (case " + c.source() + ")";
  if (!opt.restart_from.empty()) {
    resume = io::read_checkpoint(opt.restart_from);
    std::error_code ec;
    if (fs::exists(base + ".h5")) fs::rename(base + ".h5", prev_h5, ec);
    if (ec || !fs::exists(prev_h5)) {
      std::cerr << "sidelaunch: restart: " << base << ".h5: the run's output is missing" << (ec ? ": " + ec.message() : "")
                << "\n";
      return kExitInput;
    }
    chain = resume->get_text("chain") + "\nrestart: " + opt.command_line + " from t = " +
            std::to_string(resume->get_num("loop.scalars")[4]) + " s";
  }
  io::RunOutput out(opt.out_dir, stem, g);
  out.write_metadata({{"version", version_string()},
                      {"date", utc_now()},
                      {"threads", std::to_string(threads)},
                      {"omp_wait_policy", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "(runtime default)"},
                      {"grid", g.describe()},
                      {"model", model},
                      {"case_name", c.name()},
                      {"title", c.s("run.title")},  // the case's own words (sidelaunch plot's heading)
                      {"case_source", c.source()},
                      {"command_line", opt.command_line},
                      {"case_chain", chain}});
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
    loop.checkpoint_interval = c.f("output.checkpoint_interval");
    loop.checkpoint_path = base + ".checkpoint.h5";
    loop.checkpoint_base.text["case"] = c.canonical_toml();
    loop.checkpoint_base.text["case_name"] = c.name();
    loop.checkpoint_base.text["case_source"] = c.source();
    loop.checkpoint_base.text["chain"] = chain;
    if (loop.checkpoint_interval > 0.0 && !m->can_checkpoint())
      throw std::runtime_error("run.model = \"" + model + "\" writes no checkpoints");
    if (resume) {
      out.adopt_snapshots(prev_h5, static_cast<std::size_t>(resume->get_ints("loop.counters")[2]));
      // the time-series rows the previous output's file held at the checkpoint (the rest are in it)
      const std::vector<std::int64_t>& shape = resume->get_ints("loop.shape");
      if (shape.size() != 3) throw std::runtime_error("checkpoint: loop state of the wrong size");
      out.adopt_samples(prev_h5, static_cast<std::size_t>(shape[1]));
      std::error_code ec;
      fs::remove(prev_h5, ec);
      loop.resume = &*resume;
    }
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

int restart_run(const std::string& dir, const std::string& stem, int threads, const std::string& command_line) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::cerr << "sidelaunch: error: restart " << dir << ": no such folder\n";
    return kExitInput;
  }
  std::vector<fs::path> found;
  const std::string suffix = ".checkpoint.h5";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        (stem.empty() || n == stem + suffix))
      found.push_back(e.path());
  }
  if (found.size() != 1) {
    std::cerr << "sidelaunch: error: restart " << dir << ": "
              << (found.empty() ? "no checkpoint (<stem>.checkpoint.h5) in it; output.checkpoint_interval writes them"
                                : "several checkpoints; choose one with --stem")
              << "\n";
    return kExitInput;
  }
  const std::string path = found.front().string();
  const std::string the_stem = found.front().filename().string().substr(0, found.front().filename().string().size() - suffix.size());
  Archive a;
  try {
    a = io::read_checkpoint(path);
  } catch (const std::exception& e) {
    std::cerr << "sidelaunch: error: restart: " << e.what() << "\n";
    return kExitInput;
  }
  double t = 0.0;
  try {
    const std::vector<double>& sc = a.get_num("loop.scalars");
    if (sc.size() != 5) throw std::runtime_error("checkpoint: loop state of the wrong size");
    t = sc[4];
    a.get_text("case");
  } catch (const std::exception& e) {
    std::cerr << "sidelaunch: error: restart: " << path << ": " << e.what() << "\n";
    return kExitInput;
  }
  config::LoadResult r = config::parse_case(a.get_text("case"), a.get_text("case_source"), a.get_text("case_name"));
  std::cerr << r.report();
  if (!r.ok()) {
    std::cerr << "sidelaunch: error: restart: the checkpoint's case does not load in this version\n";
    return kExitInput;
  }
  std::cerr << "sidelaunch: restart of " << a.get_text("case_source") << " in " << dir << " from t = " << t << " s\n";
  RunOptions opt;
  opt.out_dir = dir;
  opt.stem = the_stem;
  opt.threads = threads;
  opt.command_line = command_line;
  opt.restart_from = path;
  return run_case(*r.value, opt);
}

}  // namespace sl
