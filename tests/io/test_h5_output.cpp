// Tests of the run output (io/h5_output.hpp): HDF5 layout and values read back, the XDMF
// sidecar checked by tests/io/check_h5.py (h5py + xml.etree), CSV, units and descriptions,
// /status, events, stale results of an earlier run, and what a failed or killed run leaves.
//
// The killed writer is this test binary itself, started again (fork + exec) with
// SL_TEST_IO_WRITER_DIR set: main() then writes snapshots in a loop instead of running tests.
// Exec, not a bare fork: libgomp's thread pool does not survive fork, and the writer uses OpenMP.
#include "io/h5_output.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

extern char** environ;

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("sl_test_io_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

int run_command(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

// tests/io/check_h5.py with options (e.g. "--state running --snapshots 2") on h5, xmf ("-": none
// expected) and optionally the CSV.
int run_checker(const std::string& h5, const std::string& xmf, const std::string& csv = "",
                const std::string& options = "") {
  return run_command("/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py " + options + " '" + h5 + "' '" +
                     xmf + "'" + (csv.empty() ? "" : " '" + csv + "'"));
}

// A stretched 3D grid, small enough to write instantly.
sl::Grid test_grid() {
  return sl::Grid(sl::Axis::stretched(3, -0.5, 0.5, 1.2), sl::Axis::stretched(5, -0.3, 1.5, 0.9),
                  sl::Axis::uniform(4, -0.246, 0.1));
}

double lin(double x, double y, double z) { return 1.0 + 2.0 * x - 3.0 * y + 0.5 * z; }

// p, u, v, w = lin at their locations, labels = (i + j + k) mod 3.
struct TestFields {
  sl::Field p, u, v, w;
  sl::LabelField lab;
  explicit TestFields(const sl::Grid& g)
      : p(g, sl::Where::Cell, "p"), u(g, sl::Where::FaceX, "u"), v(g, sl::Where::FaceY, "v"),
        w(g, sl::Where::FaceZ, "w"), lab(g, sl::Where::Cell, "labels") {
    const int ng = sl::Grid::ng;
    for (int k = -ng; k < g.nz() + ng; ++k)
      for (int j = -ng; j < g.ny() + ng; ++j)
        for (int i = -ng; i < g.nx() + ng; ++i) {
          const double xc = g.x().centre(i), yc = g.y().centre(j), zc = g.z().centre(k);
          p(i, j, k) = lin(xc, yc, zc);
          u(i, j, k) = lin(g.x().face(i + 1), yc, zc);  // u(i) on the x-face between cells i and i+1
          v(i, j, k) = lin(xc, g.y().face(j + 1), zc);
          w(i, j, k) = lin(xc, yc, g.z().face(k + 1));
          lab(i, j, k) = static_cast<std::uint8_t>((i + j + k) % 3);
        }
  }
  sl::io::Snapshot snapshot(long step, double t) const {
    return {step, t, {{"p", &p}, {"u", &u}, {"v", &v}, {"w", &w}}, {{"labels", &lab}}};
  }
};

const std::vector<sl::io::Column> kColumns = {
    {"t", "s", "simulated time"}, {"y_G", "m", "transverse position of G"}, {"z_G", "m", "height of G"}};

void start_run(sl::io::RunOutput& out, const sl::Grid& g, const std::string& marker) {
  out.write_metadata({{"version", "test"}, {"date", "now"}, {"threads", "1"}, {"grid", g.describe()}, {"marker", marker}});
  out.write_case("[run]\nt_end = 1.0\n");
  out.set_t_end(1.0);
}

// A complete run: `snapshots` snapshots, one sample before each and one at the end. Uses the
// names-only time-series overload (unit "unknown").
void write_run(const fs::path& dir, const sl::Grid& g, const std::string& marker, int snapshots) {
  sl::io::RunOutput out(dir.string(), "run", g);
  start_run(out, g, marker);
  out.set_timeseries_columns({"t", "y_G", "z_G"});
  const TestFields f(g);
  for (int s = 0; s < snapshots; ++s) {
    out.append_sample({0.1 * s, 0.2 * s, -0.05 * s});
    out.write_snapshot(f.snapshot(10L * s, 0.1 * s));
  }
  out.append_sample({1.0, 2.0, 3.0});
  out.close();
}

// Opens an output file for reading, also while this process still writes it (HDF5 refuses a
// second open whose file-locking or evict-on-close setting differs from the writer's, which does
// not lock and evicts).
hid_t open_ro(const std::string& file) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, 0, 1);
  H5Pset_evict_on_close(fapl, 1);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  return f;
}

// Read a double dataset of (nz, ny, nx) cells.
std::vector<double> read_cells(const std::string& file, const std::string& path, std::size_t n) {
  std::vector<double> v(n, std::nan(""));
  hid_t f = open_ro(file);
  EXPECT_GE(f, 0);
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0);
  EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  // The fields must be compressed: the dataset's filter pipeline holds shuffle and deflate.
  hid_t pl = H5Dget_create_plist(d);
  EXPECT_EQ(H5Pget_nfilters(pl), 2);
  EXPECT_EQ(H5Pget_layout(pl), H5D_CHUNKED);
  H5Pclose(pl);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

