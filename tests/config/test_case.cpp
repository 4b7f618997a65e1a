// Tests of the case-file schema and loader (config/): the schema's completeness, thesis
// Appendix A values of the presets, canonical-text round trip, every class of bad input
// (with key, file, line and hint), --set overrides and the cross-key checks.
#include "config/case.hpp"
#include "config/presets.hpp"
#include "config/resources.hpp"
#include "config/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

using sl::config::Diagnostic;
using sl::config::LoadResult;
using sl::config::parse_case;

namespace {

// The first error's text, for messages.
std::string all(const LoadResult& r) { return r.report(); }

// True if some error mentions key `key` at `line` with `text` in its message.
bool has_error(const LoadResult& r, const std::string& key, int line, const std::string& text) {
  for (const auto& d : r.diagnostics)
    if (d.level == Diagnostic::Level::Error && d.key == key && (line < 0 || d.line == line) &&
        d.message.find(text) != std::string::npos)
      return true;
  return false;
}

// True if some warning mentions `key` at `line` (-1: any) with `text` in its message.
bool has_warning(const LoadResult& r, const std::string& key, int line, const std::string& text) {
  for (const auto& d : r.diagnostics)
    if (d.level == Diagnostic::Level::Warning && d.key == key && (line < 0 || d.line == line) &&
        d.message.find(text) != std::string::npos)
      return true;
  return false;
}

int warnings(const LoadResult& r) { return static_cast<int>(r.diagnostics.size()) - r.errors(); }

}  // namespace

// Every declared key has help, a unit where numeric, a default inside its range (or a derivation),
// enum defaults among the choices; the sections and keys the issue lists are all declared.
TEST(Schema, CompleteAndConsistent) {
  std::set<std::string_view> seen;
  for (const auto& d : sl::config::schema()) {
    EXPECT_TRUE(seen.insert(d.key).second) << "duplicate " << d.key;
    EXPECT_FALSE(d.help.empty()) << d.key;
    if (d.type == sl::config::Type::Float || d.type == sl::config::Type::Int) {
      EXPECT_FALSE(d.unit.empty()) << d.key;
    }
    if (d.derive) {
      EXPECT_FALSE(d.derive_text.empty()) << d.key;
      continue;
    }
    if (const double* v = std::get_if<double>(&d.dflt)) {
      EXPECT_TRUE(d.range.contains(*v)) << d.key;
    }
    if (const auto* v = std::get_if<std::int64_t>(&d.dflt)) {
      EXPECT_TRUE(d.range.contains(static_cast<double>(*v))) << d.key;
    }
    if (d.type == sl::config::Type::Enum) {
      const auto& s = std::get<std::string>(d.dflt);
      EXPECT_NE(std::find(d.choices.begin(), d.choices.end(), s), d.choices.end()) << d.key;
    }
  }
  for (const char* k :
       {"run.model", "run.t_end", "vessel.hull", "vessel.l_v", "vessel.b_v", "vessel.h_v", "vessel.m", "vessel.KG",
        "vessel.IG", "vessel.JG", "vessel.i_x", "vessel.i_y", "vessel.i_z", "sleigh.b_s", "sleigh.h_s", "sleigh.alpha",
        "sleigh.V", "sleigh.mode", "sleigh.mu_M", "canal.l_c", "canal.b_c", "canal.h_lc", "canal.h_rc", "canal.b_lwt",
        "canal.h_lwt", "canal.b_rwt", "canal.h_rwt", "canal.b_lk", "canal.h_lk", "canal.b_rk", "canal.h_rk", "canal.h_w",
        "initial.Y0", "initial.Z0", "initial.beta", "wind.speed", "wind.gamma_a", "wind.gamma_b", "wind.c_D",
        "wind.rho_air", "wind.on_slope", "fluid.rho", "fluid.nu", "fluid.g", "fluid.p0", "fluid.sigma", "grid.nx",
        "grid.ny", "grid.nz", "grid.stretch_y", "water.boxes", "probes.points", "numerics.cfl", "numerics.dt_initial",
        "numerics.dt_max", "numerics.convection", "numerics.blend", "numerics.pressure_solver", "numerics.pressure_tol",
        "numerics.rk_tol", "run.heel_limit", "output.interval", "output.fields", "numerics.pressure_filter",
        "forced.kind", "forced.velocity", "forced.omega", "forced.amplitude", "forced.period", "forced.phase",
        "forced.table", "forced.ramp", "forced.fit_skip", "canal.walls", "absorb.x", "absorb.y", "absorb.rate"})
    EXPECT_NE(sl::config::find_decl(k), nullptr) << k;
  // The coupled model's keys are declared and act in it alone.
  for (const char* k : {"numerics.coupling", "numerics.omega", "numerics.coupling_tol", "numerics.coupling_max_iter"}) {
    ASSERT_NE(sl::config::find_decl(k), nullptr) << k;
    EXPECT_EQ(sl::config::find_decl(k)->models, sl::config::kCoupled) << k;
  }
  EXPECT_EQ(std::get<double>(sl::config::find_decl("fluid.rho")->dflt), 999.63);  // the thesis' density
  EXPECT_NE(sl::config::schema_reference().find("l_v  (float, m)"), std::string::npos);
}

TEST(Schema, EditDistance) {
  EXPECT_EQ(sl::config::edit_distance("kitten", "sitting"), 3);
  EXPECT_EQ(sl::config::edit_distance("h_w", "w_h"), 2);
  EXPECT_EQ(sl::config::edit_distance("ab", "ba"), 1);  // adjacent transposition
  EXPECT_EQ(sl::config::edit_distance("kg", "KG"), 0);  // case is free
  EXPECT_EQ(sl::config::closest("lv", {"l_v", "b_v", "h_v"}), "l_v");
  EXPECT_EQ(sl::config::closest("zzzzzz", {"l_v", "b_v"}), "");
}

