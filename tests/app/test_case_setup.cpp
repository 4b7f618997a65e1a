// The forced model's setup in app/case_setup.cpp: make_forced_spec turns [forced] (and the table
// file) into motion::ForcedMotionSpec, make_flow_boundary turns canal.walls into the domain sides.
#include "app/case_setup.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
using sl::config::parse_case;

namespace {
sl::config::Case load(const std::string& text, const std::vector<std::string>& sets = {}) {
  auto r = parse_case(text, "c.toml", "c", sets);
  if (!r.ok()) throw std::runtime_error("the test's case is refused:\n" + r.report());
  return *r.value;
}
}  // namespace

TEST(CaseSetup, ForcedSpecFromTheCase) {
  using Kind = sl::motion::ForcedMotionSpec::Kind;
  const auto h =
      sl::make_forced_spec(load("[run]\nmodel = \"forced\"\n[forced]\namplitude = [0, 0, 0.01, 0.1, 0, 0]\n"
                                "period = [1, 1, 0.8, 1.5, 1, 1]\nphase = [0, 0, 0.3, 0, 0, 0]\nramp = 0.4\n"));
  EXPECT_EQ(h.kind, Kind::Harmonic);
  EXPECT_EQ(h.amplitude[2], 0.01);
  EXPECT_EQ(h.amplitude[3], 0.1);
  EXPECT_EQ(h.period[2], 0.8);
  EXPECT_EQ(h.period[3], 1.5);
  EXPECT_EQ(h.phase[2], 0.3);
  EXPECT_EQ(h.ramp, 0.4);
  EXPECT_TRUE(h.table.empty());

  const auto c = sl::make_forced_spec(load(
      "", {"run.model=forced", "forced.kind=constant", "forced.velocity=[0, 0.1, -0.05]", "forced.omega=[0.3, 0, 0]"}));
  EXPECT_EQ(c.kind, Kind::Constant);
  EXPECT_EQ(c.velocity, sl::Vec3(0.0, 0.1, -0.05));
  EXPECT_EQ(c.omega, sl::Vec3(0.3, 0.0, 0.0));

  const fs::path csv = fs::temp_directory_path() / ("sl_test_case_setup_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.5,0,0.01,0,0,0,0.02\n1,0,0,0,0,0,0\n";
  const auto t =
      sl::make_forced_spec(load("", {"run.model=forced", "forced.kind=table", "forced.table=" + csv.string()}));
  EXPECT_EQ(t.kind, Kind::Table);
  ASSERT_EQ(t.table.size(), 3u);
  EXPECT_EQ(t.table[1][2], 0.01);
  EXPECT_EQ(t.table[1][6], 0.02);
  // The file changed after the case was checked: the run stops with the file and line.
  const auto changed = load("", {"run.model=forced", "forced.kind=table", "forced.table=" + csv.string()});
  std::ofstream(csv) << "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.5,0,0.01,0,0,0\n";
  try {
    sl::make_forced_spec(changed);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(csv.string() + "':3: 6 columns, expected 7"), std::string::npos) << e.what();
  }
  fs::remove(csv);
}

TEST(CaseSetup, FlowBoundaryFromCanalWalls) {
  using sl::SideKind;
  {  // 2D, default no-slip: the x sides free-slip (a 2D run has no shear across x), the rest no-slip
    const auto c = load("", {"run.model=fluid"});
    const sl::FlowBoundary b = sl::make_flow_boundary(c, sl::make_grid(c));
    EXPECT_EQ(b.at(0, 0).kind, SideKind::FreeSlip);
    EXPECT_EQ(b.at(0, 1).kind, SideKind::FreeSlip);
    for (int d = 1; d < 3; ++d)
      for (int hi = 0; hi < 2; ++hi) EXPECT_EQ(b.at(d, hi).kind, SideKind::NoSlip) << d << hi;
  }
  {  // free_slip: every side of a 3D domain
    const auto c = load("", {"run.model=fluid", "canal.walls=free_slip", "grid.nx=16"});
    const sl::FlowBoundary b = sl::make_flow_boundary(c, sl::make_grid(c));
    for (const auto& side : b.side) EXPECT_EQ(side.kind, SideKind::FreeSlip);
  }
  {  // a periodic axis stays periodic
    const auto c = load("", {"run.model=fluid", "canal.walls=free_slip", "grid.nx=16"});
    const sl::Grid g0 = sl::make_grid(c);
    const sl::Grid g(sl::Axis::uniform(16, g0.x().lo(), g0.x().hi(), true), g0.y(), g0.z());
    const sl::FlowBoundary b = sl::make_flow_boundary(c, g);
    EXPECT_EQ(b.at(0, 0).kind, SideKind::Periodic);
    EXPECT_EQ(b.at(0, 1).kind, SideKind::Periodic);
    EXPECT_EQ(b.at(2, 1).kind, SideKind::FreeSlip);
  }
}