std::string read_string_attr(const std::string& file, const std::string& obj, const std::string& name) {
  hid_t f = open_ro(file);
  if (f < 0) return "<no file>";
  if (H5Aexists_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT) <= 0) {
    H5Fclose(f);
    return "<no attribute>";
  }
  hid_t a = H5Aopen_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  return s.substr(0, s.find('\0'));
}

double read_f64_attr(const std::string& file, const std::string& obj, const std::string& name) {
  double v = std::nan("");
  hid_t f = open_ro(file);
  if (f < 0) return v;
  hid_t a = H5Aopen_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

std::vector<double> read_f64(const std::string& file, const std::string& path) {
  std::vector<double> v;
  hid_t f = open_ro(file);
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

std::vector<std::string> read_strings(const std::string& file, const std::string& path) {
  std::vector<std::string> out;
  hid_t f = open_ro(file);
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  std::vector<char*> p(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)), nullptr);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  if (!p.empty()) {
    EXPECT_GE(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), 0);
    for (char* c : p) out.emplace_back(c ? c : "");
    H5Dvlen_reclaim(t, s, H5P_DEFAULT, p.data());
  }
  H5Tclose(t);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

std::string slurp(const fs::path& p) {
  std::stringstream ss;
  ss << std::ifstream(p).rdbuf();
  return ss.str();
}

int count_lines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// ---- the killed writer -------------------------------------------------------------------

// The writer of the kill tests (run in a fresh process by main()): a run in `dir` that writes
// `samples` samples and one snapshot per loop, forever; with stop_after > 0 it stops after that
// many snapshots, creates <dir>/writer.ready and waits to be killed.
int writer_child(const std::string& dir, int stop_after, int samples) {
  const sl::Grid g = test_grid();
  const TestFields f(g);
  sl::io::RunOutput out(dir, "run", g);
  start_run(out, g, "killed");
  out.set_timeseries_columns(kColumns);
  double t = 0.0;
  for (long s = 0;; ++s) {
    for (int k = 0; k < samples; ++k, t += 1e-3) out.append_sample({t, 0.5 * t, -0.1 * t});
    out.write_snapshot(f.snapshot(s, t));
    if (stop_after > 0 && s + 1 == stop_after) {
      std::ofstream(fs::path(dir) / "writer.ready") << "ready\n";
      for (;;) pause();
    }
  }
}

// Starts the writer in `dir` (fork + exec of this binary); the environment is built before the
// fork, so the child only calls execve.
pid_t spawn_writer(const fs::path& dir, int stop_after) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "SL_TEST_IO_", 11) != 0 && std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.push_back("SL_TEST_IO_WRITER_DIR=" + dir.string());
  env.push_back("SL_TEST_IO_WRITER_STOP=" + std::to_string(stop_after));
  env.push_back("OMP_NUM_THREADS=1");  // two cores shared with other jobs: no spinning team
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::string self = "/proc/self/exe", arg0 = "test_io_writer";
  char* argv[] = {arg0.data(), nullptr};
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    execve(self.c_str(), argv, envp.data());
    _exit(127);
  }
  return pid;
}

// SIGKILL and reap; true if the child was still running (killed by the signal).
bool kill_writer(pid_t pid) {
  kill(pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL;
}

bool wait_for(const fs::path& p, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(p)) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  return true;
}

std::string find_pvbatch() {
  for (const char* c : {"/usr/bin/pvbatch", "/usr/local/bin/pvbatch", "/usr/bin/pvbatch3.11", "/usr/bin/pvbatch3.12",
                        "/usr/bin/pvbatch3.13"})
    if (fs::exists(c)) return c;
  return "";
}

int run_pv_check(const std::string& pvbatch, const fs::path& xmf, const fs::path& log, int ncells, int nsteps,
                 const std::string& arrays) {
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + pvbatch +
                          " " SIDELAUNCH_SOURCE_DIR "/tests/io/pv_check.py '" + xmf.string() + "' " +
                          std::to_string(ncells) + " " + std::to_string(nsteps) + " " + arrays + " >'" +
                          log.string() + "' 2>&1";
  const int rc = run_command(cmd);
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("pv_check", 0) == 0) std::printf("%s\n", line.c_str());
  return rc;
}

}  // namespace

