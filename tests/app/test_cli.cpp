// Tests of the `sidelaunch` executable itself (issue 2, Must show 5): every class of bad input
// exits with 2, names the key, the file and the line on stderr, and creates no output;
// presets list/print round-trip; `run` writes an HDF5/XDMF pair that check_h5.py accepts.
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

const std::string kBinary = SIDELAUNCH_BINARY_DIR "/app/sidelaunch";

struct Result {
  int rc = -1;
  std::string out, err;
};

// A scratch folder of this process (created on demand; each test removes it when done).
fs::path scratch_root() {
  const fs::path q = fs::temp_directory_path() / ("sl_test_cli_" + std::to_string(getpid()));
  fs::create_directories(q);
  return q;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Run `sidelaunch ARGS` (arguments already shell-quoted where needed) from the scratch folder.
Result run(const std::string& args) {
  const fs::path o = scratch_root() / "stdout.txt", e = scratch_root() / "stderr.txt";
  const std::string cmd = "cd '" + scratch_root().string() + "' && '" + kBinary + "' " + args + " >'" + o.string() +
                          "' 2>'" + e.string() + "' </dev/null";
  const int st = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = scratch_root() / name;
  std::ofstream(p, std::ios::trunc) << text;
  return p;
}

bool contains(const std::string& s, const std::string& t) { return s.find(t) != std::string::npos; }

}  // namespace

// Each bad input through `sidelaunch run FILE --out DIR`: exit 2, key + file + line (and the
// did-you-mean where one applies) on stderr, and DIR not created.
TEST(CliBadInput, ExitTwoNamesKeyFileLineAndWritesNothing) {
  ASSERT_TRUE(fs::exists(kBinary)) << kBinary;
  struct Bad {
    std::string file, text, set;
    std::vector<std::string> expect;  // substrings of stderr
  };
  const std::vector<Bad> cases = {
      {"malformed.toml", "[vessel]\nl_v = 1.76\nb_v = = 0.47\n", "", {"malformed.toml:3:", "vessel.b_v", "malformed TOML"}},
      {"unknown.toml", "[vessel]\nm = 47.8\nlenght = 1.76\n", "",
       {"unknown.toml:3:1:", "vessel.lenght", "unknown key", "did you mean 'vessel.l_v'?"}},
      {"typo.toml", "[canal]\nh_ww = 0.24\n", "", {"typo.toml:2:1:", "canal.h_ww", "did you mean 'canal.h_w'?"}},
      {"type.toml", "[sleigh]\n\nV = \"fast\"\n", "", {"type.toml:3:1:", "sleigh.V", "expects a float in m/s"}},
      {"negative.toml", "[vessel]\nb_v = -0.47\n", "", {"negative.toml:2:1:", "vessel.b_v", "must be positive"}},
      {"deep.toml", "[canal]\nh_lc = 0.246\nh_rc = 0.8\nh_w = 0.7\n[grid]\nz_hi = 0.4\n", "",
       {"deep.toml:4:1:", "canal.h_w", "deeper than the domain"}},
      {"good.toml", "[vessel]\nm = 47.8\n", "--set vessel.l_v=abc",
       {"--set vessel.l_v=abc", "vessel.l_v", "expects a float in m, got 'abc'"}},
      {"good2.toml", "[vessel]\nm = 47.8\n", "--set grid.nzz=40", {"--set grid.nzz=40", "did you mean 'grid.nz'?"}},
  };
  for (const auto& b : cases) {
    const fs::path f = write_case(b.file, b.text);
    const fs::path out = scratch_root() / ("out_" + b.file);
    const Result r = run("run '" + f.filename().string() + "' " + b.set + " --out '" + out.string() + "'");
    EXPECT_EQ(r.rc, 2) << b.file << "\n" << r.err;
    for (const auto& e : b.expect) EXPECT_TRUE(contains(r.err, e)) << b.file << ": missing '" << e << "' in\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.file << ": output directory created";
    // `check` says the same and exits 2 too.
    const Result c = run("check '" + f.filename().string() + "' " + b.set);
    EXPECT_EQ(c.rc, 2) << b.file;
    EXPECT_EQ(c.err.substr(0, c.err.find('\n')), r.err.substr(0, r.err.find('\n'))) << b.file;
  }
  // Several errors in one file are all reported.
  const fs::path f = write_case("many.toml", "[vessel]\nlv = 1\nb_v = -1\n[grid]\nny = 2.5\n");
  const Result r = run("check many.toml");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(contains(r.err, "many.toml:2:1: error: vessel.lv")) << r.err;
  EXPECT_TRUE(contains(r.err, "many.toml:3:1: error: vessel.b_v")) << r.err;
  EXPECT_TRUE(contains(r.err, "many.toml:5:1: error: grid.ny")) << r.err;
  EXPECT_TRUE(contains(r.err, "3 errors")) << r.err;
  fs::remove_all(scratch_root());
}

