// Tests of the keys of the forced model (issue 11, items 3-5) in config/: run.model = "forced"
// and its [forced] section (defaults, ranges, keys of the kinds not chosen, the CSV table and its
// errors with file and line), numerics.pressure_filter (a key again, no longer refused),
// canal.walls and the absorbing zones [absorb] (derived rate, sizes against the domain).
#include "config/case.hpp"
#include "config/forced_table.hpp"
#include "config/schema.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using sl::config::Diagnostic;
using sl::config::LoadResult;
using sl::config::parse_case;

namespace {

std::string all(const LoadResult& r) { return r.report(); }

// True if some diagnostic of `level` names `key` at `line` (-1: any) with `text` in its message
// (and, if `file` is not empty, in that file).
bool has(const LoadResult& r, Diagnostic::Level level, const std::string& key, int line, const std::string& text,
         const std::string& file = {}) {
  for (const auto& d : r.diagnostics)
    if (d.level == level && d.key == key && (line < 0 || d.line == line) && d.message.find(text) != std::string::npos &&
        (file.empty() || d.file == file))
      return true;
  return false;
}
bool has_error(const LoadResult& r, const std::string& key, int line, const std::string& text,
               const std::string& file = {}) {
  return has(r, Diagnostic::Level::Error, key, line, text, file);
}
bool has_warning(const LoadResult& r, const std::string& key, int line, const std::string& text) {
  return has(r, Diagnostic::Level::Warning, key, line, text);
}
int warnings(const LoadResult& r) { return static_cast<int>(r.diagnostics.size()) - r.errors(); }

// A scratch folder of this test process, removed at the end of each test.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("sl_test_forced_" + std::to_string(::getpid()));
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

const char* kGoodTable =
    "# heave of 1 cm, then back\n"
    "t, x, y, z, roll, pitch, yaw\n"
    "0, 0, 0, 0, 0, 0, 0\n"
    "0.5, 0, 0, 0.01, 0, 0, 0\n"
    "1.0, 0, 0, 0, 0, 0, 0\n"
    "\n";

}  // namespace