// The test binary's entry point; the writer of the kill tests when SL_TEST_IO_WRITER_DIR is set.
int main(int argc, char** argv) {
  if (const char* dir = std::getenv("SL_TEST_IO_WRITER_DIR")) {
    const char* stop = std::getenv("SL_TEST_IO_WRITER_STOP");
    const char* samples = std::getenv("SL_TEST_IO_WRITER_SAMPLES");  // per snapshot; 20 in the tests
    return writer_child(dir, stop ? std::atoi(stop) : 0, samples ? std::atoi(samples) : 20);
  }
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// The complete output passes the Python checker (h5py shapes, units, /status, every XDMF
// DataItem exists with its stated dimensions), and the values read back are the cell-centre
// values to round-off (a linear function averaged over the two faces of a cell equals its centre
// value exactly up to rounding: tolerance 1e-14 on values of order 5).
TEST(H5Output, WritesGridFieldsTimeseriesAndPassesPythonCheck) {
  const fs::path dir = scratch("write");
  const sl::Grid g = test_grid();
  write_run(dir, g, "first", 3);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string(), csv = (dir / "run.csv").string();
  ASSERT_TRUE(fs::exists(h5));
  ASSERT_TRUE(fs::exists(xmf));
  ASSERT_TRUE(fs::exists(csv));
  for (const char* stray : {"run.h5.tmp", "run.xmf.tmp", "run.h5.part", "run.xmf.part", "run.csv.part"})
    EXPECT_FALSE(fs::exists(dir / stray)) << stray;
  EXPECT_EQ(run_checker(h5, xmf, csv, "--state completed --snapshots 3"), 0);

  const std::size_t n = g.cells();
  for (const char* name : {"p", "u", "v", "w"}) {
    const auto c = read_cells(h5, std::string("/fields/000020/") + name, n);
    double err = 0.0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const std::size_t o = static_cast<std::size_t>(i + g.nx() * (j + g.ny() * k));
          err = std::max(err, std::abs(c[o] - lin(g.x().centre(i), g.y().centre(j), g.z().centre(k))));
        }
    EXPECT_LT(err, 1e-14) << name;
  }
  EXPECT_EQ(read_string_attr(h5, "/metadata", "marker"), "first");
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "completed");
  EXPECT_EQ(read_f64_attr(h5, "/status", "t_reached"), 1.0);  // the last sample's t
  EXPECT_EQ(read_f64_attr(h5, "/status", "t_end"), 1.0);

  // CSV: header plus 4 samples, values round-trip exactly (shortest exact text).
  std::ifstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header, "t,y_G,z_G");
  int rows = 0;
  std::vector<double> y_csv;
  while (std::getline(in, line)) {
    last = line;
    ++rows;
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    y_csv.push_back(std::strtod(line.substr(c1 + 1, c2 - c1 - 1).c_str(), nullptr));
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(last, "1,2,3");
  EXPECT_EQ(y_csv, read_f64(h5, "/timeseries/y_G"));  // bitwise
  fs::remove_all(dir);
}

// The checker itself must reject an XDMF that states wrong dimensions or names a missing
// dataset, a wrong state, a wrong snapshot count and a dataset without a unit.
TEST(H5Output, PythonCheckRejectsWrongXdmfAndMissingDocumentation) {
  const fs::path dir = scratch("reject");
  const sl::Grid g = test_grid();
  write_run(dir, g, "x", 2);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string();
  const std::string good = slurp(xmf);
  ASSERT_EQ(run_checker(h5, xmf), 0);
  std::printf("(the check_h5 FAIL lines that follow are expected)\n");
  std::fflush(stdout);
  // 1) wrong dimensions of a field (nz ny nx = 4 5 3 -> 4 5 2)
  std::string bad = good;
  const auto pos = bad.find("Dimensions=\"4 5 3\"");
  ASSERT_NE(pos, std::string::npos);
  bad.replace(pos, 18, "Dimensions=\"4 5 2\"");
  std::ofstream(xmf, std::ios::trunc) << bad;
  EXPECT_NE(run_checker(h5, xmf), 0);
  // 2) a dataset that does not exist
  bad = good;
  const auto q = bad.find("/fields/000000/p<");
  ASSERT_NE(q, std::string::npos);
  bad.replace(q, 17, "/fields/000000/q<");
  std::ofstream(xmf, std::ios::trunc) << bad;
  EXPECT_NE(run_checker(h5, xmf), 0);
  std::ofstream(xmf, std::ios::trunc) << good;
  // 3) state and snapshot count
  EXPECT_NE(run_checker(h5, xmf, "", "--state running"), 0);
  EXPECT_NE(run_checker(h5, xmf, "", "--snapshots 3"), 0);
  // 4) a dataset without a unit
  {
    hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t d = H5Dopen2(f, "/grid/y", H5P_DEFAULT);
    ASSERT_GE(H5Adelete(d, "unit"), 0);
    H5Dclose(d);
    H5Fclose(f);
  }
  EXPECT_NE(run_checker(h5, xmf), 0);
  fs::remove_all(dir);
}

// (a) After each snapshot the files on disk are a valid output of the run so far, read by
// another process while the run still writes: the XDMF lists exactly the snapshots written, the
// HDF5 file has them, status "running" and every sample appended before the snapshot. Before the
// first snapshot there is no XDMF.
TEST(H5Output, EverySnapshotLeavesAValidOutputOnDisk) {
  const fs::path dir = scratch("live");
  const sl::Grid g = test_grid();
  const TestFields f(g);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string(), csv = (dir / "run.csv").string();
  sl::io::RunOutput out(dir.string(), "run", g);
  start_run(out, g, "live");
  out.set_timeseries_columns(kColumns);
  EXPECT_EQ(run_checker(h5, "-", csv, "--state running --snapshots 0"), 0);
  EXPECT_FALSE(fs::exists(xmf));
  for (int s = 0; s < 4; ++s) {
    for (int k = 0; k < 3; ++k) out.append_sample({0.1 * s + 0.01 * k, 0.0, 0.0});
    out.write_snapshot(f.snapshot(s, 0.1 * s));
    EXPECT_EQ(run_checker(h5, xmf, csv, "--state running --snapshots " + std::to_string(s + 1)), 0) << "snapshot " << s;
    EXPECT_EQ(count_lines(csv), 1 + 3 * (s + 1));
    EXPECT_FALSE(fs::exists(xmf + ".tmp"));
  }
  out.close();
  EXPECT_EQ(run_checker(h5, xmf, csv, "--state completed --snapshots 4"), 0);
  fs::remove_all(dir);
}