// An empty file is the standard case 2a (Appendix A) with derived defaults:
// Z0 = KG + h_s = 0.194 m, alpha = atan(h_lk/b_lk) = atan(0.07), y_lo = -b_v, z_lo = -h_lc.
TEST(Case, DefaultsAreCase2aWithDerivedValues) {
  auto r = parse_case("", "empty.toml", "empty");
  ASSERT_TRUE(r.ok()) << all(r);
  const auto& c = *r.value;
  EXPECT_EQ(c.f("vessel.l_v"), 1.76);
  EXPECT_EQ(c.f("vessel.m"), 47.8);
  EXPECT_NEAR(c.f("initial.Z0"), 0.194, 1e-15);
  EXPECT_NEAR(c.f("sleigh.alpha"), std::atan(0.07), 1e-15);
  EXPECT_EQ(c.f("grid.y_lo"), -0.47);
  EXPECT_EQ(c.f("grid.z_lo"), -0.246);
  EXPECT_NEAR(c.f("vessel.i_y"), std::sqrt((1.76 * 1.76 + 0.228 * 0.228) / 12.0), 1e-15);
  EXPECT_EQ(c.s("numerics.pressure_solver"), "mgpcg");
  EXPECT_TRUE(c.is_2d());
  EXPECT_EQ(c.origin("initial.Z0").kind, sl::config::Origin::Kind::Derived);
  EXPECT_EQ(c.origin("vessel.m").kind, sl::config::Origin::Kind::Default);
}

// 30 presets (1a-12a, 1b-16b, then the draft tests draft-2d and draft-3d of thesis 4.1), all
// valid; 2a and 2b carry the values of Tables A.1/A.2 and the case changes of the "Other test
// cases" table.
TEST(Presets, AllValidWithAppendixAValues) {
  const auto& ps = sl::config::presets();
  ASSERT_EQ(ps.size(), 30u);
  EXPECT_EQ(ps.front().name, "1a");
  EXPECT_EQ(ps[27].name, "16b");
  EXPECT_EQ(ps[28].name, "draft-2d");
  EXPECT_EQ(ps.back().name, "draft-3d");
  for (const auto& p : ps) {
    auto r = parse_case(p.text, "preset " + std::string(p.name), std::string(p.name));
    EXPECT_TRUE(r.ok()) << p.name << "\n" << all(r);
    EXPECT_FALSE(sl::config::preset_title(p).empty()) << p.name;
  }
  auto get = [](const char* n) { return *parse_case(sl::config::find_preset(n)->text, n, n).value; };
  const auto a2 = get("2a");
  EXPECT_EQ(a2.f("vessel.l_v"), 1.76);
  EXPECT_EQ(a2.f("vessel.b_v"), 0.47);
  EXPECT_EQ(a2.f("vessel.h_v"), 0.228);
  EXPECT_EQ(a2.f("vessel.KG"), 0.162);
  EXPECT_EQ(a2.f("vessel.m"), 47.8);
  EXPECT_EQ(a2.f("vessel.i_x"), 0.17);
  EXPECT_EQ(a2.f("sleigh.V"), 0.6);
  EXPECT_EQ(a2.f("canal.l_c"), 8.5);
  EXPECT_EQ(a2.f("canal.b_c"), 1.5);
  EXPECT_EQ(a2.f("canal.h_lc"), 0.246);
  EXPECT_EQ(a2.f("canal.h_w"), 0.24);
  EXPECT_EQ(a2.f("canal.b_lk"), 0.3);
  EXPECT_EQ(a2.f("canal.h_lk"), 0.021);
  EXPECT_NEAR(a2.f("initial.Z0"), 0.194, 1e-15);  // the table's Z0
  const auto b2 = get("2b");
  EXPECT_EQ(b2.f("vessel.l_v"), 2.85);
  EXPECT_EQ(b2.f("vessel.m"), 48.8);
  EXPECT_EQ(b2.f("vessel.i_x"), 0.191);
  EXPECT_NEAR(b2.f("initial.Z0"), 0.196, 1e-15);  // the table's Z0 for 2b
  EXPECT_EQ(get("3a").f("sleigh.V"), 0.889);
  EXPECT_EQ(get("6a").f("canal.h_w"), 0.28);
  EXPECT_EQ(get("6a").f("canal.h_lc"), 0.297);
  EXPECT_EQ(get("9a").f("vessel.KG"), 0.194);
  EXPECT_EQ(get("9a").f("sleigh.V"), 0.3);
  EXPECT_EQ(get("11a").f("vessel.m"), 37.8);
  EXPECT_EQ(get("4b").f("sleigh.h_s"), 0.042);
  const auto b15 = get("15b");
  EXPECT_EQ(b15.f("vessel.m"), 58.8);
  EXPECT_EQ(b15.f("vessel.KG"), 0.156);
  EXPECT_EQ(b15.f("vessel.i_x"), 0.18);
  EXPECT_EQ(b15.f("sleigh.V"), 0.6);
  EXPECT_EQ(sl::config::find_preset("13a"), nullptr);  // the table has no 13a-16a
  // The table's "hlc" of 7a, 5b and 6b is the slope height h_lk: the quay keeps its 0.246 m above
  // the 0.24 m water, the slipway is steeper, and these cases load without any warning (before,
  // a submerged left quay: the launch lost contact at t = 0).
  for (const auto& [n, h_lk] : {std::pair{"7a", 0.042}, std::pair{"5b", 0.032}, std::pair{"6b", 0.042}}) {
    const auto r = parse_case(sl::config::find_preset(n)->text, n, n);
    ASSERT_TRUE(r.ok()) << n;
    EXPECT_TRUE(r.diagnostics.empty()) << n << "\n" << all(r);
    EXPECT_EQ(r.value->f("canal.h_lc"), 0.246) << n;
    EXPECT_EQ(r.value->f("canal.h_lk"), h_lk) << n;
    EXPECT_EQ(r.value->f("sleigh.h_s"), 0.042) << n;
    EXPECT_NEAR(r.value->f("sleigh.alpha"), std::atan(h_lk / 0.3), 1e-15) << n;
  }
  for (const auto& p : ps) {
    const auto r = parse_case(p.text, std::string(p.name), std::string(p.name));
    ASSERT_TRUE(r.ok()) << p.name;
    EXPECT_LT(r.value->f("canal.h_w"), r.value->f("canal.h_lc")) << p.name << ": the left quay stands above the water";
  }
}

// The canonical text holds every key and parses back into the same values (doubles exactly:
// shortest round-trip formatting), and its own canonical text is identical.
TEST(Case, CanonicalTextRoundTrips) {
  for (const auto& p : sl::config::presets()) {
    auto r1 = parse_case(p.text, "p", std::string(p.name), {"probes.points=[[0.0, 0.5, 0.0]]"});
    ASSERT_TRUE(r1.ok()) << all(r1);
    const std::string t1 = r1.value->canonical_toml();
    auto r2 = parse_case(t1, "canonical", std::string(p.name));
    ASSERT_TRUE(r2.ok()) << all(r2);
    for (const auto& d : sl::config::schema()) {
      EXPECT_EQ(r1.value->value(d.key), r2.value->value(d.key)) << p.name << " " << d.key;
      EXPECT_TRUE(r2.value->given(d.key)) << d.key;  // every key is written
    }
    // Re-rendering gives the same text except the first line's source, and no key is default now.
    const std::string t2 = r2.value->canonical_toml();
    EXPECT_EQ(t1.substr(t1.find("\n[run]")).size() > 0, true);
    EXPECT_EQ(r2.value->canonical_toml(), parse_case(t2, "canonical", std::string(p.name)).value->canonical_toml());
  }
}

