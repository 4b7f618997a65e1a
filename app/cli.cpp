// The `sidelaunch` command line: parses arguments with CLI11, loads and validates the case
// (config/case.hpp: all errors at once, with key, file and line), and only then runs it.
// Exit codes: 0 ok, 2 any input error (before any output exists), 1 a run failure.
#include "app/cli.hpp"

#include "app/run_case.hpp"
#include "app/version.hpp"
#include "config/case.hpp"
#include "config/presets.hpp"
#include "config/schema.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace sl {

namespace {

constexpr int kOk = 0, kRunFailure = 1, kInputError = 2;

// Print the diagnostics; true if the case is usable.
bool report(const config::LoadResult& r) {
  std::cerr << r.report();
  if (!r.ok()) {
    std::cerr << "sidelaunch: " << r.errors() << (r.errors() == 1 ? " error" : " errors") << " in the case; nothing was run\n";
  }
  return r.ok();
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
  run->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 1024));

  auto* list = app.add_subcommand("presets", "list the built-in cases (Van Hooren 1a-16b)");
  auto* show = app.add_subcommand("preset", "print a built-in case file");
  show->add_option("NAME", preset_name, "preset name, e.g. 2a")->required();
  show->add_flag("--resolved", resolved_preset, "print it resolved (every key, defaults filled)");
  auto* keys = app.add_subcommand("keys", "list every case-file key with type, unit, default, range and help");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version or the error
    return code == 0 ? kOk : kInputError;
  }

  try {
    if (list->parsed()) {
      for (const auto& p : config::presets()) std::cout << p.name << "\t" << config::preset_title(p) << "\n";
      return kOk;
    }
    if (keys->parsed()) {
      std::cout << config::schema_reference();
      return kOk;
    }
    if (show->parsed()) {
      const config::Preset* p = config::find_preset(preset_name);
      if (!p) {
        std::vector<std::string_view> names;
        for (const auto& q : config::presets()) names.push_back(q.name);
        const std::string near = config::closest(preset_name, names);
        std::cerr << "sidelaunch: error: no preset '" << preset_name << "'"
                  << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (`sidelaunch presets` lists them)\n";
        return kInputError;
      }
      if (resolved_preset) {
        auto r = config::parse_case(p->text, "preset " + std::string(p->name), std::string(p->name));
        if (!report(r)) return kInputError;
        std::cout << r.value->canonical_toml();
      } else {
        std::cout << p->text;
      }
      return kOk;
    }

    config::LoadResult r = config::load_case(case_arg, sets);
    if (!report(r)) return kInputError;
    const config::Case& c = *r.value;

    if (check->parsed()) {
      if (print_resolved) std::cout << c.canonical_toml();
      const int warnings = static_cast<int>(r.diagnostics.size());
      std::cerr << "sidelaunch: " << c.source() << ": ok" << (warnings ? " (" + std::to_string(warnings) + (warnings == 1 ? " warning)" : " warnings)") : "")
                << "\n";
      return kOk;
    }

    // run
    RunOptions opt;
    opt.out_dir = out_dir.empty() ? (std::filesystem::path("out") / c.name()).string() : out_dir;
    opt.threads = threads;
    for (int a = 0; a < argc; ++a) opt.command_line += (a ? " " : "") + std::string(argv[a]);
    std::error_code ec;
    if (std::filesystem::exists(opt.out_dir, ec) && !std::filesystem::is_directory(opt.out_dir, ec)) {
      std::cerr << "sidelaunch: error: --out " << opt.out_dir << ": exists and is not a directory\n";
      return kInputError;
    }
    try {
      return run_case(c, opt);
    } catch (const std::exception& e) {
      std::cerr << "sidelaunch: run failed: " << e.what() << "\n";
      return kRunFailure;
    }
  } catch (const std::exception& e) {
    std::cerr << "sidelaunch: error: " << e.what() << "\n";
    return kRunFailure;
  }
}

}  // namespace sl