// (b) An output destroyed without close() (an exception unwinding the run) leaves its files
// under the final names, marked failed with reason "aborted", with everything written so far.
// A state the run set itself (here "stopped") is kept.
TEST(H5Output, DestroyedWithoutCloseIsMarkedFailed) {
  const fs::path dir = scratch("abort");
  const sl::Grid g = test_grid();
  const TestFields f(g);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string(), csv = (dir / "run.csv").string();
  try {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "aborted");
    out.set_timeseries_columns(kColumns);
    out.append_sample({0.0, 0.0, 0.0});
    out.write_snapshot(f.snapshot(0, 0.0));
    out.append_sample({0.5, 0.1, 0.2});  // pending when the exception unwinds: still written
    throw std::runtime_error("the model failed");
  } catch (const std::runtime_error&) {
  }
  for (const char* stray : {"run.h5.tmp", "run.xmf.tmp", "run.h5.part", "run.xmf.part", "run.csv.part"})
    EXPECT_FALSE(fs::exists(dir / stray)) << stray;
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "failed");
  EXPECT_EQ(read_string_attr(h5, "/status", "reason"), "aborted");
  EXPECT_EQ(read_f64_attr(h5, "/status", "t_reached"), 0.5);
  EXPECT_EQ(read_string_attr(h5, "/metadata", "marker"), "aborted");
  EXPECT_EQ(run_checker(h5, xmf, csv, "--state failed --snapshots 1"), 0);
  EXPECT_EQ(count_lines(csv), 3);

  {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "stopped");
    out.set_status("stopped", 0.25, "quay contact");
  }
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "stopped");
  EXPECT_EQ(read_string_attr(h5, "/status", "reason"), "quay contact");
  EXPECT_FALSE(fs::exists(xmf));  // no snapshot: no XDMF (and the earlier run's is gone)
  fs::remove_all(dir);
}

// (c) A folder with an older finished run of the same stem and the leftovers of killed runs
// (.part, .tmp): once the new RunOutput is constructed, none of the old files remain, and files
// of other stems or other names are untouched.
TEST(H5Output, NewRunReplacesOldResultsOfTheSameStem) {
  const fs::path dir = scratch("stale");
  const sl::Grid g = test_grid();
  write_run(dir, g, "old", 2);
  std::ofstream(dir / "run.events.csv") << "t,kind\n";
  const std::vector<std::string> stale = {"run.h5.part", "run.xmf.part", "run.csv.part", "run.events.csv.part",
                                          "run.h5.tmp", "run.xmf.tmp"};
  const std::vector<std::string> others = {"other.h5", "other.xmf", "run2.h5", "run.notes.txt", "run.h5.bak",
                                           "xrun.csv"};
  for (const auto& n : stale) std::ofstream(dir / n) << "stale\n";
  for (const auto& n : others) std::ofstream(dir / n) << "keep\n";
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    for (const auto& n : stale) EXPECT_FALSE(fs::exists(dir / n)) << n;
    for (const char* n : {"run.xmf", "run.csv", "run.events.csv"}) EXPECT_FALSE(fs::exists(dir / n)) << n;
    for (const auto& n : others) EXPECT_EQ(slurp(dir / n), "keep\n") << n;
    // run.h5 is the new run's: no metadata yet, running
    EXPECT_EQ(read_string_attr((dir / "run.h5").string(), "/metadata", "marker"), "<no attribute>");
    EXPECT_EQ(read_string_attr((dir / "run.h5").string(), "/status", "state"), "running");
    out.close();
  }
  fs::remove_all(dir);
}