// The new keys, their defaults, units and the models they act in; run.model = "forced" is a
// model of this version, and its default motion (harmonic, amplitude 0) warns that nothing moves.
TEST(ForcedCase, DefaultsAndModels) {
  EXPECT_EQ(sl::config::model_bit("forced"), sl::config::kForced);
  EXPECT_EQ(sl::config::kForced, 8);
  EXPECT_TRUE(sl::config::kAllModels & sl::config::kForced);
  auto r = parse_case("", "e.toml", "e");
  ASSERT_TRUE(r.ok()) << all(r);
  const auto& c = *r.value;
  EXPECT_EQ(c.s("forced.kind"), "harmonic");
  EXPECT_EQ(c.list("forced.velocity"), std::vector<double>(3, 0.0));
  EXPECT_EQ(c.list("forced.omega"), std::vector<double>(3, 0.0));
  EXPECT_EQ(c.list("forced.amplitude"), std::vector<double>(6, 0.0));
  EXPECT_EQ(c.list("forced.period"), std::vector<double>(6, 1.0));
  EXPECT_EQ(c.list("forced.phase"), std::vector<double>(6, 0.0));
  EXPECT_EQ(c.s("forced.table"), "");
  EXPECT_EQ(c.f("forced.ramp"), 0.0);
  EXPECT_EQ(c.f("forced.fit_skip"), 2.0);
  EXPECT_FALSE(c.b("numerics.pressure_filter"));
  EXPECT_EQ(c.s("canal.walls"), "no_slip");
  EXPECT_EQ(c.list("absorb.x"), std::vector<double>(2, 0.0));
  EXPECT_EQ(c.list("absorb.y"), std::vector<double>(2, 0.0));
  // absorb.rate = 1.5 sqrt(g / h_w) of case 2a; standard gravity without gravity.
  EXPECT_NEAR(c.f("absorb.rate"), 1.5 * std::sqrt(9.81 / 0.24), 1e-14);
  EXPECT_EQ(c.origin("absorb.rate").kind, sl::config::Origin::Kind::Derived);
  EXPECT_NEAR(parse_case("", "e", "e", {"canal.h_w=0.1", "fluid.g=1.0"}).value->f("absorb.rate"), 1.5 * std::sqrt(10.0),
              1e-14);
  EXPECT_NEAR(parse_case("", "e", "e", {"fluid.g=0"}).value->f("absorb.rate"), 1.5 * std::sqrt(9.81 / 0.24), 1e-14);

  using sl::config::find_decl;
  for (const char* k : {"forced.kind", "forced.velocity", "forced.omega", "forced.amplitude", "forced.period",
                        "forced.phase", "forced.table", "forced.ramp", "forced.fit_skip", "forced.start", "forced.y0"})
    EXPECT_EQ(find_decl(k)->models, sl::config::kForced) << k;
  const std::uint8_t F = sl::config::kFluid | sl::config::kForced | sl::config::kCoupled;
  for (const char* k : {"canal.walls", "absorb.x", "absorb.y", "absorb.rate", "fluid.nu", "water.boxes",
                        "probes.points", "numerics.cfl", "numerics.pressure_solver", "numerics.pressure_tol"})
    EXPECT_EQ(find_decl(k)->models, F) << k;
  EXPECT_EQ(find_decl("numerics.pressure_filter")->models, sl::config::kForced | sl::config::kCoupled);
  // the motion is prescribed, but the floating start's draft is that of vessel.m
  EXPECT_NE(find_decl("vessel.m")->models & sl::config::kForced, 0);
  EXPECT_EQ(find_decl("vessel.i_x")->models & sl::config::kForced, 0);
  EXPECT_EQ(find_decl("forced.start")->models, sl::config::kForced);
  EXPECT_EQ(find_decl("forced.y0")->models, sl::config::kForced);
  EXPECT_EQ(find_decl("forced.velocity")->unit, "m/s");
  EXPECT_EQ(find_decl("forced.omega")->unit, "rad/s");
  EXPECT_EQ(find_decl("forced.period")->unit, "s");
  EXPECT_EQ(find_decl("absorb.rate")->unit, "1/s");
  EXPECT_EQ(find_decl("forced.amplitude")->width, 6);
  EXPECT_EQ(find_decl("absorb.y")->width, 2);

  // `sidelaunch keys` marks the models of each key.
  const std::string ref = sl::config::schema_reference();
  EXPECT_NE(
      ref.find("amplitude  (array of floats, m, rad)  default: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  only with run.model = "
               "\"forced\""),
      std::string::npos)
      << ref;
  EXPECT_NE(ref.find("pressure_filter  (boolean)  default: false  only with run.model = \"forced\""),
            std::string::npos);
  EXPECT_NE(
      ref.find("walls  (string (one of the choices))  default: \"no_slip\"  choices: no_slip free_slip  only with "
               "run.model = \"fluid\" \"forced\""),
      std::string::npos)
      << ref;

  auto f = parse_case("[run]\nmodel = \"forced\"\n", "f.toml", "f");
  ASSERT_TRUE(f.ok()) << all(f);
  EXPECT_EQ(warnings(f), 1) << all(f);
  EXPECT_TRUE(
      has_warning(f, "forced.amplitude", 0, "is zero in every degree of freedom: the hull does not move (default)"))
      << all(f);
  // The canonical text holds the new sections and reads back.
  auto back = parse_case(f.value->canonical_toml(), "canonical", "f");
  ASSERT_TRUE(back.ok()) << all(back);
  for (const auto& d : sl::config::schema()) EXPECT_EQ(back.value->value(d.key), f.value->value(d.key)) << d.key;
}