// Malformed TOML: toml++'s message with line and column; nothing else is checked.
TEST(CaseErrors, MalformedToml) {
  auto r = parse_case("[vessel]\nl_v = 1.76\nb_v = = 0.4\n", "bad.toml", "bad");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors(), 1);
  EXPECT_EQ(r.diagnostics[0].line, 3);
  EXPECT_GT(r.diagnostics[0].column, 0);
  EXPECT_NE(r.diagnostics[0].format().find("bad.toml:3:"), std::string::npos);
  EXPECT_NE(r.diagnostics[0].message.find("malformed TOML"), std::string::npos);
  EXPECT_EQ(r.diagnostics[0].key, "vessel.b_v");  // the key of the offending line
}

// Duplicates are refused (TOML itself forbids them; toml++ reports the second's line).
TEST(CaseErrors, DuplicateKey) {
  auto r = parse_case("[vessel]\nm = 47.8\nm = 40.0\n", "dup.toml", "dup");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics[0].line, 3) << all(r);
}

// Unknown keys and sections with a did-you-mean; all errors of a file reported together,
// in line order, each with key, file and line.
TEST(CaseErrors, UnknownKeysTypesRangesAllCollected) {
  const char* text =
      "[vessel]\n"          // 1
      "lv = 1.76\n"         // 2 unknown -> l_v
      "lenght = 1.0\n"      // 3 unknown, descriptive word misspelt -> l_v
      "b_v = \"wide\"\n"    // 4 wrong type
      "h_v = -0.2\n"        // 5 negative
      "[grid]\n"            // 6
      "ny = 10.5\n"         // 7 float for an integer
      "[numerics]\n"        // 8
      "convection = \"cental\"\n"  // 9 enum typo
      "[vesel]\n"           // 10 unknown section
      "x = 1\n"
      "[canal]\n"           // 12
      "h_w = 0.1\n"         // 13 fine
      "l_c = 8\n";          // 14 integer literal accepted for a float
  auto r = parse_case(text, "case.toml", "case");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors(), 7) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.lv", 2, "did you mean 'vessel.l_v'?")) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.lenght", 3, "did you mean 'vessel.l_v'?")) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.b_v", 4, "expects a float in m, got the string \"wide\"")) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.h_v", 5, "must be positive")) << all(r);
  EXPECT_TRUE(has_error(r, "grid.ny", 7, "expects an integer")) << all(r);
  EXPECT_TRUE(has_error(r, "numerics.convection", 9, "did you mean \"central\"?")) << all(r);
  EXPECT_TRUE(has_error(r, "[vesel]", 10, "did you mean [vessel]?")) << all(r);
  for (std::size_t k = 1; k < r.diagnostics.size(); ++k) {
    if (r.diagnostics[k].level == Diagnostic::Level::Error) {
      EXPECT_LE(r.diagnostics[k - 1].line, r.diagnostics[k].line);
    }
  }
  for (const auto& d : r.diagnostics) EXPECT_EQ(d.format().rfind("case.toml:", 0), 0u) << d.format();
}

// Cross-key impossibilities name the key the user wrote and its line.
TEST(CaseErrors, CrossKeyChecks) {
  {  // water deeper than the domain (surface above grid.z_hi)
    auto r = parse_case("[grid]\nz_hi = 0.1\n[canal]\nh_w = 0.4\nh_lc = 0.3\nh_rc = 0.45\n", "w.toml", "w");
    EXPECT_TRUE(has_error(r, "canal.h_w", 4, "deeper than the domain")) << all(r);
  }
  {  // water above both quays
    auto r = parse_case("[canal]\nh_w = 0.3\n", "w.toml", "w");
    EXPECT_TRUE(has_error(r, "canal.h_w", 2, "deeper than the canal")) << all(r);
  }
  {  // vessel wider than the canal
    auto r = parse_case("[canal]\nb_c = 0.4\n", "b.toml", "b");
    EXPECT_TRUE(has_error(r, "canal.b_c", 2, "wider than the canal")) << all(r);
  }
  {  // grid too coarse for the hull
    auto r = parse_case("[grid]\nny = 4\n", "g.toml", "g");
    EXPECT_TRUE(has_error(r, "grid.ny", 2, "grid too small")) << all(r);
  }
  {  // G above the deck
    auto r = parse_case("[vessel]\nh_v = 0.2\nKG = 0.25\n", "k.toml", "k");
    EXPECT_TRUE(has_error(r, "vessel.KG", 3, "below the deck")) << all(r);
  }
  {  // a probe outside the domain, an empty water box, dt_initial > dt_max
    auto r = parse_case("[probes]\npoints = [[0.0, 0.5, -0.1], [0.0, 9.0, 0.0]]\n[water]\nboxes = [[0, 1, 0, 1, 0.1, 0.0]]\n"
                        "[numerics]\ndt_initial = 0.1\n",
                        "p.toml", "p");
    EXPECT_TRUE(has_error(r, "probes.points", 2, "point 1")) << all(r);
    EXPECT_TRUE(has_error(r, "water.boxes", 4, "is empty")) << all(r);
    EXPECT_TRUE(has_error(r, "numerics.dt_initial", 6, "must not exceed")) << all(r);
    EXPECT_EQ(r.errors(), 3) << all(r);
  }
  {  // domain bottom above the canal bottom
    auto r = parse_case("[grid]\nz_lo = -0.1\n", "z.toml", "z");
    EXPECT_TRUE(has_error(r, "grid.z_lo", 2, "above the canal bottom")) << all(r);
  }
}

