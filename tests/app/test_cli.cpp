// Tests of the `sidelaunch` executable itself (issue 2, Must show 5): every class of bad input
// exits with 2, names the key, the file and the line on stderr, and creates no output;
// presets list/print round-trip; `run` writes an HDF5/XDMF pair that check_h5.py accepts.
#include "config/presets.hpp"
#include "tests/app/cli_test_util.hpp"

#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using sl::test::kBinary;
using sl::test::slurp;

struct Result {
  int rc = -1;
  std::string out, err;
};

// A scratch folder of this process (created on demand; each test removes it when done).
fs::path scratch_root() { return sl::test::scratch_dir("sl_test_cli"); }

// Run `sidelaunch ARGS` (arguments already shell-quoted where needed) from the scratch folder.
Result run(const std::string& args) {
  const fs::path o = scratch_root() / "stdout.txt", e = scratch_root() / "stderr.txt";
  const std::string cmd = "cd '" + scratch_root().string() + "' && '" + kBinary + "' " + args + " >'" + o.string() +
                          "' 2>'" + e.string() + "' </dev/null";
  Result r;
  r.rc = sl::test::exit_code(std::system(cmd.c_str()));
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

// Without --threads or OMP_NUM_THREADS a run takes one thread per 100000 cells, at least one and
// at most the cores (app/run_case.cpp: two threads were 1.23 times slower than one on the 2D preset
// grid): the 2D preset grid (9600 cells) runs on one thread and says so when there are more
// cores; a 3D grid of 614400 cells (the hydrostatic model, one step) on min(6, cores) threads;
// OMP_NUM_THREADS and --threads still choose.
TEST(Cli, DefaultThreadCountFollowsTheGridSize) {
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int cores = CPU_COUNT(&set);
  const fs::path out = scratch_root() / "out_default_threads";
  auto threads_of = [&](const std::string& env, const std::string& args, std::string& err) {
    const fs::path e = scratch_root() / "stderr_threads.txt";
    const std::string cmd = "cd '" + scratch_root().string() + "' && env -u OMP_NUM_THREADS " + env + " '" + kBinary +
                            "' run 2a --set run.t_end=0.001 " + args + " --out '" + out.string() + "' >/dev/null 2>'" +
                            e.string() + "' </dev/null";
    EXPECT_EQ(sl::test::exit_code(std::system(cmd.c_str())), 0) << cmd;
    err = slurp(e);
    const std::string csv = slurp(out / "2a.summary.csv");
    const std::size_t at = csv.find("\nthreads,");
    return at == std::string::npos ? -1 : std::atoi(csv.c_str() + at + 9);
  };
  std::string err;
  EXPECT_EQ(threads_of("", "", err), 1) << err;
  EXPECT_EQ(contains(err, "1 thread of " + std::to_string(cores) + " cores for 9600 cells"), cores > 1) << err;
  EXPECT_EQ(threads_of("", "--set grid.nx=64 --set grid.ny=160 --set grid.nz=60", err), std::min(6, cores)) << err;
  EXPECT_FALSE(contains(err, "cores for")) << err;
  if (cores > 1) {
    EXPECT_EQ(threads_of("OMP_NUM_THREADS=2", "", err), 2) << err;
    EXPECT_EQ(threads_of("", "--threads 2", err), 2) << err;
    EXPECT_FALSE(contains(err, "cores for")) << err;
  }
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
  ASSERT_EQ(names.size(), 30u);  // Van Hooren's 28 and the two draft tests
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
  const Result r = run("run 2a --set run.t_end=1 --set grid.ny=40 --set grid.nz=20 --threads 1 --out '" + out.string() + "'");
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
  // the run's measured memory: the peak (VmHWM) holds the mapped code, which is megabytes
  const std::string sum = slurp(out / "2a.summary.csv");
  auto number = [&](const std::string& key) {
    const std::size_t at = sum.find("\n" + key + ",");
    return at == std::string::npos ? -1.0 : std::stod(sum.substr(at + key.size() + 2));
  };
  const double peak = number("peak_memory"), code = number("code_memory"), per_cell = number("peak_memory_per_cell");
  EXPECT_GT(code, 1e6) << sum;
  EXPECT_GT(peak, code) << sum;
  EXPECT_NEAR(per_cell, peak / (40.0 * 20.0), 1e-6 * per_cell) << sum;
  EXPECT_NE(r.out.find("sidelaunch: peak memory "), std::string::npos) << r.out;
  fs::remove_all(scratch_root());
}

// The peak memory does not grow with the number of field snapshots: HDF5 evicts a written
// dataset's metadata when it is closed (io/h5_output.cpp). Without it each 8-field snapshot kept
// ~140 KiB (60 snapshots of this 12825-cell grid: +14 MiB, 2 s of simulated time). Not under
// AddressSanitizer, whose quarantine keeps freed memory resident.
TEST(Cli, PeakMemoryDoesNotGrowWithSnapshots) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer keeps freed memory in its quarantine";
#endif
  auto peak = [&](const std::string& interval) {
    const fs::path out = scratch_root() / ("snap_" + interval);
    const Result r = run("run draft-3d --set run.t_end=2 --set grid.nx=15 --set grid.ny=45 --set grid.nz=19 "
                         "--set output.interval=" + interval + " --threads 1 --out '" + out.string() + "'");
    EXPECT_EQ(r.rc, 0) << r.err;
    const std::string sum = slurp(out / "draft-3d.summary.csv");
    const std::size_t at = sum.find("\npeak_memory,");
    return at == std::string::npos ? -1.0 : std::stod(sum.substr(at + 13));
  };
  const double few = peak("2"), many = peak("0.0333");  // 2 and 61 snapshots
  ASSERT_GT(few, 0.0);
  EXPECT_LT(many - few, 3.0 * 1048576.0) << "peak " << few / 1048576.0 << " MiB with 2 snapshots, "
                                          << many / 1048576.0 << " MiB with 61";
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
                         // the chines in the thesis frame, depth below the quay edge: at t = 0 both
                         // lie b_v/2 either side of G (at the edge), h_s = 0.032 m above it; at t = 1 s
                         // the floating hull's chines are below the edge (draft 0.058 m, edge 6 mm up)
                         "ly=f['timeseries/left_chine_y'][()]; lz=f['timeseries/left_chine_z'][()]; "
                         "ry=f['timeseries/right_chine_y'][()]; rz=f['timeseries/right_chine_z'][()]; "
                         "ok=ok and abs(ly[0]+0.235)<1e-12 and abs(ry[0]-0.235)<1e-12 and abs(lz[0]+0.032)<1e-12 "
                         "and abs(rz[0]+0.032)<1e-12 and max(lz[-1],rz[-1])>0.04; "
                         // the summary's keel clearance is the box's lowest corner over the water
                         // (a chine with y > 0) above the canal bed 0.246 m below the edge, in phase 3;
                         // not a chine still over the quay (2a's left one leaves the quay at 0.39 s)
                         "fr=ph==3; d=np.maximum(np.where(ly>0,lz,-1.0),np.where(ry>0,rz,-1.0))[fr]; "
                         "kc=float([r.split(',')[1] for r in open(sys.argv[2]) if r.startswith('min_keel_clearance,')][0]); "
                         "ok=ok and abs(kc-(0.246-d.max()))<1e-9 and 0.09<kc<0.11; "
                         "sys.exit(0 if ok else 1)\" '" + (out / "2a.h5").string() + "' '" +
                         (out / "2a.summary.csv").string() + "'";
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

// ---- issue "A run you can trust" -----------------------------------------------------------------

namespace {

// Run a python snippet on an HDF5 file (argv[1]); true if it exits 0.
bool py_ok(const std::string& code, const fs::path& h5) {
  const fs::path script = scratch_root() / "snippet.py";
  std::ofstream(script, std::ios::trunc) << "import sys, h5py, numpy as np\nf = h5py.File(sys.argv[1], 'r')\n" << code;
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + h5.string() + "'";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

std::string attr_of(const std::string& obj, const std::string& name) {
  return "a = f['" + obj + "'].attrs['" + name + "']\na = a.decode() if isinstance(a, bytes) else str(a)\n";
}

}  // namespace

// The verdict tells the truth (item 2): case 2a with the light damping of the first releases
// (run.damping = [0, 20, 20, 2, 0, 2], before it was fitted to the coupled model) stops at 1.92 s
// on contact with the far quay:
// "launch FAILED" naming the event, exit 3, the HDF5 status "stopped" with the verdict; heel
// extrema are events in phase 2 (tilting) as in phase 3, and the largest one is the time series'
// largest heel; to t = 1 s the same launch is ok (exit 0, "completed").
TEST(CliVerdict, FarQuayContactFailsTheLaunch) {
  const fs::path out = scratch_root() / "verdict";
  const Result r = run("run 2a --set grid.ny=40 --set grid.nz=20 --set 'run.damping=[0,20,20,2,0,2]' --out '" +
                       out.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "launch FAILED: far_contact at t = 1.9")) << r.out;
  EXPECT_FALSE(contains(r.out, "launch ok")) << r.out;
  EXPECT_TRUE(py_ok(attr_of("status", "state") + "assert a == 'stopped', a\n" + attr_of("status", "verdict") +
                        "assert a.startswith('launch failed: far_contact'), a\n"
                        "t = f['status'].attrs['t_reached']\nassert 1.8 < t < 2.0, t\n"
                        "k = [x.decode() if isinstance(x, bytes) else x for x in f['events/kind'][()]]\n"
                        "assert 'far_contact' in k and 'water_entry' in k, k\n"
                        "t = f['events/t'][()]\nv = f['events/value'][()]\n"
                        "lost = t[k.index('contact_lost')]\n"
                        "ext = [(t[i], v[i]) for i in range(len(k)) if k[i] == 'heel_extremum']\n"
                        "print('contact lost', lost, 'extrema', ext)\n"
                        "assert any(te < lost for te, _ in ext), 'no heel extremum while tilting (phase 2)'\n"
                        "phi = f['timeseries/phi_G_thesis'][()]\n"
                        "assert abs(max(e for _, e in ext) - phi.max()) < 2e-3, (ext, phi.max())\n",
                    out / "2a.h5"));
  const Result ok = run("run 2a --set run.t_end=1 --set grid.ny=40 --set grid.nz=20 --out '" + out.string() + "'");
  EXPECT_EQ(ok.rc, 0) << ok.out << ok.err;
  EXPECT_TRUE(contains(ok.out, "launch ok: reached t_end = 1 s with no risk event")) << ok.out;
  EXPECT_TRUE(py_ok(attr_of("status", "state") + "assert a == 'completed', a\n", out / "2a.h5"));
  fs::remove_all(scratch_root());
}

// Every risk event fails the launch: bottom contact (shallow water), heel beyond run.heel_limit.
TEST(CliVerdict, BottomContactAndHeelLimitFail) {
  const fs::path out = scratch_root() / "risk";
  Result r = run("run 2a --set canal.h_w=0.06 --set grid.ny=40 --set grid.nz=20 --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "launch FAILED: ")) << r.out;
  EXPECT_TRUE(contains(r.out, "bottom_contact at t = 0.3")) << r.out;  // every risk event named
  r = run("run 2a --set run.t_end=1 --set run.heel_limit=0.3 --set grid.ny=40 --set grid.nz=20 --out '" +
          out.string() + "'");
  EXPECT_EQ(r.rc, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "launch FAILED: heel_limit at t = 0.")) << r.out;
  EXPECT_TRUE(py_ok(attr_of("status", "state") + "assert a == 'completed', a\n", out / "2a.h5"));
  fs::remove_all(scratch_root());
}

// A hull placed past the far wall or cutting into the quay is bad input (exit 2, nothing written).
TEST(CliBadInput, StartPoseCheckedAgainstTheCanal) {
  const fs::path out = scratch_root() / "pose";
  Result r = run("run 2a --set initial.Y0=5 --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "initial.Y0")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run("check 2a --set initial.beta=-0.6");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "cuts into the quay or slope")) << r.err;
  fs::remove_all(scratch_root());
}

// The hydrostatic model damps only a wet hull (item 6): before the water entry (t = 0.18 s) the
// water force is exactly zero; after it, it is not.
TEST(CliHydrostatic, DryHullFeelsNoWater) {
  const fs::path out = scratch_root() / "dry";
  const Result r = run("run 2a --set run.t_end=0.5 --set grid.ny=40 --set grid.nz=20 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(py_ok("t = f['timeseries/t'][()]\nF = np.abs(f['timeseries/hydro_Fy'][()]) + "
                    "np.abs(f['timeseries/hydro_Fz'][()]) + np.abs(f['timeseries/hydro_Mx'][()])\n"
                    "te = f['events/t'][()][[k == b'water_entry' or k == 'water_entry' for k in f['events/kind'][()]]][0]\n"
                    "print('dry max |F|', F[t < te].max(), 'wet max', F[t > te].max(), 'entry', te)\n"
                    "assert F[t < te].max() == 0.0 and F[t > te].max() > 1.0\n",
                    out / "2a.h5"));
  fs::remove_all(scratch_root());
}

// --out: an empty name and a folder that cannot be created are input errors (exit 2).
TEST(CliBadInput, OutFolderProblemsExitTwo) {
  Result r = run("run 2a --out ''");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--out: empty")) << r.err;
  r = run("run 2a --out /proc/sidelaunch-cannot-be-here");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "cannot create")) << r.err;
  fs::remove_all(scratch_root());
}