// Types, widths, ranges and choices of the new keys, with key and line.
TEST(ForcedCase, RangesAndChoices) {
  const char* text =
      "[run]\n"
      "model = \"forced\"\n"
      "[forced]\n"
      "kind = \"harmonc\"\n"                       // 4 misspelt choice
      "period = [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]\n"  // 5 a period of 0
      "amplitude = [0.1, 0.0, 0.0, 0.0, 0.0]\n"    // 6 five elements
      "ramp = -1.0\n"                              // 7
      "fit_skip = -0.5\n"                          // 8
      "velocity = [0.0, nan, 0.0]\n"               // 9
      "[canal]\n"
      "walls = \"free-slip\"\n"  // 11
      "[grid]\n"
      "[absorb]\n"
      "x = [-1.0, 0.0]\n"  // 14
      "rate = 0.0\n"       // 15
      "[numerics]\n"
      "pressure_filter = 1\n";  // 17
  auto r = parse_case(text, "r.toml", "r");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r, "forced.kind", 4, "did you mean \"harmonic\"?")) << all(r);
  EXPECT_TRUE(has_error(r, "forced.period", 5, "element 2: value 0.0 is out of range (0, inf): it must be positive"))
      << all(r);
  EXPECT_TRUE(has_error(r, "forced.amplitude", 6, "of length 6, got 5")) << all(r);
  EXPECT_TRUE(has_error(r, "forced.ramp", 7, "must not be negative")) << all(r);
  EXPECT_TRUE(has_error(r, "forced.fit_skip", 8, "must not be negative")) << all(r);
  EXPECT_TRUE(has_error(r, "forced.velocity", 9, "element 1: must be finite, got nan")) << all(r);
  EXPECT_TRUE(has_error(r, "canal.walls", 11, "did you mean \"free_slip\"?")) << all(r);
  EXPECT_TRUE(has_error(r, "absorb.x", 14, "element 0: value -1.0 is out of range [0, inf): it must not be negative"))
      << all(r);
  EXPECT_TRUE(has_error(r, "absorb.rate", 15, "it must be positive")) << all(r);
  EXPECT_TRUE(has_error(r, "numerics.pressure_filter", 17, "expects a boolean")) << all(r);
  EXPECT_EQ(r.errors(), 10) << all(r);
  // Valid values, by --set too.
  auto ok = parse_case(
      "", "s", "s",
      {"run.model=forced", "forced.kind=constant", "forced.velocity=[0.0, 0.1, 0.0]", "forced.omega=[0.1, 0, 0]",
       "forced.ramp=0.5", "canal.walls=free_slip", "numerics.pressure_filter=true"});
  ASSERT_TRUE(ok.ok()) << all(ok);
  EXPECT_TRUE(ok.diagnostics.empty()) << all(ok);
  EXPECT_EQ(ok.value->s("canal.walls"), "free_slip");
  EXPECT_TRUE(ok.value->b("numerics.pressure_filter"));
}

