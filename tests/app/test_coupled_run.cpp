// The coupled model end to end (issue 12): the 2a box section (density 0.25 of the water) released
// at rest 1 cm above its floating draft in the 2D canal, hull and water moving together through
// `sidelaunch run`. Its heave period is that of the mass with the fluid's added mass on the
// hydrostatic stiffness — the forced model's fit of the same box in the same canal gives 2.7e2 kg
// at a 1 s period (tests/app/test_forced_run.cpp) —, the water volume is kept to round-off, the
// quasi-simultaneous coupling needs a few fluid evaluations per step, and the thesis' relaxed
// iteration (3.7) does not converge for so light a body (ω < 2/(1 + m_a/m) ≈ 0.3 would be needed).
#include "tests/app/cli_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

const std::string& kExe = sl::test::kBinary;
using sl::test::slurp;

std::string run(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  code = p ? sl::test::exit_code(st) : -1;
  return out;
}

// The CSV time series: column name -> values (comment lines start with '#').
std::map<std::string, std::vector<double>> read_csv(const std::string& path) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string cell;
    if (names.empty()) {
      while (std::getline(ls, cell, ',')) names.push_back(cell);
      continue;
    }
    for (std::size_t i = 0; std::getline(ls, cell, ',') && i < names.size(); ++i) cols[names[i]].push_back(std::stod(cell));
  }
  return cols;
}

// z_G at rest: the keel at the draft m / (ρ l b) below the still water (z = -0.006 m), G KG above it.
constexpr double kMass = 47.8, kRho = 999.63, kL = 1.76, kB = 0.47, kKG = 0.162, kZw = -0.006;
const double kZeq = kZw - kMass / (kRho * kL * kB) + kKG;

std::string release_case(const char* coupling, double tol = 1e-4) {
  char b[512];
  std::snprintf(b, sizeof b,
                "[run]\nmodel = \"coupled\"\nt_end = 1.4\n[initial]\nstart = \"free\"\nG = [0.75, %.6f]\n"
                "[grid]\nnx = 1\nny = 80\nnz = 30\n[numerics]\ncoupling = \"%s\"\ncoupling_tol = %g\n"
                "[output]\ninterval = 0.7\n",
                kZeq + 0.01, coupling, tol);
  return b;
}

TEST(CoupledRun, LightBoxHeavesWithTheFluidsAddedMass) {
  const std::string dir = ::testing::TempDir() + "coupled_run";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/release.toml") << release_case("quasi-simultaneous");
  int code = -1;
  const std::string out = run("cd " + dir + " && OMP_NUM_THREADS=1 " + kExe + " run release.toml", code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("launch ok"), std::string::npos) << out;
  auto ts = read_csv(dir + "/out/release/release.csv");
  const std::vector<double>& t = ts["t"];
  const std::vector<double>& z = ts["z"];
  ASSERT_GT(t.size(), 100u);
  EXPECT_NEAR(t.back(), 1.4, 1e-12);
  // Coupling: a few evaluations per step (the fluid's added-mass estimate makes it Newton-like).
  double it_sum = 0.0, it_max = 0.0, vol = 0.0;
  for (std::size_t n = 1; n < t.size(); ++n) {
    it_sum += ts["coupling_iterations"][n];
    it_max = std::max(it_max, ts["coupling_iterations"][n]);
    vol = std::max(vol, std::abs(ts["volume_error_rel"][n]));
  }
  const double it_mean = it_sum / static_cast<double>(t.size() - 1);
  std::printf("[coupled release] coupling iterations mean %.2f max %.0f, |volume error| %.2e\n", it_mean, it_max, vol);
  EXPECT_LE(it_mean, 5.0);
  EXPECT_LE(it_max, 10.0);
  EXPECT_LE(vol, 1e-10);
  // Heave: the first trough and the peak after it are half a period apart (their mean is the
  // closed canal's equilibrium, a few mm above the open-water draft: the water level rises as the
  // box sinks in); the period against 2π √((m + m_a)/c), c = ρ g l b, m_a = 270 kg (the forced fit).
  std::size_t lo = 0, hi = 0;
  for (std::size_t n = 0; n < t.size() && t[n] < 0.9; ++n)
    if (z[n] < z[lo]) lo = n;
  for (std::size_t n = lo; n < t.size(); ++n)
    if (z[n] > z[hi] || hi < lo) hi = n;
  ASSERT_GT(lo, 0u);
  ASSERT_LT(hi + 1, t.size()) << "no heave peak after the trough";
  const double period = 2.0 * (t[hi] - t[lo]);
  const double expected = 2.0 * M_PI * std::sqrt((kMass + 270.0) / (kRho * 9.81 * kL * kB));
  std::printf("[coupled release] heave period %.4f s (expected %.4f s), z0 %.4f trough %.4f peak %.4f m\n", period,
              expected, z[0], z[lo], z[hi]);
  EXPECT_NEAR(period, expected, 0.15 * expected);
  // Radiation damps the heave: the peak after the trough stays below the release height.
  EXPECT_LT(z[hi] - z[lo], z[0] - z[lo]);
  EXPECT_GT(z[hi] - z[lo], 0.3 * (z[0] - z[lo]));
}