TEST(CliBadInput, UsageErrorsExitTwo) {
  Result r = run("check 2x");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(contains(r.err, "did you mean the preset '2a'?")) << r.err;
  EXPECT_EQ(run("").rc, 2);
  EXPECT_EQ(run("frobnicate").rc, 2);
  const fs::path out = scratch_root() / "out_threads";
  r = run("run 2a --threads 0 --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_FALSE(fs::exists(out));
  r = run("preset 2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(contains(r.err, "did you mean '2a'?")) << r.err;
  const fs::path file = write_case("iamafile", "x");
  r = run("run 2a --out '" + file.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(contains(r.err, "not a directory")) << r.err;
  fs::remove_all(scratch_root());
}

TEST(Cli, VersionAndKeys) {
  Result r = run("--version");
  EXPECT_EQ(r.rc, 0);
  EXPECT_TRUE(contains(r.out, "sidelaunch 0.1.0")) << r.out;
  r = run("keys");
  EXPECT_EQ(r.rc, 0);
  EXPECT_TRUE(contains(r.out, "[vessel]")) << r.out;
  EXPECT_TRUE(contains(r.out, "l_v  (float, m)")) << r.out;
  fs::remove_all(scratch_root());
}

TEST(Cli, PresetsListPrintRoundTrip) {
  const Result list = run("presets");
  ASSERT_EQ(list.rc, 0);
  std::istringstream in(list.out);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line)) names.push_back(line.substr(0, line.find('\t')));
  ASSERT_EQ(names.size(), 28u);
  ASSERT_EQ(names.size(), sl::config::presets().size());
  for (const auto& n : names) {
    const Result p = run("preset " + n);
    ASSERT_EQ(p.rc, 0) << n;
    EXPECT_EQ(p.out, std::string(sl::config::find_preset(n)->text)) << n;
    write_case(n + ".toml", p.out);
    const Result c = run("check " + n + ".toml");
    EXPECT_EQ(c.rc, 0) << n << "\n" << c.err;
    EXPECT_EQ(run("check " + n).rc, 0) << n;
  }
  const Result res = run("preset 2a --resolved");
  ASSERT_EQ(res.rc, 0);
  write_case("2a_resolved.toml", res.out);
  EXPECT_EQ(run("check 2a_resolved.toml").rc, 0);
  EXPECT_TRUE(contains(res.out, "Z0 = 0.194")) << res.out;
  fs::remove_all(scratch_root());
}

TEST(Cli, RunWritesCheckedOutput) {
  const fs::path out = scratch_root() / "run_out";
  const Result r = run("run 2a --set grid.ny=40 --set grid.nz=20 --threads 1 --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 0) << r.err;
  const fs::path h5 = out / "2a.h5", xmf = out / "2a.xmf", csv = out / "2a.csv";
  ASSERT_TRUE(fs::exists(h5)) << r.err;
  ASSERT_TRUE(fs::exists(xmf));
  const std::string cmd = "/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py '" + h5.string() + "' '" +
                          xmf.string() + "' '" + csv.string() + "'";
  const int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  const std::string py = "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1]); c=f['case'][()].decode(); "
                         "sys.exit(0 if 'ny = 40' in c and '--set grid.nz=20' in c and f['grid/y'].shape==(41,) "
                         "and f['metadata'].attrs['threads']==b'1' else 1)\" '" + h5.string() + "'";
  const int st2 = std::system(py.c_str());
  EXPECT_TRUE(WIFEXITED(st2) && WEXITSTATUS(st2) == 0);
  fs::remove_all(scratch_root());
}

// The default model of the presets: the hydrostatic launch (phases 1 -> 2 -> 3 recorded in the
// time series' phase column, events written), and the summary on stdout.
TEST(Cli, HydrostaticLaunchRunsThroughThreePhases) {
  const fs::path out = scratch_root() / "launch_out";
  const Result r = run("run 2a --set run.t_end=1.0 --set grid.ny=40 --set grid.nz=20 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("contact_lost"), std::string::npos) << r.out;
  const std::string py = "/usr/bin/python3 -c \"import h5py,sys,numpy as np; f=h5py.File(sys.argv[1]); "
                         "ph=f['timeseries/phase'][()]; t=f['timeseries/t'][()]; "
                         "ok=np.all(np.diff(ph)>=0) and set(ph.astype(int))=={1,2,3} and abs(t[-1]-1.0)<1e-9; "
                         "sys.exit(0 if ok else 1)\" '" + (out / "2a.h5").string() + "'";
  const int st = std::system(py.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  EXPECT_TRUE(fs::exists(out / "2a.events.csv"));
  fs::remove_all(scratch_root());
}

// The fluid model: still water in the case's canal stays still and keeps its volume; fields,
// XDMF and time series pass the h5py checker.
TEST(Cli, FluidRunKeepsStillWaterStill) {
  const fs::path out = scratch_root() / "fluid_out";
  const Result r = run("run 2a --set run.model=fluid --set run.t_end=0.02 --set grid.ny=40 --set grid.nz=20 "
                       "--set output.interval=0.01 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const fs::path h5 = out / "2a.h5";
  const std::string cmd = "/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py '" + h5.string() + "' '" +
                          (out / "2a.xmf").string() + "' '" + (out / "2a.csv").string() + "'";
  const int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
  // |u| <= 1e-8 m/s (issue 4's still-water bound) and volume to 1e-12 relative
  const std::string py = "/usr/bin/python3 -c \"import h5py,sys,numpy as np; f=h5py.File(sys.argv[1]); "
                         "u=f['timeseries/max_velocity'][()]; e=f['timeseries/volume_error_rel'][()]; "
                         "print('max|u|', u.max(), 'volume', abs(e).max()); "
                         "sys.exit(0 if u.max()<=1e-8 and abs(e).max()<=1e-12 else 1)\" '" + h5.string() + "'";
  const int st2 = std::system(py.c_str());
  EXPECT_TRUE(WIFEXITED(st2) && WEXITSTATUS(st2) == 0);
  fs::remove_all(scratch_root());
}

// A model this version does not run is an input error: exit 2, the key named, nothing written.
TEST(Cli, CoupledModelRefusedBeforeOutput) {
  const fs::path out = scratch_root() / "coupled_out";
  const Result r = run("run 2a --set run.model=coupled --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("run.model"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(scratch_root());
}