// Fluid output times land on the output interval (item 8): 0.005, 0.010, ... not step sums; every
// dataset has a unit and a description; the threads wait passively unless the user says otherwise
// (item 9).
TEST(CliOutput, FluidOutputTimesOnTheIntervalAndSelfDescribing) {
  const fs::path out = scratch_root() / "fluid_times";
  const Result r = run("run 2a --set run.model=fluid --set run.t_end=0.02 --set grid.ny=40 --set grid.nz=20 "
                       "--set output.interval=0.005 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(py_ok("ts = sorted(float(g.attrs['time']) for g in f['fields'].values())\nprint('times', ts)\n"
                    "assert ts == [0.0, 0.005, 0.01, 0.015, 0.02], ts\n"
                    "bad = []\n"
                    "def visit(n, o):\n"
                    "    if isinstance(o, h5py.Dataset) and (not o.attrs.get('unit') or not o.attrs.get('description')):\n"
                    "        bad.append(n)\n"
                    "f.visititems(visit)\nassert not bad, bad\n" +
                        attr_of("metadata", "omp_wait_policy") + "assert a == 'passive', a\n",
                    out / "2a.h5"));
  fs::remove_all(scratch_root());
}

// SIGTERM ends a run cleanly (exit 143): the HDF5 says "interrupted", the XDMF lists what was
// written, check_h5.py accepts the pair.
TEST(CliOutput, SigtermLeavesAValidInterruptedRun) {
  const fs::path out = scratch_root() / "term";
  const fs::path o = scratch_root() / "term_stdout.txt", e = scratch_root() / "term_stderr.txt";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string so = o.string(), se = e.string();
    if (!freopen(so.c_str(), "w", stdout) || !freopen(se.c_str(), "w", stderr)) _exit(99);
    const std::string dir = out.string();
    execl(kBinary.c_str(), kBinary.c_str(), "run", "2a", "--set", "run.model=fluid", "--set", "run.t_end=60", "--set",
          "output.interval=0.05",
          "--out", dir.c_str(), static_cast<char*>(nullptr));
    _exit(98);
  }
  // Wait for the first outputs, then ask it to stop.
  for (int i = 0; i < 600 && !fs::exists(out / "2a.xmf"); ++i) usleep(50000);
  usleep(300000);
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(st), 143) << slurp(e);
  EXPECT_TRUE(py_ok(attr_of("status", "state") + "assert a == 'interrupted', a\n", out / "2a.h5"));
  const std::string cmd = "/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py '" + (out / "2a.h5").string() +
                          "' '" + (out / "2a.xmf").string() + "' '" + (out / "2a.csv").string() + "'";
  const int c = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(c) && WEXITSTATUS(c) == 0);
  fs::remove_all(scratch_root());
}