// The thesis' relaxation (3.7) with ω = 1 diverges for this light body; the run stops with the
// coupling named, exit 4 (numerical failure), the output so far kept.
// The upright box released 1 cm high in the 2D canal (160 x 60, as the launches) heaves for 3 s
// at the largest coupled step (5 ms once the water is calm) and stays upright: at 10 ms the step's
// roll response went unstable after 2 s (a period-2 oscillation of ω_x, |ω_x| up to 0.11 rad/s,
// moment kicks of 50 N m). At the 5 ms cap the symmetric box still rolls a little from round-off
// asymmetry (red-black order, PLIC), and how much is chaotic in the last bits of the solves: over
// seven release heights (0.1082-0.1085 m) and two builds whose solves differ at 1e-7, max |ω_x|
// ranged over 0.020-0.062 rad/s and max |φ| over 0.0013-0.0052 rad; the limits sit above that
// spread and below the unstable step's.
TEST(CoupledRun, FreeBoxStaysUprightAtTheLargestStep) {
  const std::string dir = ::testing::TempDir() + "coupled_upright";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  char sets[256];
  std::snprintf(sets, sizeof sets,
                " --set run.model=coupled --set initial.start=free --set 'initial.G=[0.75,%.6f]' --set run.t_end=3"
                " --set output.interval=3 --out out",
                kZeq + 0.01);
  int code = -1;
  const std::string out = run("cd " + dir + " && OMP_NUM_THREADS=1 " + kExe + " run 2a" + sets, code);
  ASSERT_EQ(code, 0) << out;
  auto ts = read_csv(dir + "/out/2a.csv");
  const std::vector<double>& t = ts["t"];
  ASSERT_GT(t.size(), 300u);
  EXPECT_NEAR(t.back(), 3.0, 1e-12);
  double w_max = 0.0, phi_max = 0.0, dt_max = 0.0;
  for (std::size_t n = 1; n < t.size(); ++n) {
    w_max = std::max(w_max, std::abs(ts["omega_x"][n]));
    phi_max = std::max(phi_max, std::abs(ts["phi_G_thesis"][n]));
    dt_max = std::max(dt_max, t[n] - t[n - 1]);
  }
  std::printf("[coupled upright] %zu steps, largest step %.4f s, max |omega_x| %.4f rad/s, max |phi| %.5f rad\n",
              t.size() - 1, dt_max, w_max, phi_max);
  EXPECT_GT(dt_max, 4.9e-3);  // the calm water allows the largest step
  EXPECT_LE(dt_max, 5e-3 + 1e-12);
  EXPECT_LT(w_max, 0.08);
  EXPECT_LT(phi_max, 0.008);
}

