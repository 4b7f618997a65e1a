// The hull forms' keys in config/ (issue 14): vessel.hull's choices; a form's refusal at the key
// it names; the keys of the forms not chosen warn; the offsets table read relative to the case
// file, checked against l_v, b_v, h_v, its errors with file and line; a fine-ended form refused
// for the 2D flow models; the built hull's volume in the sink warning.
#include "config/case.hpp"
#include "config/hull_case.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using sl::config::Diagnostic;
using sl::config::LoadResult;

namespace {

bool has(const LoadResult& r, Diagnostic::Level level, const std::string& key, const std::string& text) {
  for (const auto& d : r.diagnostics)
    if (d.level == level && d.key == key && d.message.find(text) != std::string::npos) return true;
  return false;
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("sl_test_hull_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// A 2 m barge-like table: 3 stations x 3 waterlines, beam 0.4 m, top waterline 0.2 m.
const char* kTable =
    "# stations x (m), waterlines 0, 0.1, 0.2 m above the keel\n"
    "x, 0, 0.1, 0.2\n"
    "0, 0.1, 0.15, 0.2\n"
    "1, 0.2, 0.2, 0.2\n"
    "2, 0.1, 0.15, 0.2\r\n";

}  // namespace

TEST(HullCase, FormsBuildAndRefuseAtTheirKeys) {
  for (const char* form : {"box", "wigley", "barge", "ship"}) {
    auto r = sl::config::load_case("2a", {std::string("vessel.hull=") + form});
    ASSERT_TRUE(r.ok()) << form << "\n" << r.report();
    const auto hull = sl::config::hull_from_case(*r.value);
    EXPECT_EQ(hull->name(), form);
    EXPECT_GT(hull->volume(), 0.0);
    EXPECT_LE(hull->volume(), 1.76 * 0.47 * 0.228 * (1 + 1e-12));
  }
  auto bad = sl::config::load_case("2b", {"vessel.C_B=0.99"});
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(has(bad, Diagnostic::Level::Error, "vessel.C_B", "must lie in (0, C_M]")) << bad.report();
  auto mid = sl::config::load_case("2b", {"vessel.midbody=0.8"});  // the ends' prismatic coefficient < 0
  EXPECT_TRUE(has(mid, Diagnostic::Level::Error, "vessel.midbody", "leaves the ends a prismatic coefficient")) << mid.report();
  auto rake = sl::config::load_case("2a", {"vessel.hull=barge", "vessel.rake_height=0.3"});
  EXPECT_TRUE(has(rake, Diagnostic::Level::Error, "vessel.rake_height", "depth")) << rake.report();
  auto choice = sl::config::load_case("2a", {"vessel.hull=stl"});
  EXPECT_FALSE(choice.ok());
}

TEST(HullCase, KeysOfOtherFormsWarn) {
  auto r = sl::config::load_case("2a", {"vessel.C_B=0.6", "vessel.bilge_radius=0.02"});
  ASSERT_TRUE(r.ok()) << r.report();
  EXPECT_TRUE(has(r, Diagnostic::Level::Warning, "vessel.C_B", "has no effect with vessel.hull = \"box\" (only ship uses it)"))
      << r.report();
  EXPECT_TRUE(has(r, Diagnostic::Level::Warning, "vessel.bilge_radius", "only barge uses it")) << r.report();
  auto w = sl::config::load_case("2a", {"vessel.hull=barge", "vessel.T=0.1"});
  EXPECT_TRUE(has(w, Diagnostic::Level::Warning, "vessel.T", "(only wigley, ship use it)")) << w.report();
}

TEST(HullCase, TwoDimensionalFlowNeedsAPrismaticHull) {
  auto r = sl::config::load_case("2b", {"run.model=coupled"});
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has(r, Diagnostic::Level::Error, "vessel.hull", "run vessel.hull = \"ship\" in 3D")) << r.report();
  EXPECT_TRUE(sl::config::load_case("2b", {"run.model=coupled", "grid.nx=8"}).ok());
  EXPECT_TRUE(sl::config::load_case("2a", {"run.model=coupled", "vessel.hull=barge", "vessel.bilge_radius=0.03"}).ok());
}

TEST(HullCase, OffsetsTableReadCheckedAndResolved) {
  Scratch s;
  s.write("lines.csv", kTable);
  const std::string base = "[vessel]\nhull = \"offsets\"\noffsets = \"lines.csv\"\nl_v = 2.0\nb_v = 0.4\nh_v = 0.2\nm = 40.0\nKG = 0.1\n"
                           "[sleigh]\nb_s = 0.4\n";
  auto r = sl::config::load_case(s.write("c.toml", base));
  ASSERT_TRUE(r.ok()) << r.report();
  EXPECT_EQ(r.value->s("vessel.offsets"), (s.dir / "lines.csv").lexically_normal().string());
  const auto hull = sl::config::hull_from_case(*r.value);
  EXPECT_NEAR(hull->body_bounds().hi.x() - hull->body_bounds().lo.x(), 2.0, 1e-12);
  // the main dimensions must match the table
  auto m = sl::config::load_case(s.write("m.toml", base), {"vessel.b_v=0.47"});
  EXPECT_TRUE(has(m, Diagnostic::Level::Error, "vessel.b_v", "the offsets table gives 0.4 m")) << m.report();
  // a missing file, a missing key, a bad row: each named
  auto none = sl::config::load_case(s.write("n.toml", base), {"vessel.offsets=nothere.csv"});
  EXPECT_TRUE(has(none, Diagnostic::Level::Error, "vessel.offsets", "cannot open the offsets file")) << none.report();
  auto empty = sl::config::load_case("2a", {"vessel.hull=offsets"});
  EXPECT_TRUE(has(empty, Diagnostic::Level::Error, "vessel.hull", "needs vessel.offsets")) << empty.report();
  s.write("lines.csv", "x, 0, 0.1, 0.2\n0, 0.1, 0.15, 0.2\n1, 0.2, -0.2, 0.2\n");
  auto neg = sl::config::load_case(s.write("c.toml", base));
  EXPECT_TRUE(has(neg, Diagnostic::Level::Error, "vessel.offsets", "lines.csv:3: negative half-breadth")) << neg.report();
}

TEST(HullCase, SinkWarningUsesTheHullsVolume) {
  // The 2a Wigley hull holds 4/9 of its box at the design draft and less above it: 47.8 kg
  // floats in the box (188 kg displaced) but the Wigley of T = 0.03 m holds 0.00904 m3 below T
  // plus the wall-sided part above (2/3 l_v b_v (h_v - T) = 0.109 m3): 0.120 m3, 120 kg in all.
  auto ok = sl::config::load_case("2a", {"vessel.hull=wigley", "vessel.T=0.03"});
  EXPECT_FALSE(has(ok, Diagnostic::Level::Warning, "vessel.m", "it will sink")) << ok.report();
  auto sink = sl::config::load_case("2a", {"vessel.hull=wigley", "vessel.T=0.03", "vessel.m=130", "vessel.KG=0.1"});
  EXPECT_TRUE(has(sink, Diagnostic::Level::Warning, "vessel.m", "it will sink")) << sink.report();
}

TEST(HullCase, StlUnitsOriginAndExtents) {
  Scratch s;
  // a 1.76 x 0.47 x 0.228 box in millimetres, its corner at the file's origin
  std::string stl = "solid box\n";
  const double hi[3] = {1760, 470, 228};
  const int q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : q)
    for (const auto& t : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      stl += "facet normal 0 0 0\nouter loop\n";
      for (int k : t)
        stl += "vertex " + std::to_string(k & 1 ? hi[0] : 0.0) + " " + std::to_string(k & 2 ? hi[1] : 0.0) + " " +
               std::to_string(k & 4 ? hi[2] : 0.0) + "\n";
      stl += "endloop\nendfacet\n";
    }
  stl += "endsolid box\n";
  s.write("box.stl", stl);
  const std::string base = "[vessel]\nhull = \"stl\"\nstl = \"box.stl\"\nstl_units = \"mm\"\n";
  auto r = sl::config::load_case(s.write("c.toml", base));
  ASSERT_TRUE(r.ok()) << r.report();
  EXPECT_EQ(r.value->s("vessel.stl"), (s.dir / "box.stl").lexically_normal().string());
  // auto: midship, centreline, keel at the hull origin; G = (IG, JG, KG) = (0, 0, 0.162) from it
  const auto h = sl::config::hull_from_case(*r.value);
  EXPECT_NEAR(h->body_bounds().lo.x(), -0.88, 1e-12);
  EXPECT_NEAR(h->body_bounds().lo.y(), -0.235, 1e-12);
  EXPECT_NEAR(h->body_bounds().lo.z(), -0.162, 1e-12);
  EXPECT_NEAR(h->volume(), 1.76 * 0.47 * 0.228, 1e-12);
  // file: the file's origin is the hull origin (here the box's corner)
  auto f = sl::config::load_case(s.write("f.toml", base + "stl_origin = \"file\"\nIG = 0.9\nJG = 0.2\n"));
  ASSERT_TRUE(f.ok()) << f.report();
  const auto hf = sl::config::hull_from_case(*f.value);
  EXPECT_NEAR(hf->body_bounds().lo.x(), -0.9, 1e-12);
  EXPECT_NEAR(hf->body_bounds().lo.y(), -0.2, 1e-12);
  auto out = sl::config::load_case(s.write("o.toml", base + "stl_origin = \"file\"\nIG = -0.1\n"));
  EXPECT_TRUE(has(out, Diagnostic::Level::Error, "vessel.IG", "outside the mesh's length or beam")) << out.report();
  // metres: 1000 times too big for l_v etc., each named
  auto m = sl::config::load_case(s.write("m.toml", "[vessel]\nhull = \"stl\"\nstl = \"box.stl\"\n"));
  // (at vessel.stl: the user gave it, not l_v)
  EXPECT_TRUE(has(m, Diagnostic::Level::Error, "vessel.stl", "vessel.l_v = 1.76 m, but the mesh gives 1760 m")) << m.report();
  EXPECT_TRUE(has(m, Diagnostic::Level::Error, "vessel.stl", "vessel.h_v = 0.228 m, but the mesh gives 228 m")) << m.report();
  auto none = sl::config::load_case("2a", {"vessel.hull=stl"});
  EXPECT_TRUE(has(none, Diagnostic::Level::Error, "vessel.hull", "needs vessel.stl")) << none.report();
}