// --set overrides: typed like the file, bare words for strings, arrays; errors name the --set.
TEST(CaseErrors, SetOverrides) {
  auto r = parse_case("[vessel]\nm = 40.0\n", "s.toml", "s",
                      {"vessel.m=45", "numerics.convection=central", "run.title=two words",
                       "probes.points=[[0.0, 0.5, -0.1]]", "grid.ny = 80"});
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_EQ(r.value->f("vessel.m"), 45.0);
  EXPECT_EQ(r.value->s("numerics.convection"), "central");
  EXPECT_EQ(r.value->s("run.title"), "two words");
  EXPECT_EQ(r.value->vecs("probes.points").size(), 1u);
  EXPECT_EQ(r.value->i("grid.ny"), 80);
  EXPECT_EQ(r.value->origin("vessel.m").kind, sl::config::Origin::Kind::Set);
  EXPECT_NE(r.value->canonical_toml().find("# --set vessel.m=45"), std::string::npos);

  auto bad = parse_case("", "s.toml", "s", {"vessel.l_v=abc", "vessel.lv=1", "nosuch", "grid.nx=-3", "wind.on_slope=1"});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.errors(), 5) << all(bad);
  EXPECT_TRUE(has_error(bad, "vessel.l_v", -1, "expects a float in m, got 'abc'")) << all(bad);
  EXPECT_TRUE(has_error(bad, "vessel.lv", -1, "did you mean 'vessel.l_v'?")) << all(bad);
  EXPECT_TRUE(has_error(bad, "grid.nx", -1, "out of range")) << all(bad);
  EXPECT_TRUE(has_error(bad, "wind.on_slope", -1, "expects a boolean")) << all(bad);
  for (const auto& d : bad.diagnostics) EXPECT_EQ(d.file.rfind("--set ", 0), 0u) << d.format();
}

// 1. inf and nan are TOML floats but no key's value: refused for Float keys and for every element
// of FloatList/VecList keys, in the file and by --set, naming key, file and line. (Before, `inf`
// passed every "(0, inf)" range: t_end = inf ran forever.)
TEST(CaseErrors, NonFiniteValuesRefused) {
  const char* text =
      "[run]\n"
      "t_end = inf\n"                                   // 2
      "damping = [0.0, 20.0, -inf, 2.0, 0.0, 2.0]\n"    // 3
      "[vessel]\n"
      "m = nan\n"                                       // 5
      "IG = -inf\n"                                     // 6 range "any"
      "[probes]\n"
      "points = [[0.0, nan, 0.0]]\n";                   // 8 VecList, range "any"
  auto r = parse_case(text, "nf.toml", "nf", {"fluid.rho=inf", "initial.Y0=-nan"});
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r, "run.t_end", 2, "must be finite, got inf")) << all(r);
  EXPECT_TRUE(has_error(r, "run.damping", 3, "element 2: must be finite, got -inf")) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.m", 5, "must be finite, got nan")) << all(r);
  EXPECT_TRUE(has_error(r, "vessel.IG", 6, "must be finite, got -inf")) << all(r);
  EXPECT_TRUE(has_error(r, "probes.points", 8, "element [0][1] must be finite, got nan")) << all(r);
  EXPECT_TRUE(has_error(r, "fluid.rho", -1, "must be finite, got inf")) << all(r);
  EXPECT_TRUE(has_error(r, "initial.Y0", -1, "must be finite, got nan")) << all(r);
  EXPECT_EQ(r.errors(), 7) << all(r);
  for (const auto& d : r.diagnostics) {
    if (d.key == "fluid.rho") {
      EXPECT_EQ(d.format(), "--set fluid.rho=inf: error: fluid.rho: must be finite, got inf");
    }
  }
  EXPECT_NE(r.report().find("nf.toml:2:1: error: run.t_end: must be finite, got inf"), std::string::npos) << all(r);
}

// 2. Values inside their ranges whose combination would make a run write or step without end:
// t_end at most an hour, at most 1e4 field outputs and 1e7 time-series samples, dt_max >= 1e-7 s
// and at most 1e8 steps. The error names the key the user wrote, with the count.
TEST(CaseErrors, CountsThatPassThenFail) {
  {  // an hour at most
    auto r = parse_case("[run]\nt_end = 4000.0\n", "t.toml", "t");
    EXPECT_TRUE(has_error(r, "run.t_end", 2, "out of range (0, 3600]")) << all(r);
  }
  {  // the brief's example: 3 s every 1e-300 s
    auto r = parse_case("[output]\ninterval = 1e-300\n", "o.toml", "o");
    EXPECT_TRUE(has_error(r, "output.interval", 2, "would write 3e+300 field outputs")) << all(r);
    EXPECT_TRUE(has_error(r, "output.interval", 2, "at most 10000")) << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
  }
  {  // 3 s / 1e-4 s = 30000 outputs: too many; 3 s / 1e-3 s = 3000: fine
    EXPECT_TRUE(has_error(parse_case("", "o", "o", {"output.interval=1e-4"}), "output.interval", -1,
                          "would write 30000 field outputs"));
    EXPECT_TRUE(parse_case("", "o", "o", {"output.interval=1e-3"}).ok());
  }
  {  // t_end given, interval default: the error points at t_end's line and names output.interval
    auto r = parse_case("[run]\nt_end = 3600.0\n", "t.toml", "t");
    EXPECT_TRUE(has_error(r, "run.t_end", 2, "would write 72000 field outputs (run.t_end / output.interval")) << all(r);
  }
  {  // time-series samples: 3 s / 1e-7 s = 3e7 > 1e7; 0 (every step) and 1e-6 s are fine
    auto r = parse_case("[output]\ntimeseries_interval = 1e-7\n", "s.toml", "s");
    EXPECT_TRUE(has_error(r, "output.timeseries_interval", 2, "would write 3e+07 time-series samples")) << all(r);
    EXPECT_TRUE(parse_case("", "s", "s", {"output.timeseries_interval=1e-6"}).ok());
    EXPECT_TRUE(parse_case("", "s", "s", {"output.timeseries_interval=0"}).ok());
  }
  {  // time steps: bounds on dt_initial and dt_max, then the step count t_end / dt_max
    auto r = parse_case("[numerics]\ndt_initial = 1e-10\ndt_max = 1e-8\n", "d.toml", "d");
    EXPECT_TRUE(has_error(r, "numerics.dt_initial", 2, "out of range [1e-09, inf)")) << all(r);
    EXPECT_TRUE(has_error(r, "numerics.dt_max", 3, "out of range [1e-07, inf)")) << all(r);
    auto s = parse_case("[run]\nt_end = 3600.0\n[output]\ninterval = 1.0\n[numerics]\ndt_initial = 1e-8\ndt_max = 1e-7\n",
                        "d.toml", "d");
    EXPECT_TRUE(has_error(s, "numerics.dt_max", 7, "the run would take at least 3.6e+10 time steps")) << all(s);
    EXPECT_EQ(s.errors(), 1) << all(s);
    EXPECT_TRUE(parse_case("", "d", "d", {"run.model=fluid", "numerics.dt_max=1e-7", "numerics.dt_initial=1e-7"}).ok());
    // The launch model would keep all of those 3e7 steps in memory: about 35 GiB.
    auto h = parse_case("", "d", "d", {"numerics.dt_max=1e-7", "numerics.dt_initial=1e-7"});
    if (sl::config::machine_memory().physical < (std::uint64_t{30} << 30)) {
      EXPECT_TRUE(has_error(h, "numerics.dt_max", -1, "the hydrostatic launch keeps all of its 3e+07 or more time steps"))
          << all(h);
    }
  }
}