// (d) Every dataset carries non-empty unit and description attributes: the grid, the fields
// (built-in table, describe_field, and "unknown" for an undescribed name), the time series
// (Column and the names-only overload), /case and /events. Walked with H5Ovisit here and with
// h5py visititems by the checker; write_attribute adds documentation and refuses a missing path.
TEST(H5Output, EveryDatasetHasUnitAndDescription) {
  const fs::path dir = scratch("describe");
  const sl::Grid g = test_grid();
  const TestFields f(g);
  const std::string h5 = (dir / "run.h5").string();
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "doc");
    out.set_timeseries_columns(kColumns);
    // Written before the first sample: they survive the time-series group's first write.
    out.write_attribute("/timeseries", "phase_codes", "1 = slide, 2 = tilt, 3 = free");
    out.write_attribute("/timeseries/t", "convention", "t = 0 at the release");
    out.write_attribute("/timeseries/z_G", "unit", "mm");  // replaces the Column's unit
    out.describe_field("q", "kg/m^3", "a test density");
    out.append_sample({0.0, 0.0, 0.0});
    sl::io::Snapshot s = f.snapshot(0, 0.0);
    s.fields.push_back({"q", &f.p});
    s.fields.push_back({"mystery", &f.p});
    out.write_snapshot(s);
    out.append_sample({0.1, 0.0, 0.0});
    out.write_events({{0.1, "phase", 2.0, "phase 2 begins"}});
    out.write_attribute("/", "note", "root attribute");
    out.write_attribute("/timeseries/t", "convention", "t = 0 when the hull is released");  // replaced
    EXPECT_THROW(out.write_attribute("/timeseries/nothing", "x", "y"), std::invalid_argument);
    EXPECT_THROW(out.write_attribute("/grid/x/below", "x", "y"), std::invalid_argument);
    out.write_attribute("/metadata", "extra", "kept");  // a key of /metadata: survives the rebuild
    out.write_metadata({{"date", "later"}});
    out.close();
  }
  struct Walk {
    int datasets = 0;
    std::vector<std::string> missing;
  } walk;
  hid_t file = open_ro(h5);
  ASSERT_GE(file, 0);
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t loc, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto* w = static_cast<Walk*>(data);
        if (info->type != H5O_TYPE_DATASET) return 0;
        ++w->datasets;
        for (const char* key : {"unit", "description"}) {
          if (H5Aexists_by_name(loc, name, key, H5P_DEFAULT) <= 0) {
            w->missing.push_back(std::string(name) + ":" + key);
            continue;
          }
          hid_t a = H5Aopen_by_name(loc, name, key, H5P_DEFAULT, H5P_DEFAULT);
          hid_t t = H5Aget_type(a);
          std::string s(H5Tget_size(t), '\0');
          H5Aread(a, t, s.data());
          s = s.substr(0, s.find('\0'));
          if (s.find_first_not_of(' ') == std::string::npos) w->missing.push_back(std::string(name) + ":" + key + " empty");
          H5Tclose(t);
          H5Aclose(a);
        }
        return 0;
      },
      &walk, H5O_INFO_BASIC);
  H5Fclose(file);
  // grid 6 + fields 7 + timeseries 3 + case 1 + events 4
  EXPECT_EQ(walk.datasets, 21);
  EXPECT_TRUE(walk.missing.empty()) << walk.missing.front();
  EXPECT_EQ(read_string_attr(h5, "/fields/000000/p", "unit"), "Pa");
  EXPECT_EQ(read_string_attr(h5, "/fields/000000/u", "unit"), "m/s");
  EXPECT_EQ(read_string_attr(h5, "/fields/000000/q", "unit"), "kg/m^3");
  EXPECT_EQ(read_string_attr(h5, "/fields/000000/q", "description"), "a test density");
  EXPECT_EQ(read_string_attr(h5, "/fields/000000/mystery", "unit"), "unknown");
  EXPECT_NE(read_string_attr(h5, "/fields/000000/labels", "description").find("2 = X"), std::string::npos);
  EXPECT_EQ(read_string_attr(h5, "/grid/x", "unit"), "m");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/y_G", "unit"), "m");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/y_G", "description"), "transverse position of G");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/t", "convention"), "t = 0 when the hull is released");
  EXPECT_EQ(read_string_attr(h5, "/timeseries", "phase_codes"), "1 = slide, 2 = tilt, 3 = free");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/z_G", "unit"), "mm");
  EXPECT_EQ(read_f64(h5, "/timeseries/t"), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(read_string_attr(h5, "/", "note"), "root attribute");
  EXPECT_EQ(read_string_attr(h5, "/metadata", "extra"), "kept");
  EXPECT_EQ(read_string_attr(h5, "/metadata", "date"), "later");
  EXPECT_EQ(read_string_attr(h5, "/metadata", "marker"), "doc");
  EXPECT_EQ(run_checker(h5, (dir / "run.xmf").string(), (dir / "run.csv").string(), "--state completed"), 0);

  // The names-only overload: unit "unknown", still described.
  write_run(dir, g, "names", 1);
  EXPECT_EQ(read_string_attr(h5, "/timeseries/y_G", "unit"), "unknown");
  EXPECT_EQ(run_checker(h5, (dir / "run.xmf").string()), 0);
  fs::remove_all(dir);
}

// (e) Events round-trip (t, kind, value, description), a second call replaces the first, an
// empty list gives empty datasets; descriptions are kept to one line.
TEST(H5Output, EventsRoundTrip) {
  const fs::path dir = scratch("events");
  const sl::Grid g = test_grid();
  const std::string h5 = (dir / "run.h5").string();
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    out.write_events({{0.5, "old", 1.0, "replaced"}});
    out.write_events({{0.125, "phase", 2.0, "phase 2: the cradle tips"},
                      {1.5, "quay_contact", -0.03, "left chine at y = -0.03 m\nbelow the quay"},
                      {2.75, "end", 0.0, "t_end reached — done"}});
    out.close();
  }
  EXPECT_EQ(read_f64(h5, "/events/t"), (std::vector<double>{0.125, 1.5, 2.75}));
  EXPECT_EQ(read_f64(h5, "/events/value"), (std::vector<double>{2.0, -0.03, 0.0}));
  EXPECT_EQ(read_strings(h5, "/events/kind"), (std::vector<std::string>{"phase", "quay_contact", "end"}));
  EXPECT_EQ(read_strings(h5, "/events/description"),
            (std::vector<std::string>{"phase 2: the cradle tips", "left chine at y = -0.03 m below the quay",
                                      "t_end reached — done"}));
  EXPECT_EQ(read_string_attr(h5, "/events/t", "unit"), "s");
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    out.write_events({});
    out.close();
  }
  EXPECT_TRUE(read_f64(h5, "/events/t").empty());
  EXPECT_TRUE(read_strings(h5, "/events/kind").empty());
  fs::remove_all(dir);
}

