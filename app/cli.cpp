// The `sidelaunch` command line: parses arguments with CLI11, loads and validates the case
// (config/case.hpp: all errors at once, with key, file and line), checks the hull's start pose
// against the canal and the output folder, and only then runs it. Exit codes: app/exit_codes.hpp.
#include "app/cli.hpp"

#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/hydrostatics_cmd.hpp"
#include "app/interrupt.hpp"
#include "app/output_dir.hpp"
#include "app/plot_cmd.hpp"
#include "app/run_case.hpp"
#include "app/study_cmd.hpp"
#include "app/sweep_cmd.hpp"
#include "app/version.hpp"
#include "config/case.hpp"
#include "config/presets.hpp"
#include "config/resources.hpp"
#include "config/schema.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <unistd.h>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace sl {

namespace {

// Print the diagnostics; true if the case is usable.
bool report(const config::LoadResult& r) {
  std::cerr << r.report();
  if (!r.ok()) {
    std::cerr << "sidelaunch: " << r.errors() << (r.errors() == 1 ? " error" : " errors") << " in the case; nothing was run\n";
  }
  return r.ok();
}

// "memory: about 31.2 MiB (this machine: 23.5 GiB, 20.1 GiB available)": what the run needs,
// before it starts (config/ refuses a case needing more than the machine has).
void print_memory(const config::Case& c) {
  const config::MachineMemory m = config::machine_memory();
  std::cerr << "sidelaunch: memory: about " << config::format_bytes(config::estimated_memory_bytes(c))
            << " at the peak (this machine: " << config::format_bytes(m.physical) << ", "
            << config::format_bytes(m.available) << " available)\n";
}

// The hull's start pose against the canal (config/ knows no geometry): errors exit 2 like the
// schema's.
bool placement_ok(const config::Case& c) {
  const std::vector<std::string> errs = placement_errors(c);
  for (const auto& e : errs) std::cerr << c.source() << ": error: " << e << "\n";
  if (!errs.empty()) std::cerr << "sidelaunch: the case's start pose is impossible; nothing was run\n";
  return errs.empty();
}

}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{"sidelaunch: simulation of the side launching of a ship (free-surface Navier-Stokes on cut cells\n"
               "coupled to a rigid-body launch model). CASE is a TOML case file or a preset name."};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);

  std::string case_arg, out_dir, preset_name;
  std::vector<std::string> sets;
  int threads = 0;
  bool print_resolved = false, resolved_preset = false;

  auto* check = app.add_subcommand("check", "validate a case (file or preset) and report every problem");
  check->add_option("CASE", case_arg, "case file or preset name")->required();
  check->add_option("--set", sets, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
  check->add_flag("--print", print_resolved, "print the resolved case (every key, defaults filled)");

  auto* run = app.add_subcommand("run", "validate and run a case");
  run->add_option("CASE", case_arg, "case file or preset name")->required();
  run->add_option("--set", sets, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
  run->add_option("--out", out_dir, "output directory (default: out/<case name>)");
  run->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS, else one per 100000 cells, at most all cores)")
      ->check(CLI::Range(1, 1024));

  auto* list = app.add_subcommand("presets", "list the built-in cases (Van Hooren 1a-16b)");
  auto* show = app.add_subcommand("preset", "print a built-in case file");
  show->add_option("NAME", preset_name, "preset name, e.g. 2a")->required();
  show->add_flag("--resolved", resolved_preset, "print it resolved (every key, defaults filled)");
  auto* keys = app.add_subcommand("keys", "list every case-file key with type, unit, default, range and help");
  HydrostaticsOptions hyd;
  auto* hydro = app.add_subcommand("hydrostatics", "the hull's floating draft, trim, KB, BM, GM and GZ curve (prints them; "
                                                   "writes hydrostatics.txt, gz.csv, gz.png)");
  hydro->add_option("CASE", case_arg, "case file or preset name")->required();
  hydro->add_option("--set", sets, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
  hydro->add_option("--out", out_dir, "output directory (default: out/<case name>)");
  hydro->add_option("--heel-max", hyd.heel_max_deg, "largest heel of the GZ curve, degrees (default 60)")
      ->check(CLI::Range(1.0, 180.0));
  hydro->add_option("--heel-step", hyd.heel_step_deg, "heel step of the GZ curve, degrees (default 2)")
      ->check(CLI::Range(0.01, 90.0));

  StudyOptions st;
  std::vector<std::string> study_grids;
  bool no_reuse = false;
  auto* study = app.add_subcommand("study", "grid-refinement study: the case on refined grids, with the GCI of Celik et al. "
                                            "(2008) for the launch quantities (writes members.csv, study.csv, PNGs)");
  study->add_option("CASE", st.case_arg, "case file or preset name")->required();
  study->add_option("--set", st.sets, "override a key for every member: section.key=value (repeatable)")
      ->allow_extra_args(false);
  study->add_option("--out", st.out_dir, "study folder (default: out/<case name>-study)");
  study->add_option("--refine", st.refine, "number of grids: the case's grid and its refinements (default 3)")
      ->check(CLI::Range(3, 8));
  study->add_option("--ratio", st.ratio, "refinement ratio between consecutive grids (default 2)")
      ->check(CLI::Range(1.1, 4.0));
  study->add_option("--grids", study_grids, "explicit grids instead, e.g. 80x30,160x60,240x90 (2D) or "
                                            "30x80x30,40x100x40,50x120x50")
      ->delimiter(',');
  study->add_option("--quantity", st.quantities, "summary quantity to study (repeatable; default: the launch's "
                                                 "heel extrema, contact lost, max y_G, clearances)");
  study->add_option("--threads", st.threads, "OpenMP threads (default: OMP_NUM_THREADS, else one per 100000 cells, at most all cores)")
      ->check(CLI::Range(1, 1024));
  study->add_flag("--no-reuse", no_reuse, "rerun members that already completed with the same case");

  SweepOptions sw;
  auto* sweep = app.add_subcommand("sweep", "parameter sweep: the case for every combination of the --vary values, each "
                                            "member in its own folder; run locally (-j) or as a Slurm job array");
  sweep->add_option("CASE", sw.case_arg, "case file or preset name")->required();
  sweep->add_option("--vary", sw.vary, "section.key=a,b,c: the values of a swept key (repeatable)")
      ->required()
      ->allow_extra_args(false);
  sweep->add_flag("--zip", sw.zip, "take the --vary lists side by side (equal lengths) instead of their product");
  sweep->add_option("--set", sw.sets, "override a key for every member: section.key=value (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--out", sw.out_dir, "sweep folder (default: out/<case name>-sweep)");
  sweep->add_option("-j,--jobs", sw.jobs, "members run at a time (default 1)")->check(CLI::Range(1, 256));
  sweep->add_option("--threads", sw.threads, "OpenMP threads per member (default: the cores shared among the jobs)")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--index", sw.index, "run only member INDEX here (what a job-array task runs)")
      ->check(CLI::Range(0, 99999));
  sweep->add_option("--slurm", sw.slurm_script, "write a Slurm job-array script to this file instead of running");
  std::string collect_dir;
  auto* collect = app.add_subcommand("collect", "gather a sweep's member summaries into collected.csv, print the table, "
                                                "draw envelope.png");
  collect->add_option("DIR", collect_dir, "the sweep folder")->required();

  std::string restart_dir, restart_stem;
  auto* restart = app.add_subcommand("restart", "continue a run from its last checkpoint (output.checkpoint_interval), "
                                                "appending to its outputs");
  restart->add_option("DIR", restart_dir, "the run's folder")->required();
  restart->add_option("--stem", restart_stem, "the run's file stem when the folder holds several");
  restart->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS, else one per 100000 cells, at most all cores)")
      ->check(CLI::Range(1, 1024));
  PlotOptions po;
  auto* plot = app.add_subcommand("plot", "PNGs of a run: y_G, z_G, phi_G and the chine paths against t (other runs and a "
                                          "reference overlaid), and field snapshots with the solids' outline");
  plot->add_option("DIR", po.dir, "the run's folder (or its .h5 file)")->required();
  plot->add_option("--stem", po.stem, "the run's file stem when the folder holds several");
  plot->add_option("--compare", po.compare, "another run's folder or .h5 to overlay (repeatable)")->allow_extra_args(false);
  plot->add_option("--reference", po.reference, "CSV to overlay: header t and any of y_G, z_G, phi_G (SI, thesis frame)");
  plot->add_option("--times", po.times, "field snapshots nearest these times, s (comma list)")->delimiter(',');
  plot->add_option("--out", po.out_dir, "folder for the PNGs (default: the run's folder)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version or the error
    return code == 0 ? kExitOk : kExitInput;
  }

  try {
    if (list->parsed()) {
      for (const auto& p : config::presets()) std::cout << p.name << "\t" << config::preset_title(p) << "\n";
      return kExitOk;
    }
    if (keys->parsed()) {
      std::cout << config::schema_reference();
      return kExitOk;
    }
    if (show->parsed()) {
      const config::Preset* p = config::find_preset(preset_name);
      if (!p) {
        std::vector<std::string_view> names;
        for (const auto& q : config::presets()) names.push_back(q.name);
        const std::string near = config::closest(preset_name, names);
        std::cerr << "sidelaunch: error: no preset '" << preset_name << "'"
                  << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (`sidelaunch presets` lists them)\n";
        return kExitInput;
      }
      if (resolved_preset) {
        auto r = config::parse_case(p->text, "preset " + std::string(p->name), std::string(p->name));
        if (!report(r)) return kExitInput;
        std::cout << r.value->canonical_toml();
      } else {
        std::cout << p->text;
      }
      return kExitOk;
    }

    if (collect->parsed()) return run_collect(collect_dir);
    if (plot->parsed()) return run_plot(po);
    if (restart->parsed()) {
      std::string cl;
      for (int a = 0; a < argc; ++a) cl += (a ? " " : "") + std::string(argv[a]);
      install_interrupt_handlers();
      try {
        return restart_run(restart_dir, restart_stem, threads, cl);
      } catch (const std::exception& e) {
        std::cerr << "sidelaunch: restart failed: " << e.what() << "\n";
        return kExitInternal;
      }
    }
    if (sweep->parsed()) {
      if (sweep->count("--index") && sweep->count("--slurm")) {
        std::cerr << "sidelaunch: error: --index and --slurm exclude each other\n";
        return kExitInput;
      }
      sw.out_given = sweep->count("--out") > 0;
      if (!sw.out_given) {
        config::LoadResult r0 = config::load_case(sw.case_arg, sw.sets);
        sw.out_dir = (std::filesystem::path("out") / ((r0.ok() ? r0.value->name() : std::string("case")) + "-sweep")).string();
      }
      for (int a = 0; a < argc; ++a) sw.command_line += (a ? " " : "") + std::string(argv[a]);
      install_interrupt_handlers();
      return run_sweep(sw);
    }
    if (study->parsed()) {
      for (const auto& g : study_grids) {
        try {
          st.grids.push_back(parse_grid(g));
        } catch (const std::invalid_argument& e) {
          std::cerr << "sidelaunch: error: --grids: " << e.what() << "\n";
          return kExitInput;
        }
      }
      if (!study_grids.empty() && study->count("--refine") + study->count("--ratio") > 0) {
        std::cerr << "sidelaunch: error: --grids and --refine/--ratio exclude each other\n";
        return kExitInput;
      }
      st.reuse = !no_reuse;
      const bool out_given = study->count("--out") > 0;
      if (!out_given) {
        config::LoadResult r0 = config::load_case(st.case_arg, st.sets);
        st.out_dir = (std::filesystem::path("out") / ((r0.ok() ? r0.value->name() : std::string("case")) + "-study")).string();
      }
      st.out_given = out_given;
      for (int a = 0; a < argc; ++a) st.command_line += (a ? " " : "") + std::string(argv[a]);
      install_interrupt_handlers();
      return run_study(st);
    }

    config::LoadResult r = config::load_case(case_arg, sets);
    if (!report(r)) return kExitInput;
    const config::Case& c = *r.value;
    if (!placement_ok(c)) return kExitInput;

    if (hydro->parsed()) {
      const bool out_given = hydro->count("--out") > 0;
      hyd.out_dir = out_given ? out_dir : (std::filesystem::path("out") / c.name()).string();
      if (!output_dir_ok(hyd.out_dir, out_given)) return kExitInput;
      return run_hydrostatics(c, hyd);
    }
    print_memory(c);
    if (check->parsed()) {
      if (print_resolved) std::cout << c.canonical_toml();
      const int warnings = static_cast<int>(r.diagnostics.size());
      std::cerr << "sidelaunch: " << c.source() << ": ok" << (warnings ? " (" + std::to_string(warnings) + (warnings == 1 ? " warning)" : " warnings)") : "")
                << "\n";
      return kExitOk;
    }

    // run
    RunOptions opt;
    const bool out_given = run->count("--out") > 0;
    opt.out_dir = out_given ? out_dir : (std::filesystem::path("out") / c.name()).string();
    opt.threads = threads;
    for (int a = 0; a < argc; ++a) opt.command_line += (a ? " " : "") + std::string(argv[a]);
    if (!output_dir_ok(opt.out_dir, out_given)) return kExitInput;
    install_interrupt_handlers();
    try {
      return run_case(c, opt);
    } catch (const std::exception& e) {
      std::cerr << "sidelaunch: run failed: " << e.what() << "\n";
      return kExitInternal;
    }
  } catch (const std::exception& e) {
    std::cerr << "sidelaunch: error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace sl