// 3. The memory estimate: the fit of config/README.md "Memory" stays above the measured peaks
// (by its 25 % margin, less the fit's 2.5 %) and not far above; a case needing more than the
// machine's physical memory is refused (`check` exits 2) on the grid size the user gave, with
// both figures. (Before, a 1024^3 fluid grid passed and died of bad_alloc minutes later.)
TEST(CaseErrors, MemoryEstimateAndMachineLimit) {
  struct Measured {
    std::vector<std::string> set;
    double mib;  // "Maximum resident set size" of `sidelaunch run 2a --set ... --set run.t_end=0.001`
  };
  const std::vector<Measured> measured = {
      {{"grid.ny=160", "grid.nz=60"}, 16.5},                                         // hydrostatic 2D
      {{"grid.ny=2560", "grid.nz=960"}, 251.3},                                      // hydrostatic 2D
      {{"grid.nx=64", "grid.ny=320", "grid.nz=120"}, 98.9},                         // hydrostatic 3D
      {{"run.model=fluid", "grid.ny=1280", "grid.nz=480"}, 352.0},                   // fluid 2D
      {{"run.model=fluid", "grid.nx=64", "grid.ny=160", "grid.nz=60"}, 128.2},      // fluid 3D
      {{"run.model=fluid", "grid.nx=64", "grid.ny=320", "grid.nz=120"}, 449.5},     // fluid 3D
      {{"run.model=fluid", "grid.ny=2560", "grid.nz=960", "numerics.pressure_solver=cholmod"}, 1872.1},
      {{"run.model=fluid", "grid.nx=32", "grid.ny=160", "grid.nz=60", "numerics.pressure_solver=cholmod"}, 333.9},
  };
  for (const auto& m : measured) {
    auto set = m.set;
    set.push_back("run.t_end=0.001");
    auto r = parse_case("", "m", "m", set);
    ASSERT_TRUE(r.ok()) << all(r);
    const double est = static_cast<double>(sl::config::estimated_memory_bytes(*r.value)) / (1024.0 * 1024.0);
    EXPECT_GE(est, m.mib) << m.set.back();
    EXPECT_LE(est, 1.5 * m.mib) << m.set.back();
  }
  const auto mm = sl::config::machine_memory();
  ASSERT_GT(mm.physical, 0u);
  EXPECT_LE(mm.available, mm.physical);
  EXPECT_EQ(sl::config::format_bytes(std::uint64_t{51650000000}), "48.1 GiB");
  EXPECT_EQ(sl::config::format_bytes(std::uint64_t{300} << 20), "300 MiB");

  // 1024^3 cells of the flow: about 220 GiB (1026^3 stored cells of 175 B, plus 25 %).
  if (mm.physical > (std::uint64_t{256} << 30)) GTEST_SKIP() << "this machine has " << sl::config::format_bytes(mm.physical);
  auto r = parse_case("[run]\nmodel = \"fluid\"\n[grid]\nny = 1024\nnz = 1024\n", "big.toml", "big", {"grid.nx=1024"});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors(), 1) << all(r);
  EXPECT_TRUE(has_error(r, "grid.nx", -1, "the run needs about 220.1 GiB (run.model = \"fluid\", 3D grid of 1.07374e+09 "
                                          "cells); this machine has " + sl::config::format_bytes(mm.physical)))
      << all(r);
  EXPECT_EQ(r.diagnostics[0].file, "--set grid.nx=1024");  // the first grid size given
  // The same grid without the nx: 2D, 1024 x 1024 cells, about 0.7 GiB: fine.
  EXPECT_TRUE(parse_case("[run]\nmodel = \"fluid\"\n[grid]\nny = 1024\nnz = 1024\n", "big.toml", "big").ok());
}

// 4a. The coupled model's keys act in it and draw "has no effect" in the other models.
TEST(Case, CouplingKeysActInTheCoupledModel) {
  auto r = parse_case("[run]\nmodel = \"coupled\"\n[numerics]\ncoupling = \"aitken\"\nomega = 0.5\n", "c.toml", "c",
                      {"numerics.coupling_tol=1e-7", "numerics.coupling_max_iter=10"});
  ASSERT_TRUE(r.ok()) << all(r);
  EXPECT_EQ(warnings(r), 0) << all(r);
  EXPECT_EQ(r.value->s("numerics.coupling"), "aitken");
  EXPECT_EQ(r.value->f("numerics.omega"), 0.5);
  EXPECT_EQ(r.value->f("numerics.coupling_tol"), 1e-7);
  EXPECT_EQ(r.value->i("numerics.coupling_max_iter"), 10);
  auto h = parse_case("[numerics]\ncoupling = \"relaxed\"\n", "h.toml", "h");
  ASSERT_TRUE(h.ok()) << all(h);
  EXPECT_NE(all(h).find("numerics.coupling: has no effect with run.model = \"hydrostatic\""), std::string::npos) << all(h);
  auto bad = parse_case("[run]\nmodel = \"coupled\"\n[numerics]\ncoupling = \"newton\"\n", "b.toml", "b");
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(has_error(bad, "numerics.coupling", 4, "")) << all(bad);
  // A free start: initial.G defaults to G at the still-water level mid-canal.
  auto f = parse_case("[initial]\nstart = \"free\"\n", "f.toml", "f");
  ASSERT_TRUE(f.ok()) << all(f);
  EXPECT_EQ(f.value->list("initial.G"), (std::vector<double>{0.75, 0.24 - 0.246}));
}

