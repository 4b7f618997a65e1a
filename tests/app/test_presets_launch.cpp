// Every built-in preset (Van Hooren's cases 1a-12a, 1b-16b, thesis Appendix A) launches with the
// hydrostatic model: the hull enters the water and loses contact with the sleigh at t > 0, and the
// time series reaches phase 3 (free floating). A degenerate preset (a quay below the water, as
// 7a, 5b and 6b were) loses contact at t = 0 or never launches.
#include "config/presets.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The executable: <build>/sidelaunch, or <build>/app/sidelaunch where it used to be built.
std::string binary() {
  const std::string top = SIDELAUNCH_BINARY_DIR "/sidelaunch", app = SIDELAUNCH_BINARY_DIR "/app/sidelaunch";
  return fs::exists(top) ? top : app;
}

std::vector<std::string> split(const std::string& line) {
  // CSV fields; the events' description is quoted and may hold commas.
  std::vector<std::string> out;
  std::string f;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      out.push_back(f);
      f.clear();
    } else if (ch != '\r') {
      f += ch;
    }
  }
  out.push_back(f);
  return out;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(split(line));
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  return -1;
}

}  // namespace

// `sidelaunch run NAME --set run.t_end=1.5` on a coarse grid (40 x 20 cells: the hydrostatic model
// uses the grid only for its F_b/labels output), one thread and an output every 0.5 s (the
// snapshots, not the launch, take the time): about 0.2 s a preset.
TEST(PresetsLaunch, EveryPresetEntersTheWaterAndFloatsFree) {
  const std::string exe = binary();
  ASSERT_TRUE(fs::exists(exe)) << exe;
  const fs::path root = fs::temp_directory_path() / ("sl_test_presets_" + std::to_string(getpid()));
  fs::create_directories(root);
  ASSERT_EQ(sl::config::presets().size(), 30u);
  for (const auto& p : sl::config::presets()) {
    const std::string name(p.name);
    if (name.rfind("draft", 0) == 0) continue;  // the draft tests start afloat (coupled/draft_test.py)
    SCOPED_TRACE("preset " + name);
    const fs::path out = root / name;
    const std::string cmd = "'" + exe + "' run " + name +
                            " --threads 1 --set run.t_end=1.5 --set grid.ny=40 --set grid.nz=20"
                            " --set output.interval=0.5 --out '" + out.string() + "' >'" + (root / "log.txt").string() +
                            "' 2>&1 </dev/null";
    const int st = std::system(cmd.c_str());
    std::ifstream log(root / "log.txt");
    std::stringstream log_text;
    log_text << log.rdbuf();
    // 0: the launch completed; 3 (app/exit_codes.hpp kExitLaunchFailed): it met a risk event, e.g.
    // 3a's fast hull reaching the far wall at 1.43 s, which is a launch too. Not 2 (bad input),
    // 1 or 4 (internal or numerical failure).
    ASSERT_TRUE(WIFEXITED(st)) << cmd;
    const int rc = WEXITSTATUS(st);
    ASSERT_TRUE(rc == 0 || rc == 3) << "exit " << rc << ": " << cmd << "\n" << log_text.str();

    // Events: t,kind,value,description. Water entry and loss of contact (phase 2 -> 3), both after
    // the start: the launch happens rather than starting afloat.
    const auto events = read_csv(out / (name + ".events.csv"));
    ASSERT_FALSE(events.empty());
    const int t_col = column(events[0], "t"), kind_col = column(events[0], "kind");
    ASSERT_GE(t_col, 0);
    ASSERT_GE(kind_col, 0);
    double t_water = -1.0, t_lost = -1.0;
    for (std::size_t k = 1; k < events.size(); ++k) {
      const auto& e = events[k];
      ASSERT_GT(e.size(), static_cast<std::size_t>(std::max(t_col, kind_col)));
      const double t = std::stod(e[static_cast<std::size_t>(t_col)]);
      const std::string& kind = e[static_cast<std::size_t>(kind_col)];
      if (kind == "water_entry" && t_water < 0.0) t_water = t;
      if (kind == "contact_lost" && t_lost < 0.0) t_lost = t;
    }
    EXPECT_GT(t_water, 0.0) << "no water_entry event at t > 0\n" << log_text.str();
    EXPECT_GT(t_lost, 0.0) << "no contact_lost event at t > 0\n" << log_text.str();

    // The time series' phase column reaches 3 (free).
    const auto ts = read_csv(out / (name + ".csv"));
    ASSERT_GT(ts.size(), 1u);
    const int ph = column(ts[0], "phase");
    ASSERT_GE(ph, 0);
    double max_phase = 0.0;
    for (std::size_t k = 1; k < ts.size(); ++k)
      if (ts[k].size() > static_cast<std::size_t>(ph)) max_phase = std::max(max_phase, std::stod(ts[k][static_cast<std::size_t>(ph)]));
    EXPECT_EQ(max_phase, 3.0);
    fs::remove_all(out);
  }
  fs::remove_all(root);
}