// Values that would pass and then fail (item 3): `check` and `run` print the memory a run needs;
// a 1024³ fluid grid is refused with the figure (exit 2) instead of dying of bad_alloc minutes
// later; inf and an output interval of 1e-300 are refused.
TEST(CliBadInput, MemoryAndRunawayValuesRefused) {
  Result r = run("check 2a");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "memory: about ")) << r.err;
  const fs::path out = scratch_root() / "huge";
  r = run("run 2a --set run.model=fluid --set grid.nx=1024 --set grid.ny=1024 --set grid.nz=1024 --out '" +
          out.string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "GiB")) << r.err;
  EXPECT_TRUE(contains(r.err, "this machine has")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run("check 2a --set run.t_end=inf");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "run.t_end")) << r.err;
  r = run("check 2a --set output.interval=1e-300");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "output.interval")) << r.err;
  fs::remove_all(scratch_root());
}

// The README's first command execs the one documented executable path, <build>/sidelaunch (item 1:
// it used to exec build/release/sidelaunch while the binary was build/release/app/sidelaunch).
// CI runs `scripts/run` itself (.ci/run); this catches a drift between the script and CMake.
TEST(CliSetup, ScriptsRunExecsTheBuiltExecutable) {
  const std::string script = slurp(SIDELAUNCH_SOURCE_DIR "/scripts/run");
  EXPECT_TRUE(contains(script, "\"$ROOT/build/release/sidelaunch\" run")) << script;
  EXPECT_TRUE(fs::exists(kBinary)) << kBinary;
}