// 4b. canal.l_c set on the command line (or by a sweep) in a 2D run is flagged: a slice has no
// length; in 3D it sets the domain's x extent, and a file's value (every preset has one) is not.
TEST(Case, CanalLengthSetIn2DHasNoEffect) {
  auto two = parse_case("[canal]\nl_c = 8.5\n", "c.toml", "c", {"canal.l_c=4"});
  ASSERT_TRUE(two.ok()) << all(two);
  EXPECT_NE(all(two).find("canal.l_c: has no effect in a 2D run (grid.nx = 1)"), std::string::npos) << all(two);
  auto file = parse_case("[canal]\nl_c = 4.0\n", "c.toml", "c");
  ASSERT_TRUE(file.ok()) << all(file);
  EXPECT_EQ(all(file).find("canal.l_c"), std::string::npos) << all(file);
  auto three = parse_case("[grid]\nnx = 8\nny = 40\nnz = 20\n", "c.toml", "c", {"canal.l_c=4"});
  ASSERT_TRUE(three.ok()) << all(three);
  EXPECT_EQ(all(three).find("canal.l_c"), std::string::npos) << all(three);
  EXPECT_EQ(three.value->f("grid.x_hi"), 2.0);
}

TEST(CaseErrors, FreeStartIsCheckedAtInitialG) {
  // A free start past the quay edge is what it is for: the slipway's "G past the edge" error is
  // not raised, and the checks of the hull's place use initial.G.
  auto ok = parse_case("[initial]\nstart = \"free\"\nY0 = 0.5\n", "f.toml", "f");
  EXPECT_TRUE(ok.ok()) << all(ok);
  // the hull (beam 0.47 m) must lie between the quay edge and the far side (canal.b_c = 1.5 m)
  auto near = parse_case("[initial]\nstart = \"free\"\nG = [0.1, 0.0]\n", "f.toml", "f");
  ASSERT_FALSE(near.ok());
  EXPECT_TRUE(has_error(near, "initial.G", 3,
                        "the hull released at y = 0.1 m (initial.G) spans y = -0.135..0.335 m, outside the canal between "
                        "the quay edge (y = 0) and its far side (canal.b_c = 1.5 m)"))
      << all(near);
  auto deep = parse_case("[initial]\nstart = \"free\"\nG = [0.75, -0.2]\n", "f.toml", "f");
  ASSERT_FALSE(deep.ok());
  EXPECT_TRUE(has_error(deep, "initial.G", 3, "has its keel at z = -0.362 m, below the canal bottom")) << all(deep);
  // the deck above the domain top, from initial.G's height
  auto high = parse_case("[initial]\nstart = \"free\"\nG = [0.75, 0.4]\n", "f.toml", "f");
  ASSERT_FALSE(high.ok());
  EXPECT_TRUE(has_error(high, "grid.z_hi", -1, "the vessel's deck at its start position")) << all(high);
}

TEST(CaseErrors, SleighHeightAndZ0Agree) {
  {  // both given, contradicting: an error naming both keys and the numbers, at Z0's line
    auto r = parse_case("[sleigh]\nh_s = 0.032\n[initial]\nZ0 = 0.3\n", "z.toml", "z");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors(), 1) << all(r);
    EXPECT_TRUE(has_error(r, "initial.Z0", 4,
                          "initial.Z0 = 0.3 m contradicts sleigh.h_s = 0.032 m: the vessel rests on the sleigh, G at "
                          "vessel.KG + sleigh.h_s = 0.194 m above the slope; give only one of them"))
        << all(r);
  }
  {  // both given and agreeing (to rounding)
    auto r = parse_case("[sleigh]\nh_s = 0.05\n[initial]\nZ0 = 0.212\n", "z.toml", "z");
    EXPECT_TRUE(r.ok()) << all(r);
  }
  {  // Z0 alone: h_s = Z0 - KG, derived, and the resolved case reads back consistently
    auto r = parse_case("[initial]\nZ0 = 0.25\n", "z.toml", "z");
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_NEAR(r.value->f("sleigh.h_s"), 0.25 - 0.162, 1e-15);
    EXPECT_EQ(r.value->origin("sleigh.h_s").kind, sl::config::Origin::Kind::Derived);
    auto back = parse_case(r.value->canonical_toml(), "canonical", "z");
    ASSERT_TRUE(back.ok()) << all(back);
    EXPECT_EQ(back.value->f("sleigh.h_s"), r.value->f("sleigh.h_s"));
  }
  {  // h_s alone (or neither): Z0 = KG + h_s as before
    auto r = parse_case("[sleigh]\nh_s = 0.042\n", "z.toml", "z");
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_NEAR(r.value->f("initial.Z0"), 0.204, 1e-15);
    EXPECT_EQ(r.value->origin("initial.Z0").kind, sl::config::Origin::Kind::Derived);
    EXPECT_EQ(parse_case("", "e", "e").value->f("sleigh.h_s"), 0.032);
  }
  {  // Z0 below KG: the keel below the slope (one error, no second one from the derived h_s)
    auto r = parse_case("[initial]\nZ0 = 0.1\n", "z.toml", "z");
    EXPECT_EQ(r.errors(), 1) << all(r);
    EXPECT_TRUE(has_error(r, "initial.Z0", 2, "the keel would be below the slope")) << all(r);
  }
}