// /status: set_t_end and set_status write what they are given (the reason on one line, cut to
// its capacity), a negative t_reached keeps the last recorded time, close() keeps a state set
// before it, an unknown state is refused, and calls after close() are errors.
TEST(H5Output, StatusRecordsStateTimesAndReason) {
  const fs::path dir = scratch("status");
  const sl::Grid g = test_grid();
  const TestFields f(g);
  const std::string h5 = (dir / "run.h5").string();
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    EXPECT_EQ(out.state(), "running");
    EXPECT_TRUE(std::isnan(read_f64_attr(h5, "/status", "t_end")));
    out.set_t_end(2.5);
    out.write_snapshot(f.snapshot(0, 0.75));
    EXPECT_EQ(read_f64_attr(h5, "/status", "t_reached"), 0.75);
    EXPECT_THROW(out.set_status("finished", 1.0, ""), std::invalid_argument);
    out.set_status("failed", -1.0, "error: something\nwent wrong");
    EXPECT_EQ(read_f64_attr(h5, "/status", "t_reached"), 0.75);
    // a new attribute (the run's verdict) goes into a rebuilt /status; its fixed-size state,
    // reason and times are still rewritten after it
    out.write_attribute("/status", "verdict", "launch failed: quay contact");
    EXPECT_EQ(read_string_attr(h5, "/status", "verdict"), "launch failed: quay contact");
    EXPECT_EQ(read_string_attr(h5, "/status", "state"), "failed");
    out.set_status("stopped", 1.25, "terminal event quay_contact");
    out.close();
    EXPECT_THROW(out.write_snapshot(f.snapshot(1, 1.0)), std::logic_error);
    EXPECT_THROW(out.set_status("failed", 1.0, ""), std::logic_error);
  }
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "stopped");
  EXPECT_EQ(read_string_attr(h5, "/status", "reason"), "terminal event quay_contact");
  EXPECT_EQ(read_string_attr(h5, "/status", "verdict"), "launch failed: quay contact");
  EXPECT_EQ(read_f64_attr(h5, "/status", "t_reached"), 1.25);
  EXPECT_EQ(read_f64_attr(h5, "/status", "t_end"), 2.5);
  EXPECT_GE(read_f64_attr(h5, "/status", "wall_time_s"), 0.0);
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    out.set_status("interrupted", 0.5, std::string(3000, 'r'));
    out.close();
  }
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "interrupted");
  EXPECT_EQ(read_string_attr(h5, "/status", "reason"), std::string(1024, 'r'));
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    out.close();  // no status set: a run that closes normally completed
  }
  EXPECT_EQ(read_string_attr(h5, "/status", "state"), "completed");
  fs::remove_all(dir);
}

// Samples are buffered, and written (HDF5 and CSV) within 2 s of wall time even without a
// snapshot; appending costs little (the hydrostatic model appends at every step).
TEST(H5Output, SamplesReachTheDiskWithinTwoSeconds) {
  const fs::path dir = scratch("samples");
  const sl::Grid g = test_grid();
  const std::string h5 = (dir / "run.h5").string(), csv = (dir / "run.csv").string();
  sl::io::RunOutput out(dir.string(), "run", g);
  start_run(out, g, "samples");
  std::vector<sl::io::Column> cols = kColumns;
  for (int c = 0; c < 35; ++c) {
    std::string name = "c";
    name += std::to_string(c);  // ("c" + std::to_string(c) trips a false -Wrestrict of GCC 12)
    cols.push_back({name, "1", "a filler column"});
  }
  out.set_timeseries_columns(cols);  // 38 columns, as the hydrostatic model's
  std::vector<double> row(cols.size(), 0.25);
  for (int k = 0; k < 10; ++k) out.append_sample(row);
  EXPECT_EQ(count_lines(csv), 1);  // header only: buffered
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));
  out.append_sample(row);
  EXPECT_EQ(count_lines(csv), 12);
  EXPECT_EQ(run_checker(h5, "-", csv, "--state running --snapshots 0"), 0);

  const int n = 200000;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    row[0] = 1e-4 * k;
    out.append_sample(row);
  }
  const double per_sample_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / n;
  std::printf("append_sample with 38 columns: %.2f us per sample (buffering and writing included)\n", per_sample_us);
  EXPECT_LT(per_sample_us, 50.0);  // some 4-7 us here; a flush per sample would cost far more
  out.close();
  EXPECT_EQ(count_lines(csv), 1 + 11 + n);
  EXPECT_EQ(read_f64(h5, "/timeseries/c7").size(), static_cast<std::size_t>(11 + n));
  fs::remove_all(dir);
}

