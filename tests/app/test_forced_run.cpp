// The forced model end to end (issue 11 item 4): a harmonic heave of the 2a box floating in the
// canal runs through `sidelaunch run`, writes the hull pose and wrench columns, and fits the
// heave added mass and damping; a floating hull that does not fit the canal is an input error.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>


namespace {

const std::string kExe = SIDELAUNCH_BINARY_DIR "/sidelaunch";

std::string run(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

const char* kCase = R"([run]
model = "forced"
t_end = 2.0
[vessel]
hull = "box"
[canal]
walls = "free_slip"
[grid]
nx = 1
ny = 100
nz = 32
[forced]
amplitude = [0, 0, 0.01, 0, 0, 0]
period = [1, 1, 1, 1, 1, 1]
ramp = 0.5
fit_skip = 1
[absorb]
y = [0.3, 0.3]
[output]
interval = 1.0
)";

TEST(ForcedRun, HarmonicHeaveFitsAddedMassAndDamping) {
  const std::string dir = ::testing::TempDir() + "forced_run";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/heave.toml") << kCase;
  int code = -1;
  const std::string out = run("cd " + dir + " && OMP_NUM_THREADS=1 " + kExe + " run heave.toml", code);
  ASSERT_EQ(code, 0) << out;
  // "sidelaunch: forced heave: added_mass 2.7e2 kg, damping ... kg/s, restoring 8111.83 N/m, over 1 periods"
  const auto at = out.find("forced heave: added_mass ");
  ASSERT_NE(at, std::string::npos) << out;
  std::istringstream is(out.substr(at + 25));
  double ma = 0.0, b = 0.0;
  std::string unit, word;
  is >> ma >> unit >> word >> b;
  std::printf("forced heave of the 2a box, 2D 100x32: added mass %.1f kg, damping %.1f kg/s\n", ma, b);
  // a box of beam 0.47 m, draft 0.058 m, length 1.76 m at omega = 2 pi: rho B^2 L times 0.3 .. 1.5
  const double scale = 999.63 * 0.47 * 0.47 * 1.76;
  EXPECT_GT(ma, 0.3 * scale);
  EXPECT_LT(ma, 1.5 * scale);
  EXPECT_GT(b, 0.0);
  // restoring rho g A_wp of the hull at its floating draft
  EXPECT_NE(out.find("restoring 8111.8"), std::string::npos) << out;
  // the time series holds the pose and both wrenches
  std::ifstream csv(dir + "/out/heave/heave.csv");
  std::string line, header;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#') {
      header = line;
      break;
    }
  for (const char* col : {"z_G", "Fz_raw", "Fz_filtered", "R_z_raw", "M_x_thesis_filtered", "wetted_area"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
}

TEST(ForcedRun, FloatingHullOutsideTheCanalIsRefused) {
  const std::string dir = ::testing::TempDir() + "forced_bad";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  int code = -1;
  std::ofstream(dir + "/b.toml") << std::string(kCase);
  const std::string o2 = run("cd " + dir + " && " + kExe + " check b.toml --set forced.y0=0.1", code);
  EXPECT_EQ(code, 2) << o2;
  EXPECT_NE(o2.find("forced.y0"), std::string::npos) << o2;
  EXPECT_NE(o2.find("does not fit"), std::string::npos) << o2;
}

}  // namespace