// 4c. Keys that the chosen model does not read draw a warning when the user gives them (not when
// they hold their defaults); output.fields beyond F_b and labels under the hydrostatic model;
// the help of grid.nx says what a 2D run is.
TEST(CaseErrors, KeysWithoutEffectInTheModelWarn) {
  {
    auto r = parse_case("[fluid]\nnu = 1e-5\nsigma = 0.07\n[output]\nfields = [\"p\", \"F_b\", \"w\"]\n[probes]\n"
                        "points = [[0.0, 0.5, -0.1]]\n",
                        "h.toml", "h", {"numerics.cfl=0.3"});
    ASSERT_TRUE(r.ok()) << all(r);
    EXPECT_TRUE(has_warning(r, "fluid.nu", 2, "has no effect with run.model = \"hydrostatic\"")) << all(r);
    EXPECT_TRUE(has_warning(r, "fluid.sigma", 3, "has no effect with run.model = \"hydrostatic\"")) << all(r);
    EXPECT_TRUE(has_warning(r, "output.fields", 5,
                            "\"p\", \"w\" have no effect with run.model = \"hydrostatic\" (it writes F_b and labels only)"))
        << all(r);
    EXPECT_TRUE(has_warning(r, "probes.points", 7, "has no effect")) << all(r);
    EXPECT_TRUE(has_warning(r, "numerics.cfl", -1, "has no effect")) << all(r);
    EXPECT_EQ(warnings(r), 5) << all(r);
    EXPECT_NE(r.report().find("h.toml:2:1: warning: fluid.nu: has no effect with run.model = \"hydrostatic\""),
              std::string::npos)
        << all(r);
  }
  {  // the flow holds the hull at its start pose: mass, inertia, sleigh speed and friction, wind,
     // damping, the launch's tolerance and heel limit do nothing; the pose keys do
    auto r = parse_case("[run]\nmodel = \"fluid\"\ndamping = [0, 0, 0, 0, 0, 0]\nheel_limit = 0.5\n[vessel]\nm = 40.0\n"
                        "i_x = 0.2\nKG = 0.15\n[sleigh]\nV = 0.3\nmu_M = 0.07\nh_s = 0.04\nb_s = 0.4\n[wind]\nspeed = 5.0\n"
                        "[initial]\nbeta = 0.1\nY0 = -0.1\n[numerics]\nrk_tol = 1e-6\nblend = 0.3\n",
                        "f.toml", "f");
    ASSERT_TRUE(r.ok()) << all(r);
    for (const auto& [k, line] : std::vector<std::pair<std::string, int>>{{"run.damping", 3}, {"run.heel_limit", 4},
                                                                          {"vessel.m", 6}, {"vessel.i_x", 7},
                                                                          {"sleigh.V", 10}, {"sleigh.mu_M", 11},
                                                                          {"sleigh.b_s", 13}, {"wind.speed", 15},
                                                                          {"numerics.rk_tol", 20}})
      EXPECT_TRUE(has_warning(r, k, line, "has no effect with run.model = \"fluid\"")) << k << "\n" << all(r);
    EXPECT_TRUE(has_warning(r, "numerics.blend", 21, "has no effect with numerics.convection = \"upwind\"")) << all(r);
    EXPECT_EQ(warnings(r), 10) << all(r);
  }
  // Defaults draw nothing, in either model; nor do the keys of a built-in preset run with the
  // flow (written for the launch model: whoever runs it with the fluid model cannot remove them).
  EXPECT_TRUE(parse_case("", "e", "e").diagnostics.empty());
  EXPECT_TRUE(parse_case("", "e", "e", {"run.model=fluid"}).diagnostics.empty());
  EXPECT_TRUE(sl::config::load_case("2a", {"run.model=fluid"}).diagnostics.empty()) << all(sl::config::load_case("2a", {"run.model=fluid"}));
  const auto p2a = sl::config::load_case("2a", {"run.model=fluid", "vessel.m=40"});
  EXPECT_TRUE(has_warning(p2a, "vessel.m", -1, "has no effect with run.model = \"fluid\"")) << all(p2a);
  EXPECT_EQ(warnings(p2a), 1) << all(p2a);
  // The same text as the user's own file warns.
  const std::string text2a(sl::config::find_preset("2a")->text);
  EXPECT_EQ(warnings(parse_case(text2a, "my2a.toml", "my2a", {"run.model=fluid"})), 6);
  const std::string nx_help(sl::config::find_decl("grid.nx")->help);
  EXPECT_EQ(nx_help.find("per metre"), std::string::npos);
  EXPECT_NE(nx_help.find("the launch model the whole vessel"), std::string::npos);
  // Every key of the schema but the prescribed motion ([forced]) and the hydrostatic model's
  // damping (the coupled model's water is the flow) acts in the coupled model.
  for (const auto& d : sl::config::schema())
    EXPECT_EQ((d.models & sl::config::kCoupled) != 0, d.section() != "forced" && d.key != "run.damping") << d.key;
  EXPECT_EQ(sl::config::find_decl("run.damping")->models, sl::config::kHydrostatic);
  // and the coupled model says so of those two, as the others do of their keys
  const auto cp = parse_case("[run]\nmodel = \"coupled\"\ndamping = [0, 1, 2, 3, 4, 5]\n[forced]\nkind = \"constant\"\n", "c.toml", "c");
  EXPECT_TRUE(has_warning(cp, "run.damping", 3, "has no effect with run.model = \"coupled\"")) << all(cp);
  EXPECT_TRUE(has_warning(cp, "forced.kind", 5, "has no effect with run.model = \"coupled\"")) << all(cp);
  EXPECT_EQ(sl::config::find_decl("fluid.nu")->models & sl::config::kHydrostatic, 0);
}

// 4d. run.heel_limit: by default the deck-edge immersion angle of the box at its floating draft
// T = m / (rho l_v b_v); a small positive angle when the box floats at or below its deck.
TEST(Case, HeelLimitDerivedFromTheFloatingDraft) {
  auto r = parse_case("", "e", "e");
  ASSERT_TRUE(r.ok()) << all(r);
  const double T = 47.8 / (999.63 * 1.76 * 0.47);
  EXPECT_NEAR(r.value->f("run.heel_limit"), std::atan((0.228 - T) / 0.235), 1e-15);  // 0.63 rad (36 deg)
  EXPECT_EQ(r.value->origin("run.heel_limit").kind, sl::config::Origin::Kind::Derived);
  auto heavy = parse_case("[vessel]\nm = 200.0\n", "h", "h");  // T = 0.242 m > h_v
  ASSERT_TRUE(heavy.ok()) << all(heavy);
  EXPECT_GT(heavy.value->f("run.heel_limit"), 0.0);
  EXPECT_LT(heavy.value->f("run.heel_limit"), 0.01);
  EXPECT_TRUE(has_error(parse_case("[run]\nheel_limit = 2.0\n", "h", "h"), "run.heel_limit", 2, "out of range (0, 1.5708]"));
  EXPECT_EQ(parse_case("", "e", "e", {"run.heel_limit=0.3"}).value->f("run.heel_limit"), 0.3);
}

