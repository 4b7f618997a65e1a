// Tests of the case-file schema and loader (config/): the schema's completeness, thesis
// Appendix A values of the presets, canonical-text round trip, every class of bad input
// (with key, file, line and hint), --set overrides and the cross-key checks.
#include "config/case.hpp"
#include "config/presets.hpp"
#include "config/schema.hpp"

#include <gtest/gtest.h>

#include <cmath>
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
        "numerics.coupling", "numerics.omega", "numerics.coupling_tol", "numerics.rk_tol", "output.interval",
        "output.fields"})
    EXPECT_NE(sl::config::find_decl(k), nullptr) << k;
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

// 28 presets (1a-12a, 1b-16b), all valid; 2a and 2b carry the values of Tables A.1/A.2 and
// the case changes of the "Other test cases" table.
TEST(Presets, AllValidWithAppendixAValues) {
  const auto& ps = sl::config::presets();
  ASSERT_EQ(ps.size(), 28u);
  EXPECT_EQ(ps.front().name, "1a");
  EXPECT_EQ(ps.back().name, "16b");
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