// The time-series columns hold their rows in one chunk each (io/h5_output.cpp: a column on disk
// never gains space in place). 5000 samples in batches of 700 (each snapshot writes the pending
// ones) pass the capacities 1024, 2048 and 4096: each passing batch rebuilds the group. Every row
// reads back bitwise, every column has one chunk of 8192 rows, and the attributes written on the
// group and on a column before the first sample and after the first rebuild survive the rebuilds.
TEST(H5Output, TimeSeriesColumnsStayInOneChunkThroughRebuilds) {
  const fs::path dir = scratch("rebuild");
  const sl::Grid g = test_grid();
  const TestFields f(g);
  const std::string h5 = (dir / "run.h5").string();
  const int n = 5000;
  auto value = [](int k, int c) { return std::ldexp(1.0, -c) * k + 1.0 / (3.0 + k); };
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "rebuild");
    out.set_timeseries_columns(kColumns);
    out.write_attribute("/timeseries", "phase_codes", "1 = slide");
    for (int k = 0; k < n; ++k) {
      out.append_sample({value(k, 0), value(k, 1), value(k, 2)});
      if (k == 1500) out.write_attribute("/timeseries/z_G", "note", "written after the first rebuild");
      if (k % 700 == 699) out.write_snapshot(f.snapshot(k, 1e-3 * k));
    }
    out.close();
  }
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> v = read_f64(h5, "/timeseries/" + kColumns[static_cast<std::size_t>(c)].name);
    ASSERT_EQ(v.size(), static_cast<std::size_t>(n));
    int wrong = 0;
    for (int k = 0; k < n; ++k) wrong += v[static_cast<std::size_t>(k)] == value(k, c) ? 0 : 1;
    EXPECT_EQ(wrong, 0) << kColumns[static_cast<std::size_t>(c)].name;
  }
  hid_t file = open_ro(h5);
  hid_t ds = H5Dopen2(file, "/timeseries/y_G", H5P_DEFAULT);
  hid_t dcpl = H5Dget_create_plist(ds);
  hsize_t chunk = 0, nchunks = 0;
  EXPECT_EQ(H5Pget_chunk(dcpl, 1, &chunk), 1);
  hid_t space = H5Dget_space(ds);
  EXPECT_GE(H5Dget_num_chunks(ds, space, &nchunks), 0);
  EXPECT_EQ(chunk, 8192u);
  EXPECT_EQ(nchunks, 1u);
  H5Sclose(space);
  H5Pclose(dcpl);
  H5Dclose(ds);
  H5Fclose(file);
  EXPECT_EQ(read_string_attr(h5, "/timeseries", "phase_codes"), "1 = slide");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/z_G", "note"), "written after the first rebuild");
  EXPECT_EQ(read_string_attr(h5, "/timeseries/t", "unit"), "s");
  fs::remove_all(dir);
}