TEST(CoupledRun, RelaxedIterationFailsForALightBody) {
  const std::string dir = ::testing::TempDir() + "coupled_relaxed";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  // At 1e-6 (the quasi-simultaneous iteration meets it in 2-3 evaluations): (3.7) needs ω below
  // 2/(1 + m_a/m) ≈ 0.3 to contract, and its halvings and slow contraction run past the 30
  // iterations of numerics.coupling_max_iter.
  std::ofstream(dir + "/release.toml") << release_case("relaxed", 1e-6);
  int code = -1;
  const std::string out = run("cd " + dir + " && OMP_NUM_THREADS=1 " + kExe + " run release.toml", code);
  EXPECT_EQ(code, 4) << out;
  EXPECT_NE(out.find("the velocity coupling (numerics.coupling = \"relaxed\") did not converge"), std::string::npos)
      << out;
}

}  // namespace


// Case 2a coupled (2D 160 x 60) through the three phases to t = 0.5 s: sliding and tilting dry,
// water entry while tilting, contact lost, free motion; the water volume kept to round-off, a few
// coupling evaluations per step; and the time series bitwise the same with 1 and 2 threads.
TEST(CoupledRun, Case2aThroughThePhasesDeterministic) {
  const std::string dir = ::testing::TempDir() + "coupled_2a";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::string csv[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const std::string out_dir = dir + "/t" + std::to_string(threads);
    int code = -1;
    const std::string out = run("cd " + dir + " && OMP_NUM_THREADS=" + std::to_string(threads) + " " + kExe +
                                    " run 2a --set run.model=coupled --set run.t_end=0.5 --set output.interval=0.25"
                                    " --out " + out_dir,
                                code);
    ASSERT_EQ(code, 0) << out;
    csv[threads - 1] = slurp(out_dir + "/2a.csv");
    if (threads == 2) break;
    const std::string events = slurp(out_dir + "/2a.events.csv");
    for (const char* e : {"slide_to_tilt", "water_entry", "contact_lost", "heel_extremum"})
      EXPECT_NE(events.find(e), std::string::npos) << e << "\n" << events;
    // Heel extrema alternate, each kExtremumSwing (1e-3 rad) or more from the one before: the flat
    // crest after contact loss (its wiggles of 1e-6 rad gave a maximum, a minimum and a maximum
    // within 6 ms) is one maximum.
    {
      std::istringstream ev(events);
      std::string line;
      std::vector<std::pair<double, double>> ext;  // (t, heel)
      int maxima_after_entry = 0;
      while (std::getline(ev, line)) {
        if (line.find(",heel_extremum,") == std::string::npos) continue;
        const double te = std::stod(line.substr(0, line.find(',')));
        const std::size_t v0 = line.find(",heel_extremum,") + 15;
        ext.emplace_back(te, std::stod(line.substr(v0, line.find(',', v0) - v0)));
        if (te > 0.2 && line.find("maximum") != std::string::npos) ++maxima_after_entry;
      }
      for (std::size_t n = 1; n < ext.size(); ++n)
        EXPECT_GE(std::abs(ext[n].second - ext[n - 1].second), 1e-3) << events;
      EXPECT_EQ(maxima_after_entry, 1) << events;
    }
    auto ts = read_csv(out_dir + "/2a.csv");
    const std::vector<double>& t = ts["t"];
    ASSERT_GT(t.size(), 100u);
    EXPECT_NEAR(t.back(), 0.5, 1e-12);
    double it_sum = 0.0, it_max = 0.0, vol = 0.0, phase_max = 0.0;
    for (std::size_t n = 1; n < t.size(); ++n) {
      it_sum += ts["coupling_iterations"][n];
      it_max = std::max(it_max, ts["coupling_iterations"][n]);
      vol = std::max(vol, std::abs(ts["volume_error_rel"][n]));
      phase_max = std::max(phase_max, ts["phase"][n]);
    }
    const double it_mean = it_sum / static_cast<double>(t.size() - 1);
    std::printf("[coupled 2a] %zu steps, coupling iterations mean %.2f max %.0f, |volume error| %.2e\n", t.size() - 1,
                it_mean, it_max, vol);
    EXPECT_EQ(phase_max, 3.0);
    EXPECT_LE(it_mean, 5.0);
    EXPECT_LE(vol, 1e-10);
  }
  EXPECT_FALSE(csv[0].empty());
  EXPECT_TRUE(csv[0] == csv[1]) << "the 1- and 2-thread time series differ";
}