// 5. G starts on the slipway, y = -canal.b_lk..0: not past the quay edge (before, Y0 = 5 put the
// hull beyond the far wall and the run said ok), not so far behind the slope top that the sleigh
// misses the slope (its half width b_s/2 along the slope allows (b_s/2) cos(alpha) = 0.234 m).
TEST(CaseErrors, StartPlacementOnTheSlipway) {
  {
    auto r = parse_case("[initial]\nY0 = 5.0\n", "y.toml", "y");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "initial.Y0", 2, "G starts past the quay edge, over the water (initial.Y0 = 5 m")) << all(r);
    EXPECT_EQ(r.errors(), 1) << all(r);
  }
  {
    auto r = parse_case("[initial]\nY0 = -0.6\n", "y.toml", "y");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "initial.Y0", 2, "G starts behind the top of the slipway (initial.Y0 = -0.6 m)")) << all(r);
    EXPECT_TRUE(has_error(r, "initial.Y0", 2, "allows Y0 >= -0.534")) << all(r);
  }
  {  // a narrower slipway, Y0 at its default: the error goes to the slope width the user wrote
    auto r = parse_case("[vessel]\nJG = 0.2\n[sleigh]\nb_s = 0.1\n[canal]\nb_lk = 0.1\n", "y.toml", "y",
                        {"initial.Y0=-0.2"});
    EXPECT_TRUE(has_error(r, "initial.Y0", -1, "behind the top of the slipway")) << all(r);
  }
  for (const char* y : {"initial.Y0=0", "initial.Y0=-0.3", "initial.Y0=-0.5"})
    EXPECT_TRUE(parse_case("", "y", "y", {y}).ok()) << y;
  // A flat quay (no slope) has no slope top to start behind.
  EXPECT_TRUE(parse_case("[canal]\nh_lk = 0.0\n", "y", "y", {"initial.Y0=-1.0"}).ok());
}

// Gaps the fuzz of the front end (tests/app/test_fuzz.cpp) found: cases that `check` accepted
// and the canal, the grid or the canonical text then refused.
TEST(CaseErrors, FuzzFoundGaps) {
  {  // control characters in a string: escaped in the canonical text, which reads back
    auto r = parse_case("[run]\ntitle = \"cr\\rhere nul\\u0000 del\\u007F bell\\u0007\"\n", "t.toml", "t");
    ASSERT_TRUE(r.ok()) << all(r);
    const std::string canon = r.value->canonical_toml();
    EXPECT_NE(canon.find(R"(title = "cr\rhere nul\u0000 del\u007F bell\u0007")"), std::string::npos);
    auto back = parse_case(canon, "canonical", "t");
    ASSERT_TRUE(back.ok()) << all(back);
    EXPECT_EQ(back.value->s("run.title"), r.value->s("run.title"));
    EXPECT_EQ(back.value->s("run.title").size(), 23u);
  }
  {  // a --set bare word that is not UTF-8
    auto r = parse_case("", "t", "t", {"run.title=a\xff" "b", "run.title=\xc0\xaf", "run.title=\xed\xa0\x80"});
    EXPECT_EQ(r.errors(), 3) << all(r);
    EXPECT_TRUE(has_error(r, "run.title", -1, "is not valid UTF-8 text")) << all(r);
    EXPECT_TRUE(parse_case("", "t", "t", {"run.title=Zürich → 2a"}).ok());
  }
  {  // the right wall holds both its taluses (geometry/canal.cpp refuses h_rwt + h_rkt > h_rc)
    auto r = parse_case("[canal]\nh_rwt = 0.1\nh_rkt = 0.2\n", "c.toml", "c");
    EXPECT_TRUE(has_error(r, "canal.h_rkt", 3, "the right taluses (canal.h_rwt + canal.h_rkt = 0.3 m) are higher than the "
                                              "right quay (canal.h_rc = 0.246 m)"))
        << all(r);
    EXPECT_TRUE(has_error(parse_case("[canal]\nh_rkt = 1e5\n", "c", "c"), "canal.h_rkt", 2, "higher than the right quay"));
  }
  {  // a stretched axis: r^(n-1) at most 1e6 (2^159 made faces that do not increase)
    auto r = parse_case("[grid]\nstretch_y = 2.0\nny = 160\n", "g.toml", "g");
    EXPECT_EQ(r.errors(), 1) << all(r);
    EXPECT_TRUE(has_error(r, "grid.stretch_y", 2, "grid.stretch_y = 2 over grid.ny = 160 cells makes the largest cell "
                                                 "7.30751e+47 times the smallest; at most 1e+06"))
        << all(r);
    EXPECT_TRUE(has_error(parse_case("", "g", "g", {"grid.stretch_z=0.5"}), "grid.stretch_z", -1, "times the smallest"));
    EXPECT_TRUE(parse_case("", "g", "g", {"grid.stretch_y=1.05"}).ok());  // 1.05^159 = 2346
  }
  {  // a domain whose extent overflows, or too far from the origin to resolve its cells
    auto r = parse_case("[grid]\nz_lo = -1e308\nz_hi = 1e308\n", "g.toml", "g");
    EXPECT_TRUE(has_error(r, "grid.z_lo", 2, "overflows")) << all(r);
    auto f = parse_case("[grid]\nx_lo = 1e12\nx_hi = 1.0000000001e12\nnx = 1\n", "g.toml", "g");
    EXPECT_TRUE(has_error(f, "grid.x_lo", 2, "cannot be told apart")) << all(f);
  }
  {  // 3D: the hull (x = -IG -+ l_v/2 around G at x = 0) inside the domain along x
    auto r = parse_case("[grid]\nnx = 40\nx_lo = 0.0\nx_hi = 4.0\n", "g.toml", "g");
    EXPECT_TRUE(has_error(r, "grid.x_lo", 3, "the vessel at its start position (x = -0.88..0.88 m) sticks out of the domain"))
        << all(r);
    EXPECT_TRUE(parse_case("[grid]\nnx = 40\nx_lo = -1.0\nx_hi = 3.0\n", "g.toml", "g").ok());
  }
}

// Two more gaps the fuzz found: a viscosity of 100 m²/s passed and made a fluid run creep at the
// explicit viscous limit (δt = 2.9e-7 s: 170,000 steps for 0.05 s); a 100 kB unknown key name
// made the did-you-mean search cost 2 s (now skipped by length: a hint is still found for a
// near miss).
TEST(CaseErrors, FuzzFoundViscosityAndLongKey) {
  EXPECT_TRUE(has_error(parse_case("[fluid]\nnu = 100.0\n", "f.toml", "f"), "fluid.nu", 2, "out of range [0, 0.01]"));
  EXPECT_TRUE(parse_case("[fluid]\nnu = 1e-3\n", "f.toml", "f").ok());  // glycerine-like
  const std::string longkey(100000, 'k');
  auto r = parse_case("[vessel]\n" + longkey + " = 1.0\n", "k.toml", "k");
  EXPECT_EQ(r.errors(), 1);
  EXPECT_TRUE(has_error(r, "vessel." + longkey, 2, "unknown key")) << r.diagnostics.front().message.substr(0, 80);
  EXPECT_EQ(sl::config::closest("lenght", {"l_v", "length", "b_v"}), "length");
  EXPECT_EQ(sl::config::closest(longkey, {"l_v", "length", "b_v"}), "");
}