// A restart's time series (RunOutput::adopt_samples): a run's 7 samples are written, its file
// moved aside; a new output adopts the first 5 and appends 2 more. Its HDF5 columns and CSV hold
// bitwise the first 5 (the CSV text equal to the first run's lines) and then the new ones;
// asking for more samples than the previous file has, or for a column it lacks, is refused.
TEST(H5Output, AdoptedSamplesContinueThePreviousOutput) {
  const fs::path dir = scratch("adopt_samples");
  const sl::Grid g = test_grid();
  const std::string h5 = (dir / "run.h5").string(), csv = (dir / "run.csv").string(), prev = (dir / "run.h5.prev").string();
  auto row = [](int k) { return std::vector<double>{0.1 * k + 1.0 / 3.0, std::sqrt(2.0) * k, -std::exp(0.3 * k)}; };
  std::vector<std::string> first_lines;
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "first");
    out.set_timeseries_columns(kColumns);
    for (int k = 0; k < 7; ++k) out.append_sample(row(k));
    out.close();
    std::ifstream f(csv);
    for (std::string line; std::getline(f, line);) first_lines.push_back(line);
  }
  ASSERT_EQ(first_lines.size(), 8u);
  fs::rename(h5, prev);
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    start_run(out, g, "second");
    out.set_timeseries_columns(kColumns);
    out.adopt_samples(prev, 5);
    EXPECT_EQ(out.samples(), 5u);
    for (int k = 10; k < 12; ++k) out.append_sample(row(k));
    out.close();
  }
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::vector<double> v = read_f64(h5, "/timeseries/" + kColumns[c].name);
    ASSERT_EQ(v.size(), 7u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(v[static_cast<std::size_t>(k)], row(k)[c]) << kColumns[c].name << " " << k;
    for (int k = 10; k < 12; ++k) EXPECT_EQ(v[static_cast<std::size_t>(k - 5)], row(k)[c]) << kColumns[c].name << " " << k;
  }
  std::vector<std::string> lines;
  {
    std::ifstream f(csv);
    for (std::string line; std::getline(f, line);) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 8u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(lines[i], first_lines[i]) << i;
  {
    sl::io::RunOutput out(dir.string(), "other", g);
    start_run(out, g, "third");
    out.set_timeseries_columns(kColumns);
    try {
      out.adopt_samples(prev, 8);
      ADD_FAILURE() << "8 of 7 samples adopted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/timeseries/" + kColumns[0].name + " has 7 samples, the checkpoint counts 8"),
                std::string::npos)
          << e.what();
    }
  }
  {
    sl::io::RunOutput out(dir.string(), "other", g);
    start_run(out, g, "fourth");
    out.set_timeseries_columns(std::vector<std::string>{"t", "not_there"});
    try {
      out.adopt_samples(prev, 1);
      ADD_FAILURE() << "a missing column adopted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/timeseries/not_there is missing"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

// (f) A writer killed with SIGKILL at 20 random moments in its first 0.5 s (from the fork),
// and at 10 random moments in the first 40 ms after its output folder appears (the
// constructor, which creates the file, and the first snapshots; the process takes some 80 ms to
// get there): every time, the HDF5 file, if it exists yet, opens with h5py, reads in full and
// passes the checks of a partial output with state "running"; an XDMF, if there is one, lists
// only snapshots that are complete in the HDF5 file (it may lag by the snapshot being written).
// What a kill inside a flush can leave (io/h5_output.cpp) is allowed but counted and printed
// by the checker: time-series columns of unequal length (ts_uneven) and objects that cannot be
// read (h5_unreadable_parts; the datasets the XDMF names must always read). Measured with this
// writer in 800 kills (300 in the first 0.5 s, 200 in the first 40 ms after the folder appears,
// 300 in the first 0.5 s with 1024 samples per snapshot, so that every batch grows the columns
// into a new chunk): no file failed to open, no XDMF was invalid, no object was unreadable, 1
// had uneven columns, 4 a CSV ending in a partial line. (Before the first sample batch rebuilt
// the time-series group, 2 of 200 early kills left a column unreadable.) Those figures are from
// before 680cfde, since which a column never gains a chunk in place: the batches of 1024 samples
// rebuild the group instead. Then a writer killed right after its first snapshot appeared: the
// XDMF exists and is valid.
TEST(H5Output, KilledWriterLeavesReadableFiles) {
  const fs::path base = scratch("killed");
  fs::create_directories(base);
  std::random_device rd;
  const unsigned seed = rd();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> when(0.0, 0.5), early(0.0, 0.04);
  std::string dirs;
  int killed = 0, runs = 0;
  auto one = [&](double delay, bool from_folder) {
    const fs::path dir = base / ("kill_" + std::to_string(runs++));
    const pid_t pid = spawn_writer(dir, 0);
    ASSERT_GT(pid, 0);
    if (from_folder) {
      ASSERT_TRUE(wait_for(dir, 20.0));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    killed += kill_writer(pid) ? 1 : 0;
    std::printf(" %.0f", 1e3 * delay);
    dirs += " '" + dir.string() + "'";
  };
  std::printf("kill moments (seed %u), ms after fork:", seed);
  for (int i = 0; i < 20; ++i) one(when(rng), false);
  std::printf("\nkill moments, ms after the output folder appeared:");
  for (int i = 0; i < 10; ++i) one(early(rng), true);
  std::printf("\n");
  std::fflush(stdout);
  EXPECT_EQ(killed, runs) << "a writer ended before it was killed (see its messages above)";
  EXPECT_EQ(run_command("/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py --killed" + dirs), 0);

  const fs::path dir = base / "after_first";
  const pid_t pid = spawn_writer(dir, 0);
  ASSERT_GT(pid, 0);
  const bool appeared = wait_for(dir / "run.xmf", 20.0);
  EXPECT_TRUE(kill_writer(pid));
  ASSERT_TRUE(appeared);
  EXPECT_EQ(run_checker((dir / "run.h5").string(), (dir / "run.xmf").string(), (dir / "run.csv").string(),
                        "--partial --state running"),
            0);
  fs::remove_all(base);
}

// Face fields are averaged over the two faces of each cell: u = x^2 at the x-faces gives
// (x_{i}^2 + x_{i+1}^2)/2 in cell i (exact arithmetic to 1e-15).
TEST(H5Output, CellCentredAveragesFaces) {
  const sl::Grid g(sl::Axis::uniform(4, 0.0, 1.0), sl::Axis::uniform(1, 0.0, 1.0), sl::Axis::uniform(1, 0.0, 1.0));
  sl::Field u(g, sl::Where::FaceX, "u");
  for (int i = -sl::Grid::ng; i < 4 + sl::Grid::ng; ++i) u(i, 0, 0) = g.x().face(i + 1) * g.x().face(i + 1);
  const auto c = sl::io::cell_centred(u);
  ASSERT_EQ(c.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const double a = g.x().face(i), b = g.x().face(i + 1);
    EXPECT_NEAR(c[static_cast<std::size_t>(i)], 0.5 * (a * a + b * b), 1e-15);
  }
}

// (g) ParaView itself opens the XDMF sidecar (when ParaView's pvbatch is installed; the Debian
// package `paraview` + `python3-paraview` is not a build dependency, so the test skips without
// it): a rectilinear grid of 3x5x4 = 60 cells, 3 time steps, the arrays p, u, v, w, labels; and
// the XDMF of a writer killed (SIGKILL) after its second snapshot: 2 time steps.
TEST(H5Output, ParaViewOpensXdmf) {
  const std::string pvbatch = find_pvbatch();
  if (pvbatch.empty()) GTEST_SKIP() << "ParaView's pvbatch is not installed";
  const fs::path dir = scratch("paraview");
  write_run(dir, test_grid(), "pv", 3);
  EXPECT_EQ(run_pv_check(pvbatch, dir / "run.xmf", dir / "pv.log", 60, 3, "p u v w labels"), 0);

  const fs::path killed = dir / "killed";
  const pid_t pid = spawn_writer(killed, 2);
  ASSERT_GT(pid, 0);
  const bool ready = wait_for(killed / "writer.ready", 20.0);
  EXPECT_TRUE(kill_writer(pid));
  ASSERT_TRUE(ready);
  EXPECT_EQ(run_checker((killed / "run.h5").string(), (killed / "run.xmf").string(), (killed / "run.csv").string(),
                        "--state running --snapshots 2"),
            0);
  EXPECT_EQ(run_pv_check(pvbatch, killed / "run.xmf", dir / "pv_killed.log", 60, 2, "p u v w labels"), 0);
  fs::remove_all(dir);
}