// ctest labels exist as documented (item 10): module labels, `slow` and `heavy`, so
// `ctest -LE slow` leaves the long validations out.
TEST(CliSetup, CtestLabelsExist) {
  auto count = [](const std::string& args) {
    const fs::path o = scratch_root() / "ctest.txt";
    const std::string cmd = "ctest --test-dir '" SIDELAUNCH_BINARY_DIR "' -N " + args + " > '" + o.string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    const std::string text = slurp(o);
    const auto p = text.find("Total Tests: ");
    return p == std::string::npos ? -1 : std::stoi(text.substr(p + 13));
  };
  const int all = count(""), slow = count("-L slow"), heavy = count("-L heavy"), app = count("-L app");
  const int fast = count("-LE slow");
  std::printf("[ctest labels] all %d, slow %d, heavy %d, app %d, not slow %d\n", all, slow, heavy, app, fast);
  EXPECT_GT(slow, 0);
  EXPECT_GT(heavy, 0);
  EXPECT_GT(app, 5);
  EXPECT_EQ(fast + slow, all);
  fs::remove_all(scratch_root());
}

// output.fields acts in the hydrostatic model too (item 4): only the fields asked for are written.
TEST(CliOutput, HydrostaticHonoursOutputFields) {
  const fs::path out = scratch_root() / "fields";
  const Result r = run("run 2a --set run.t_end=0.2 --set output.fields='[\"F_b\"]' --set grid.ny=40 --set grid.nz=20 --out '" +
                       out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(py_ok("names = set()\nfor g in f['fields'].values(): names |= set(g.keys())\n"
                    "print('fields', names)\nassert names == {'F_b'}, names\n"
                    "bad = []\n"
                    "def visit(n, o):\n"
                    "    if isinstance(o, h5py.Dataset) and (not o.attrs.get('unit') or not o.attrs.get('description')):\n"
                    "        bad.append(n)\n"
                    "f.visititems(visit)\nassert not bad, bad\n"
                    "assert 'phase_codes' in f['timeseries'].attrs and 'heel_convention' in f['timeseries'].attrs\n",
                    out / "2a.h5"));
  fs::remove_all(scratch_root());
}

// `sidelaunch hydrostatics`: the 2a box's GM = KB + BM_T − KG (T = m/(ρ l b)) in the table, the
// GZ curve against the wall-sided formula below the bilge emergence, the three files; a bad case
// exits 2 and writes nothing.
TEST(CliHydrostatics, BoxTableGzCurveAndFiles) {
  const fs::path out = scratch_root() / "hyd";
  const Result r = run("hydrostatics 2a --set fluid.rho=1000 --heel-max 30 --heel-step 5 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const double T = 47.8 / (1000.0 * 1.76 * 0.47), GM = T / 2 + 0.47 * 0.47 / (12 * T) - 0.162;
  char want[64];
  std::snprintf(want, sizeof want, "%s%14.6f m", "GM_T = KB + BM_T - KG   ", GM);
  EXPECT_TRUE(contains(r.out, want)) << want << "\n" << r.out;
  std::snprintf(want, sizeof want, "%s%14.6f", "C_B = V / (L B T)       ", 1.0);
  EXPECT_TRUE(contains(r.out, want)) << want << "\n" << r.out;
  for (const char* f : {"hydrostatics.txt", "gz.csv", "gz.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // gz.csv: phi 0, 5, ..., 30; below 13.8 deg GZ equals the wall-sided formula
  std::ifstream csv(out / "gz.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'p') continue;
    double phi = 0, gz = 0, ws = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &phi, &gz, &ws), 3) << line;
    if (phi < 13.0) {
      EXPECT_NEAR(gz, ws, 1e-9) << line;
    }
    if (phi > 20.0) {
      EXPECT_LT(gz, ws) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 7);
  const fs::path bad = scratch_root() / "hyd_bad";
  const Result b = run("hydrostatics 2b --set vessel.C_B=0.99 --out '" + bad.string() + "'");
  EXPECT_EQ(b.rc, 2);
  EXPECT_TRUE(contains(b.err, "vessel.C_B")) << b.err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(scratch_root());
}

// vessel.hull = "stl": a box mesh in millimetres runs the 2a launch as the box does; a mesh with
// an open edge is refused with exit 2, the triangles named, nothing written.
TEST(CliStl, BoxMeshLaunchesAndBadMeshIsRefused) {
  const fs::path dir = scratch_root();
  auto write_box = [&](const fs::path& p, bool drop_one) {
    std::ofstream o(p);
    o << "solid box\n";
    const double lo[3] = {-880, -235, 0}, hi[3] = {880, 235, 228};
    const int q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    int n = 0;
    for (const auto& f : q)
      for (const auto& t : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
        if (drop_one && n++ == 3) continue;
        o << "facet normal 0 0 0\nouter loop\n";
        for (int k : t) o << "vertex " << (k & 1 ? hi[0] : lo[0]) << " " << (k & 2 ? hi[1] : lo[1]) << " " << (k & 4 ? hi[2] : lo[2]) << "\n";
        o << "endloop\nendfacet\n";
      }
    o << "endsolid box\n";
  };
  write_box(dir / "box.stl", false);
  write_box(dir / "open.stl", true);
  const fs::path out = dir / "stl_out", box_out = dir / "box_out";
  const std::string common = " --set run.t_end=1.0 --set grid.ny=40 --set grid.nz=20 --threads 1";
  const Result a = run("run 2a --set vessel.hull=stl --set vessel.stl=box.stl --set vessel.stl_units=mm" + common + " --out '" +
                       out.string() + "'");
  ASSERT_EQ(a.rc, 0) << a.err;
  const Result b = run("run 2a" + common + " --out '" + box_out.string() + "'");
  ASSERT_EQ(b.rc, 0) << b.err;
  // the same launch: the verdict line's heel extrema and y_G agree
  auto summary = [](const std::string& s) { return s.substr(s.find("tilt at")); };
  EXPECT_EQ(summary(a.out).substr(0, 160), summary(b.out).substr(0, 160));
  const fs::path bad = dir / "bad_out";
  const Result c = run("run 2a --set vessel.hull=stl --set vessel.stl=open.stl --set vessel.stl_units=mm --out '" + bad.string() + "'");
  EXPECT_EQ(c.rc, 2);
  EXPECT_TRUE(contains(c.err, "vessel.stl")) << c.err;
  EXPECT_TRUE(contains(c.err, "open edges (3 edges): triangles")) << c.err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(scratch_root());
}

// `sidelaunch study`: three members in their own folders with their resolved cases, the GCI
// table in study.csv and members.csv; the hydrostatic model does not use the grid, so all three
// agree and the study says "grid independent" (the GCI numbers themselves: test_gci.cpp). A
// second study reuses the members; bad grids are refused with exit 2 before anything runs.
TEST(CliStudy, MembersTablesReuseAndBadGrids) {
  const fs::path out = scratch_root() / "study";
  const std::string args = "study 2a --set run.t_end=0.6 --grids 40x15,20x8,80x30 --out '" + out.string() + "'";
  const Result r = run(args);
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  for (const char* m : {"grid-1x80x30", "grid-1x40x15", "grid-1x20x8"}) {
    EXPECT_TRUE(fs::exists(out / m / "case.toml")) << m;
    EXPECT_TRUE(contains(slurp(out / m / "case.toml"), "ny = " + std::string(m).substr(7, 2))) << m;
    EXPECT_TRUE(contains(slurp(out / m / "2a.summary.csv"), "status,completed,")) << m;
  }
  const std::string members = slurp(out / "members.csv");
  EXPECT_TRUE(contains(members, "grid,nx,ny,nz,cells,h,status,wall_s,reused,max_heel,")) << members;
  // finest first
  EXPECT_LT(members.find("grid-1x80x30"), members.find("grid-1x40x15"));
  EXPECT_LT(members.find("grid-1x40x15"), members.find("grid-1x20x8"));
  const std::string study = slurp(out / "study.csv");
  EXPECT_TRUE(contains(study, "max_heel,grid-1x80x30,grid-1x40x15,grid-1x20x8,")) << study;
  EXPECT_TRUE(contains(study, "grid independent")) << study;
  EXPECT_TRUE(contains(r.out, "grid independent")) << r.out;
  EXPECT_TRUE(fs::exists(out / "study_max_heel.png"));
  const Result again = run(args);
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_TRUE(contains(again.out, "already run with this case, reused")) << again.out;
  const std::vector<std::pair<std::string, std::string>> bads = {
      {"--grids 80x30,40x15", "at least 3 grids"},
      {"--grids 80x30,40x15,20y8", "grid '20y8'"},
      {"--grids 80x30,40x15,2x20x8", "mixes 2D"},
      {"--grids 80x30,40x15,40x15", "the same number of cells"},
      {"--refine 3 --ratio 1.05", "--ratio"},
      {"--grids 80x30,40x15,20x3", "grid.nz"}};
  for (const auto& [bad, why] : bads) {
    const fs::path o = scratch_root() / "study_bad";
    const Result b = run("study 2a " + bad + " --out '" + o.string() + "'");
    EXPECT_EQ(b.rc, 2) << bad << "\n" << b.err;
    EXPECT_TRUE(contains(b.err, why)) << bad << "\n" << b.err;
    EXPECT_FALSE(fs::exists(o)) << bad;
    fs::remove_all(o);
  }
  fs::remove_all(scratch_root());
}

// `sidelaunch sweep`: a 2 x 2 sweep with -j 2, each member in its folder with its resolved case;
// `collect` gives one table of all four; the same sweep as a job-array script whose members are
// run by setting SLURM_ARRAY_TASK_ID (no Slurm needed) collects to the same figures. Bad sweeps
// exit 2 before anything is written.
TEST(CliSweep, LocalJobsJobArrayAndCollect) {
  const fs::path out = scratch_root() / "sweep";
  const std::string vary = "--set run.t_end=0.8 --vary sleigh.mu_M=0,0.14 --vary vessel.KG=0.14,0.162";
  const Result r = run("sweep 2a " + vary + " -j 2 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  const std::string sweep = slurp(out / "sweep.csv");
  EXPECT_EQ(sweep, "index,folder,sleigh.mu_M,vessel.KG\n0,m000,0,0.14\n1,m001,0,0.162\n2,m002,0.14,0.14\n3,m003,0.14,0.162\n");
  EXPECT_TRUE(contains(slurp(out / "m002" / "case.toml"), "mu_M = 0.14")) << slurp(out / "m002" / "case.toml");
  EXPECT_TRUE(contains(slurp(out / "m002" / "case.toml"), "KG = 0.14")) << slurp(out / "m002" / "case.toml");
  const std::string local = slurp(out / "collected.csv");
  std::istringstream rows(local);
  std::string line;
  int n = 0;
  std::getline(rows, line);
  EXPECT_TRUE(contains(line, "index,folder,sleigh.mu_M,vessel.KG,status,verdict,max_heel,")) << line;
  while (std::getline(rows, line)) {
    ++n;
    EXPECT_TRUE(contains(line, ",completed,") || contains(line, ",stopped,")) << line;
  }
  EXPECT_EQ(n, 4);
  EXPECT_TRUE(fs::exists(out / "envelope.png"));

  // The job-array script, its members run by index.
  const fs::path arr = scratch_root() / "array", script = scratch_root() / "array.sbatch";
  const Result s = run("sweep 2a " + vary + " --out '" + arr.string() + "' --slurm '" + script.string() + "'");
  ASSERT_EQ(s.rc, 0) << s.err;
  const std::string text = slurp(script);
  EXPECT_TRUE(contains(text, "#SBATCH --array=0-3")) << text;
  EXPECT_TRUE(contains(text, "--index \"$SLURM_ARRAY_TASK_ID\"")) << text;
  EXPECT_FALSE(fs::exists(arr / "m000" / "2a.summary.csv"));
  const Result partial = run("collect '" + arr.string() + "'");
  EXPECT_EQ(partial.rc, 4) << partial.out;  // nothing run yet
  for (int i = 0; i < 4; ++i) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(i) + " bash '" + script.string() + "' >/dev/null 2>&1";
    const int st = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(st) && (WEXITSTATUS(st) == 0 || WEXITSTATUS(st) == 3)) << i;
  }
  const Result c = run("collect '" + arr.string() + "'");
  ASSERT_EQ(c.rc, 0) << c.err << c.out;
  // the same members, the same figures (wall_s, the last column, aside)
  auto strip_wall = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string l, o;
    while (std::getline(in, l)) o += l.substr(0, l.rfind(',')) + "\n";
    return o;
  };
  EXPECT_EQ(strip_wall(slurp(arr / "collected.csv")), strip_wall(local));

  const std::vector<std::pair<std::string, std::string>> bads = {
      {"--vary mu_M", "--vary 'mu_M'"},
      {"--vary sleigh.mu_M=0,,1", "an empty value"},
      {"--vary sleigh.mu_X=0,1", "sleigh.mu_X"},
      {"--vary sleigh.mu_M=0,2", "sleigh.mu_M"},
      {"--vary sleigh.mu_M=0,1 --vary vessel.KG=0.1 --zip", "--zip"},
      {"--vary sleigh.mu_M=0,1 --index 2", "--index 2"}};
  for (const auto& [bad, why] : bads) {
    const fs::path o = scratch_root() / "sweep_bad";
    const Result b = run("sweep 2a " + bad + " --out '" + o.string() + "'");
    EXPECT_EQ(b.rc, 2) << bad << "\n" << b.err;
    EXPECT_TRUE(contains(b.err, why)) << bad << "\n" << b.err;
    EXPECT_FALSE(fs::exists(o)) << bad;
  }
  EXPECT_EQ(run("collect '" + (scratch_root() / "nothing").string() + "'").rc, 2);
  fs::remove_all(scratch_root());
}

// `sidelaunch plot`: the Appendix C figure of a run with another run and a reference CSV
// overlaid, and a field snapshot with the solids' outline; a folder with no run is exit 2.
TEST(CliPlot, LaunchFigureAndFieldSnapshot) {
  const fs::path a = scratch_root() / "plot_a", b = scratch_root() / "plot_b";
  ASSERT_EQ(run("run 2a --set run.t_end=0.6 --out '" + a.string() + "'").rc, 0);
  ASSERT_EQ(run("run 2a --set run.t_end=0.6 --set sleigh.mu_M=0.07 --out '" + b.string() + "'").rc, 0);
  const fs::path ref = write_case("ref.csv", "t,phi_G\n0.3,0.2\n0.5,0.3\n");
  const Result r = run("plot '" + a.string() + "' --compare '" + b.string() + "' --reference '" + ref.string() +
                       "' --times 0.3");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::file_size(a / "2a_launch.png") > 10000) << r.out << r.err;
  EXPECT_TRUE(fs::exists(a / "2a_field_t0.300.png")) << r.out << r.err;
  const Result bad = run("plot '" + (scratch_root() / "nothing").string() + "'");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_TRUE(contains(bad.err, "no such run folder")) << bad.err;
  fs::create_directories(scratch_root() / "empty");
  EXPECT_EQ(run("plot '" + (scratch_root() / "empty").string() + "'").rc, 2);
  fs::remove_all(scratch_root());
}