// Keys of a kind that is not chosen, and keys of the forced model under another model, warn
// with what would use them; the ramp acts with every kind.
TEST(ForcedCase, KeysOfOtherKindsAndModelsWarn) {
  {
    auto r = parse_case(
        "[run]\nmodel = \"forced\"\n[forced]\nvelocity = [0.1, 0.0, 0.0]\nomega = [0.0, 0.0, 0.1]\n"
        "amplitude = [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]\nramp = 0.2\n",
        "h.toml", "h", {"forced.table=motion.csv"});
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_TRUE(has_warning(r, "forced.velocity", 4,
                            "has no effect with forced.kind = \"harmonic\" (only \"constant\" uses it)"))
        << all(r);
    EXPECT_TRUE(has_warning(r, "forced.omega", 5, "has no effect with forced.kind = \"harmonic\"")) << all(r);
    EXPECT_TRUE(
        has_warning(r, "forced.table", -1, "has no effect with forced.kind = \"harmonic\" (only \"table\" uses it)"))
        << all(r);
    EXPECT_EQ(warnings(r), 3) << all(r);  // the missing motion.csv is not read
  }
  {
    auto r = parse_case(
        "[run]\nmodel = \"forced\"\n[forced]\nkind = \"constant\"\nvelocity = [0.0, 0.0, -0.1]\n"
        "amplitude = [0.0, 0.0, 0.01, 0.0, 0.0, 0.0]\nperiod = [1, 1, 2, 1, 1, 1]\nphase = [0, 0, 1, 0, 0, 0]\n"
        "fit_skip = 3.0\nramp = 0.1\n",
        "c.toml", "c");
    ASSERT_TRUE(r.ok()) << all(r);
    for (const auto& [k, line] : std::vector<std::pair<std::string, int>>{
             {"forced.amplitude", 6}, {"forced.period", 7}, {"forced.phase", 8}, {"forced.fit_skip", 9}})
      EXPECT_TRUE(has_warning(r, k, line, "has no effect with forced.kind = \"constant\" (only \"harmonic\" uses it)"))
          << k << "\n"
          << all(r);
    EXPECT_EQ(warnings(r), 4) << all(r);
  }
  {  // a constant motion of zero velocity does not move
    auto r = parse_case("", "z", "z", {"run.model=forced", "forced.kind=constant"});
    EXPECT_TRUE(
        has_warning(r, "forced.velocity", -1, "forced.velocity and forced.omega are zero: the hull does not move"))
        << all(r);
  }
  {  // [forced] and the pressure filter under the other models
    auto r = parse_case("[forced]\nkind = \"constant\"\n[numerics]\npressure_filter = true\n", "m.toml", "m");
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_TRUE(has_warning(r, "forced.kind", 2, "has no effect with run.model = \"hydrostatic\"")) << all(r);
    EXPECT_TRUE(has_warning(r, "numerics.pressure_filter", 4, "has no effect with run.model = \"hydrostatic\""))
        << all(r);
    EXPECT_EQ(warnings(r), 2) << all(r);
    auto fl = parse_case("[numerics]\npressure_filter = true\n[canal]\nwalls = \"free_slip\"\n", "m.toml", "m",
                         {"run.model=fluid"});
    EXPECT_TRUE(has_warning(fl, "numerics.pressure_filter", 2, "has no effect with run.model = \"fluid\"")) << all(fl);
    EXPECT_EQ(warnings(fl), 1) << all(fl);  // canal.walls acts in the flow
    auto hy = parse_case("[canal]\nwalls = \"free_slip\"\n", "m.toml", "m");
    EXPECT_TRUE(has_warning(hy, "canal.walls", 2, "has no effect with run.model = \"hydrostatic\"")) << all(hy);
  }
  {  // numerics.blend without the blend scheme, in the forced model too
    auto r =
        parse_case("", "b", "b", {"run.model=forced", "numerics.blend=0.3", "forced.amplitude=[0, 0, 0.01, 0, 0, 0]"});
    EXPECT_TRUE(has_warning(r, "numerics.blend", -1, "has no effect with numerics.convection = \"upwind\"")) << all(r);
    EXPECT_EQ(warnings(r), 1) << all(r);
  }
}

// The harmonic fit needs a whole period after the skipped ones, and the skipped periods should
// cover the ramp: warnings naming the degrees of freedom.
TEST(ForcedCase, HarmonicFitWindowWarnings) {
  auto r = parse_case(
      "[run]\nmodel = \"forced\"\nt_end = 5.0\n[forced]\namplitude = [0, 0, 0.01, 0.05, 0, 0]\n"
      "period = [1, 1, 1.5, 2, 1, 1]\nramp = 2.5\n",
      "w.toml", "w");
  ASSERT_TRUE(r.ok()) << all(r);
  // z: (2 + 1) 1.5 = 4.5 s <= 5 s, fine; roll: (2 + 1) 2 = 6 s > 5 s.
  EXPECT_TRUE(
      has_warning(r, "run.t_end", 3,
                  "run.t_end = 5 s leaves no whole period after the forced.fit_skip = 2 skipped periods for roll "
                  "(T = 2 s): no added mass and damping are fitted for it"))
      << all(r);
  // z's fit starts at 2 x 1.5 = 3 s, after the 2.5 s ramp; roll's at 4 s.
  EXPECT_FALSE(has_warning(r, "forced.ramp", -1, "")) << all(r);
  auto ramp =
      parse_case("", "w", "w", {"run.model=forced", "forced.amplitude=[0, 0, 0.01, 0, 0, 0]", "forced.ramp=2.5"});
  EXPECT_TRUE(
      has_warning(ramp, "forced.ramp", -1,
                  "the added-mass and damping fit starts inside the ramp (forced.ramp = 2.5 s) for z from t = 2 s: "
                  "the fitted force includes the start"))
      << all(ramp);
  EXPECT_EQ(warnings(ramp), 1) << all(ramp);
  EXPECT_TRUE(
      parse_case("", "w", "w", {"run.model=forced", "forced.amplitude=[0, 0, 0.01, 0, 0, 0]"}).diagnostics.empty());
}

