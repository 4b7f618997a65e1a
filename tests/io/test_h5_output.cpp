// Tests of the run output (io/h5_output.hpp): HDF5 layout and values read back, the XDMF
// sidecar checked by tests/io/check_h5.py (h5py + xml.etree), CSV, and abort safety.
#include "io/h5_output.hpp"

#include "io/progress.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("sl_test_io_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

int run_checker(const std::string& h5, const std::string& xmf, const std::string& csv = "") {
  const std::string cmd = "/usr/bin/python3 " SIDELAUNCH_SOURCE_DIR "/tests/io/check_h5.py '" + h5 + "' '" + xmf + "'" +
                          (csv.empty() ? "" : " '" + csv + "'");
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

// A stretched 3D grid, small enough to write instantly.
sl::Grid test_grid() {
  return sl::Grid(sl::Axis::stretched(3, -0.5, 0.5, 1.2), sl::Axis::stretched(5, -0.3, 1.5, 0.9),
                  sl::Axis::uniform(4, -0.246, 0.1));
}

double lin(double x, double y, double z) { return 1.0 + 2.0 * x - 3.0 * y + 0.5 * z; }

// Read a double dataset of (nz, ny, nx) cells.
std::vector<double> read_cells(const std::string& file, const std::string& path, std::size_t n) {
  std::vector<double> v(n, std::nan(""));
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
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
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "<no file>";
  hid_t a = H5Aopen_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  return s.substr(0, s.find('\0'));
}

void write_run(const fs::path& dir, const sl::Grid& g, const std::string& marker, int snapshots) {
  sl::io::RunOutput out(dir.string(), "run", g);
  out.write_metadata({{"version", "test"}, {"date", "now"}, {"threads", "1"}, {"grid", g.describe()}, {"marker", marker}});
  out.write_case("[run]\nt_end = 1.0\n");
  out.set_timeseries_columns({"t", "y_G", "z_G"});
  sl::Field p(g, sl::Where::Cell, "p"), u(g, sl::Where::FaceX, "u"), v(g, sl::Where::FaceY, "v"),
      w(g, sl::Where::FaceZ, "w");
  sl::LabelField lab(g, sl::Where::Cell, "labels");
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
  for (int s = 0; s < snapshots; ++s) {
    out.append_sample({0.1 * s, 0.2 * s, -0.05 * s});
    out.write_snapshot({10L * s, 0.1 * s, {{"p", &p}, {"u", &u}, {"v", &v}, {"w", &w}}, {{"labels", &lab}}});
  }
  out.append_sample({1.0, 2.0, 3.0});
  out.close();
}

}  // namespace

// The complete output passes the Python checker (h5py shapes + every XDMF DataItem exists with
// its stated dimensions), and the values read back are the cell-centre values to round-off
// (a linear function averaged over the two faces of a cell equals its centre value exactly up
// to rounding: tolerance 1e-14 on values of order 5).
TEST(H5Output, WritesGridFieldsTimeseriesAndPassesPythonCheck) {
  const fs::path dir = scratch("write");
  const sl::Grid g = test_grid();
  write_run(dir, g, "first", 3);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string(), csv = (dir / "run.csv").string();
  ASSERT_TRUE(fs::exists(h5));
  ASSERT_TRUE(fs::exists(xmf));
  ASSERT_TRUE(fs::exists(csv));
  EXPECT_FALSE(fs::exists(h5 + ".part"));
  EXPECT_EQ(run_checker(h5, xmf, csv), 0);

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

  // CSV: header plus 4 samples, values round-trip exactly (%.17g).
  std::ifstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header, "t,y_G,z_G");
  int rows = 0;
  while (std::getline(in, line)) {
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(last, "1,2,3");
  fs::remove_all(dir);
}

// The checker itself must reject an XDMF that states wrong dimensions or names a missing dataset.
TEST(H5Output, PythonCheckRejectsWrongXdmf) {
  const fs::path dir = scratch("reject");
  const sl::Grid g = test_grid();
  write_run(dir, g, "x", 2);
  const std::string h5 = (dir / "run.h5").string(), xmf = (dir / "run.xmf").string();
  std::stringstream ss;
  ss << std::ifstream(xmf).rdbuf();
  const std::string good = ss.str();
  ASSERT_EQ(run_checker(h5, xmf), 0);
  std::printf("(the two check_h5 FAIL lines that follow are expected)\n");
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
  fs::remove_all(dir);
}

// An aborted run (RunOutput destroyed without close()) leaves the previous complete output under
// the final names untouched; its own data sit in .part files only.
TEST(H5Output, AbortKeepsPreviousOutput) {
  const fs::path dir = scratch("abort");
  const sl::Grid g = test_grid();
  write_run(dir, g, "good", 1);
  const std::string h5 = (dir / "run.h5").string();
  {
    sl::io::RunOutput out(dir.string(), "run", g);
    out.write_metadata({{"marker", "aborted"}});
    out.set_timeseries_columns({"t"});
    out.append_sample({0.5});
    // no close(): as if an exception unwound the run
  }
  EXPECT_EQ(read_string_attr(h5, "/metadata", "marker"), "good");
  EXPECT_TRUE(fs::exists(h5 + ".part"));
  EXPECT_EQ(run_checker(h5, (dir / "run.xmf").string(), (dir / "run.csv").string()), 0);
  fs::remove_all(dir);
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

// The progress line: ETA from the wall time per simulated second (10 s for 1 of 3 s -> 20 s
// left), quiet unless stderr is a terminal.
TEST(Progress, LineAndTtyRule) {
  const std::string l = sl::io::Progress::line(1.0, 3.0, 120, 2.5e-3, 10.0);
  EXPECT_NE(l.find("t = 1.0000 / 3 s"), std::string::npos) << l;
  EXPECT_NE(l.find("step 120"), std::string::npos) << l;
  EXPECT_NE(l.find("dt = 2.500e-03 s"), std::string::npos) << l;
  EXPECT_NE(l.find("ETA 0:00:20"), std::string::npos) << l;
  EXPECT_EQ(sl::io::Progress(3.0).enabled(), isatty(STDERR_FILENO) != 0);
  EXPECT_FALSE(sl::io::Progress(3.0, 0).enabled());
  EXPECT_TRUE(sl::io::Progress(3.0, 1).enabled());
}

// ParaView itself opens the XDMF sidecar (when ParaView's pvbatch is installed; the Debian
// package `paraview` + `python3-paraview` is not a build dependency, so the test skips without
// it): a rectilinear grid of 3x5x4 = 60 cells, 3 time steps, the arrays p, u, v, w, labels.
TEST(H5Output, ParaViewOpensXdmf) {
  std::string pvbatch;
  for (const char* c : {"/usr/bin/pvbatch", "/usr/bin/pvbatch3.11", "/usr/bin/pvbatch3.12", "/usr/bin/pvbatch3.13"})
    if (fs::exists(c)) {
      pvbatch = c;
      break;
    }
  if (pvbatch.empty()) GTEST_SKIP() << "ParaView's pvbatch is not installed";
  const fs::path dir = scratch("paraview");
  write_run(dir, test_grid(), "pv", 3);
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + pvbatch +
                          " " SIDELAUNCH_SOURCE_DIR "/tests/io/pv_check.py '" + (dir / "run.xmf").string() +
                          "' 60 3 p u v w labels >'" + (dir / "pv.log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(dir / "pv.log");
  for (std::string line; std::getline(log, line);)
    if (line.rfind("pv_check", 0) == 0) std::printf("%s\n", line.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
  fs::remove_all(dir);
}