// A valid table: read with its header and comments, the relative path taken from the case
// file's folder and written absolute into the resolved case, which reads back; a warning when
// it ends before the run.
TEST(ForcedCase, TableReadAndPathResolved) {
  Scratch s;
  s.write("motion.csv", kGoodTable);
  const std::string case_path = s.write(
      "heave.toml", "[run]\nmodel = \"forced\"\nt_end = 1.0\n[forced]\nkind = \"table\"\ntable = \"motion.csv\"\n");
  auto r = sl::config::load_case(case_path);
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_TRUE(r.diagnostics.empty()) << all(r);
  const std::string abs = (s.dir / "motion.csv").lexically_normal().string();
  EXPECT_EQ(r.value->s("forced.table"), abs);
  EXPECT_TRUE(r.value->given("forced.table"));
  auto back = parse_case(r.value->canonical_toml(), "/elsewhere/canonical.toml", "heave");
  ASSERT_TRUE(back.ok()) << all(back);
  EXPECT_EQ(back.value->s("forced.table"), abs);

  const auto t = sl::config::read_forced_table(abs);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[1][0], 0.5);
  EXPECT_EQ(t.rows[1][3], 0.01);

  // Units after the names, CRLF line ends, a '+' sign and exponents are fine.
  const std::string crlf =
      s.write("crlf.csv", "t [s],x [m],y,z,roll (rad),Pitch,YAW\r\n0,0,0,0,0,0,0\r\n+2.5e-1,1e-3,0,0,0,0,0\r\n");
  const auto t2 = sl::config::read_forced_table(crlf);
  ASSERT_TRUE(t2.ok()) << t2.problems.front().message;
  EXPECT_EQ(t2.rows[1][0], 0.25);
  EXPECT_EQ(t2.rows[1][1], 1e-3);

  // Ends before run.t_end: a warning at the key.
  auto w = sl::config::load_case(case_path, {"run.t_end=2.0"});
  ASSERT_TRUE(w.ok()) << all(w);
  EXPECT_TRUE(has_warning(w, "forced.table", 6,
                          "the table ends at t = 1 s, before run.t_end = 2 s: the hull then holds the last row's pose"))
      << all(w);
}

// Every class of bad table, each an error naming the CSV file and line (or the case file's line of
// forced.table when the file itself is missing) and what is wrong.
TEST(ForcedCase, TableErrorsNameFileAndLine) {
  Scratch s;
  auto check = [&](const std::string& csv_text) {
    const std::string csv = s.write("bad.csv", csv_text);
    return std::pair{
        parse_case("[run]\nmodel = \"forced\"\n[forced]\nkind = \"table\"\ntable = \"" + csv + "\"\n", "t.toml", "t"),
        csv};
  };
  {  // missing file: at the case file's line of the key
    auto r = parse_case(
        "[run]\nmodel = \"forced\"\n[forced]\nkind = \"table\"\ntable = \"" + (s.dir / "nosuch.csv").string() + "\"\n",
        "t.toml", "t");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors(), 1) << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 5, "nosuch.csv': cannot read the table: no such file", "t.toml"))
        << all(r);
    // A relative path by --set is taken from the working directory, and the message shows both.
    auto rel = parse_case("", "t", "t", {"run.model=forced", "forced.kind=table", "forced.table=no/such.csv"});
    EXPECT_TRUE(has_error(
        rel, "forced.table", -1,
        "'no/such.csv' (" + (fs::current_path() / "no/such.csv").string() + "): cannot read the table: no such file"))
        << all(rel);
    EXPECT_EQ(rel.diagnostics.front().file, "--set forced.table=no/such.csv");
    // A folder is not a table.
    auto dir = parse_case("", "t", "t", {"run.model=forced", "forced.kind=table", "forced.table=" + s.dir.string()});
    EXPECT_TRUE(has_error(dir, "forced.table", -1, "not a regular file")) << all(dir);
  }
  {  // kind = table without a table
    auto r = parse_case("[run]\nmodel = \"forced\"\n[forced]\nkind = \"table\"\n", "t.toml", "t");
    EXPECT_TRUE(has_error(r, "forced.kind", 4, "forced.kind = \"table\" needs forced.table")) << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
  }
  {  // t does not increase
    auto [r, csv] = check("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "forced.table", 4,
                          "t = 0.2 s does not increase (the row before has t = 0.2 s): t must "
                          "increase strictly",
                          csv))
        << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 5, "t = 0.1 s does not increase", csv)) << all(r);
    EXPECT_EQ(r.errors(), 2) << all(r);
    // The report line: FILE:LINE: error: KEY: message.
    EXPECT_NE(r.report().find(csv + ":4: error: forced.table: t = 0.2 s does not increase"), std::string::npos)
        << all(r);
  }
  {  // wrong column counts
    auto [r, csv] = check("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0\n0.2,0,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(r, "forced.table", 3, "6 columns, expected 7 (t, x, y, z, roll, pitch, yaw)", csv)) << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 4, "8 columns, expected 7", csv)) << all(r);
    EXPECT_EQ(r.errors(), 2) << all(r);
  }
  {  // NaN, inf and text in a value
    auto [r, csv] = check(
        "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,nan,0,0,0,0\n0.2,0,0,0,0,0,-inf\n0.3,0,0,0.0.1,0,0,0\n"
        "0.4,0,0,,0,0,0\n0.5,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(r, "forced.table", 3, "column 3 (y): must be finite, got nan", csv)) << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 4, "column 7 (yaw): must be finite, got -inf", csv)) << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 5, "column 4 (z): '0.0.1' is not a number", csv)) << all(r);
    EXPECT_TRUE(has_error(r, "forced.table", 6, "column 4 (z): '' is not a number", csv)) << all(r);
    EXPECT_EQ(r.errors(), 4) << all(r);
  }
  {  // the first t is not 0
    auto [r, csv] = check("t,x,y,z,roll,pitch,yaw\n0.1,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(r, "forced.table", 2, "the first row's t must be 0 (the start of the run), got 0.1 s", csv))
        << all(r);
  }
  {  // a header with the columns in another order, or missing
    auto [r, csv] = check("t,y,x,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(r, "forced.table", 1,
                          "the header must name the columns t, x, y, z, roll, pitch, yaw (in this order), "
                          "got 't,y,x,z,roll,pitch,yaw'",
                          csv))
        << all(r);
    auto [n, csv2] = check("0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n2,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(n, "forced.table", 1, "the header must name the columns", csv2)) << all(n);
  }
  {  // fewer than 2 rows; an empty file
    auto [r, csv] = check("# one row\nt,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n");
    EXPECT_TRUE(has_error(r, "forced.table", 3, "the table has 1 row; at least 2 are needed", csv)) << all(r);
    auto [e, csv2] = check("\n# nothing\n");
    EXPECT_TRUE(has_error(e, "forced.table", 5, "bad.csv': the table is empty: expected a header line", "t.toml"))
        << all(e);
  }
  {  // at most kMaxTableProblems listed
    std::string text = "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n";
    for (int k = 0; k < 30; ++k) text += "1,x,0,0,0,0,0\n";
    auto [r, csv] = check(text);
    EXPECT_EQ(r.errors(), sl::config::kMaxTableProblems) << all(r);
    EXPECT_NE(r.report().find("(more problems follow; fix these first)"), std::string::npos) << all(r);
  }
}

// The absorbing zones: along x only in 3D (a warning in 2D), together shorter than the domain
// (an error naming the key), a warning when one reaches the hull's start position or when the
// rate is given without a zone.
TEST(ForcedCase, AbsorbingZonesChecked) {
  {  // 2D: absorb.x does nothing
    auto r = parse_case("[run]\nmodel = \"fluid\"\n[absorb]\nx = [0.1, 0.0]\n", "a.toml", "a");
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_TRUE(has_warning(r, "absorb.x", 4, "has no effect in a 2D run (grid.nx = 1)")) << all(r);
    EXPECT_EQ(warnings(r), 1) << all(r);
  }
  {  // y: the default domain spans y = -0.47..1.5 m (1.97 m); zones of 0.5 + 1.5 m leave nothing
    auto r =
        parse_case("[run]\nmodel = \"forced\"\n[forced]\namplitude = [0, 0, 0.01, 0, 0, 0]\n[absorb]\ny = [0.5, 1.5]\n",
                   "a.toml", "a");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "absorb.y", 6,
                          "the absorbing zones (absorb.y = [0.5, 1.5] m) are together as long as the domain "
                          "along y or longer (grid.y_hi - grid.y_lo = 1.97 m)"))
        << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
  }
  {  // 3D x zones of the 8.5 m canal: fine clear of the 1.76 m hull, a warning reaching it
    auto ok = parse_case("", "a", "a", {"run.model=fluid", "grid.nx=40", "absorb.x=[2.0, 2.0]", "absorb.y=[0.0, 0.5]"});
    ASSERT_TRUE(ok.ok()) << all(ok);
    EXPECT_TRUE(ok.diagnostics.empty()) << all(ok);
    auto reach =
        parse_case("", "a", "a", {"run.model=fluid", "grid.nx=40", "absorb.x=[3.5, 0.0]", "absorb.y=[0.0, 1.4]"});
    ASSERT_TRUE(reach.ok()) << all(reach);
    EXPECT_TRUE(has_warning(reach, "absorb.x", -1,
                            "the absorbing zone at the low x end (x < -0.75 m) reaches the vessel at its "
                            "start position (x = -0.88..0.88 m): it damps the flow around the hull"))
        << all(reach);
    EXPECT_TRUE(
        has_warning(reach, "absorb.y", -1, "the absorbing zone at the high y end (y > 0.1 m) reaches the vessel"))
        << all(reach);
    EXPECT_EQ(warnings(reach), 2) << all(reach);
    auto longx = parse_case("", "a", "a", {"run.model=fluid", "grid.nx=40", "absorb.x=[4.25, 4.25]"});
    EXPECT_TRUE(
        has_error(longx, "absorb.x", -1, "as long as the domain along x or longer (grid.x_hi - grid.x_lo = 8.5 m)"))
        << all(longx);
  }
  {  // a rate without a zone
    auto r = parse_case("[absorb]\nrate = 5.0\n", "a.toml", "a", {"run.model=fluid"});
    EXPECT_TRUE(has_warning(r, "absorb.rate", 2, "has no effect: there is no absorbing zone")) << all(r);
    EXPECT_EQ(warnings(r), 1) << all(r);
  }
  {  // the hydrostatic model reads no zone: one warning per key, no size check
    auto r = parse_case("[absorb]\ny = [1.0, 1.0]\n", "a.toml", "a");
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_TRUE(has_warning(r, "absorb.y", 2, "has no effect with run.model = \"hydrostatic\"")) << all(r);
    EXPECT_EQ(warnings(r), 1) << all(r);
  }
}

// The path of a forced motion: G stays inside the domain (errors at the motion's key), and the
// hull's speed, at most half a cell per step, does not need more than 1e8 steps.
TEST(ForcedCase, MotionStaysInTheDomainAndAffordable) {
  {  // from the slipway G starts at z = h_lk + Z0 = 0.215 m; the domain spans z = -0.246..0.338 m
    auto r = parse_case("[run]\nmodel = \"forced\"\n[forced]\namplitude = [0, 0, 0.2, 0, 0, 0]\nstart = \"slipway\"\n",
                        "p.toml", "p");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "forced.amplitude", 4,
                          "moves G out of the domain along z: from about 0.215 m to 0.015..0.415 m (the domain spans "
                          "grid.z_lo..grid.z_hi = -0.246..0.338 m)"))
        << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
  }
  {  // constant: down at 0.2 m/s for 3 s from the slipway
    auto r = parse_case("", "p", "p",
                        {"run.model=forced", "forced.start=slipway", "forced.kind=constant", "forced.velocity=[0, 0, -0.2]"});
    EXPECT_TRUE(
        has_error(r, "forced.velocity", -1, "moves G out of the domain along z: from about 0.215 m to -0.385..0.215 m"))
        << all(r);
    EXPECT_TRUE(parse_case("", "p", "p",
                           {"run.model=forced", "forced.start=slipway", "forced.kind=constant", "forced.velocity=[0, 0, -0.1]"})
                    .ok());
    // 2D: along x the slab holds no path to leave; 3D: it does.
    EXPECT_TRUE(
        parse_case("", "p", "p", {"run.model=forced", "forced.kind=constant", "forced.velocity=[2, 0, 0]"}).ok());
    EXPECT_TRUE(
        has_error(parse_case("", "p", "p",
                             {"run.model=forced", "forced.kind=constant", "forced.velocity=[2, 0, 0]", "grid.nx=40"}),
                  "forced.velocity", -1, "moves G out of the domain along x"));
  }
  {  // a spin of 1e7 rad/s: the section's rim (half its diagonal, 0.261 m) at 2.6e6 m/s, cells of 4.9 mm
    auto r = parse_case("", "p", "p", {"run.model=forced", "forced.kind=constant", "forced.omega=[1e7, 0, 0]"});
    EXPECT_TRUE(has_error(r, "forced.omega", -1,
                          "moves the hull at up to about 2.61192e+06 m/s: at half a cell (0.00486667 m) per time step, "
                          "the run would take at least 1.61008e+09 time steps; at most 1e+08"))
        << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
    auto h = parse_case(
        "", "p", "p",
        {"run.model=forced", "forced.amplitude=[0, 0, 0.01, 0, 0, 0]", "forced.period=[1, 1, 1e-7, 1, 1, 1]"});
    EXPECT_TRUE(has_error(h, "forced.amplitude", -1, "the run would take at least")) << all(h);
  }
  {  // a floating start: G at y = forced.y0 = 0.75 m and z = h_w - h_lc - T + KG = 0.0982 m
     // (T = 47.8 / (999.63 1.76 0.47) = 0.0578 m), not at the slipway's y = initial.Y0 = 0 m, z = 0.215 m
    auto floating = [](const std::string& amplitude) {
      return parse_case("", "p", "p", {"run.model=forced", "forced.start=floating", "forced.amplitude=" + amplitude});
    };
    auto sway = floating("[0, 0.7, 0, 0, 0, 0]");  // 0.05..1.45 m in -0.47..1.5 m (from Y0: -0.7 m, out)
    EXPECT_TRUE(sway.ok()) << all(sway);
    EXPECT_TRUE(has_error(floating("[0, 0.8, 0, 0, 0, 0]"), "forced.amplitude", -1,
                          "moves G out of the domain along y: from about 0.75 m to -0.05..1.55 m"));
    auto heave = floating("[0, 0, 0.25, 0, 0, 0]");  // -0.152..0.348 m: out at the top (0.338 m)
    EXPECT_TRUE(has_error(heave, "forced.amplitude", -1, "moves G out of the domain along z: from about 0.0981933 m")) << all(heave);
    auto heave_ok = floating("[0, 0, 0.2, 0, 0, 0]");  // from z = 0.215 m it left at 0.415 m
    EXPECT_TRUE(heave_ok.ok()) << all(heave_ok);
  }
  {  // a table moving G 1 m up
    Scratch s;
    const std::string csv = s.write("up.csv", "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,0,1,0,0,0\n");
    auto r = parse_case("", "p", "p", {"run.model=forced", "forced.kind=table", "forced.table=" + csv, "run.t_end=1"});
    EXPECT_TRUE(has_error(r, "forced.table", -1, "moves G out of the domain along z")) << all(r);
  }
}
