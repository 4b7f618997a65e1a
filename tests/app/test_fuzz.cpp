// Fuzz of the case-file front end and of short runs (issue "A run you can trust", Must show: "a
// fuzz of >= 10,000 mutated case files (`check`, and `run` for a short time on a sample of those
// accepted) with only the documented exit codes, no crash, no hang, clean under the sanitizers").
//
// Every fuzzed file is a built-in preset (config/presets.hpp) mutated 1-4 times by a
// deterministic PRNG: schema keys (config/schema.hpp) set to boundary, out-of-range, special
// (inf, nan, -0.0, 1e308, 5e-324, ...) or wrong-type values, unknown keys and sections,
// duplicated, deleted, moved and swapped lines, truncation, random bytes (NUL, invalid UTF-8,
// TOML punctuation), 100 kB strings, deeply nested arrays, empty files, misspelt choices.
//
//  * Fuzz.CheckTenThousandMutatedCases: 10,000 files through `sidelaunch check FILE`, called
//    in-process (sl::cli_main) for speed: the exit code is 0 or 2, no exception escapes, no single
//    check takes more than a minute (a watchdog aborts naming the file). An accepted case must
//    also resolve to a canonical text (`check --print`, the case stored in a run's output) that is
//    accepted again with the same values: Case::canonical_toml()'s "parses back into the same Case".
//  * Fuzz.RunSampleOfAcceptedCases: 48 accepted files spread over the 10,000 (grids of at most
//    50,000 cells, so that the runs are short) are run by the real executable for 0.05 s of
//    simulated time, every third with the fluid model, under a wall-clock limit: exit code 0, 1, 3
//    or 4 (never 2: check accepted the same file and overrides), no death by a signal, no hang, no
//    sanitizer report, and <out>/<name>.h5 written when the exit code is 0, 3 or 4.
//
// A file is a pure function of (kSeed, its index), so a failure is reproduced from the index it is
// reported with; SL_FUZZ_KEEP=DIR copies every failing case file into DIR.
#include "app/cli.hpp"
#include "config/case.hpp"
#include "config/presets.hpp"
#include "config/schema.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using sl::config::KeyDecl;
using sl::config::Type;

namespace {

constexpr std::uint64_t kSeed = 0x51DE1A0C4F2D9E37ULL;
constexpr std::size_t kFiles = 10000;
constexpr std::size_t kRunSlots = 48;        // run sample: one accepted file per 1/48 of the indices
constexpr std::size_t kMinRuns = 20;
constexpr std::size_t kRunScan = 100;        // candidates looked at per slot
constexpr double kMaxRunCells = 50000.0;     // runs must stay short
constexpr double kRunWallLimit = 120.0;      // s per run; beyond it the run hangs
constexpr double kCheckWallLimit = 60.0;     // s per in-process check; beyond it the watchdog aborts
constexpr std::size_t kLong = 100 * 1024;    // "very long" strings
constexpr std::size_t kLongKey = 8 * 1024;   // a very long key name
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- deterministic randomness ----------------------------------------------------------------
// Only raw mt19937_64 output is used (the <random> distributions differ between standard
// libraries), so a file index means the same file everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(g_() % n) : 0; }
  double unit() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return unit() < p; }
  template <class C>
  const typename C::value_type& pick(const C& c) {
    return c[below(c.size())];
  }
  unsigned char byte() { return static_cast<unsigned char>(g_() & 0xFF); }

 private:
  std::mt19937_64 g_;
};

// ---- text helpers ------------------------------------------------------------------------------
std::vector<std::string> split_lines(const std::string& t) {
  std::vector<std::string> out;
  std::size_t p = 0;
  for (;;) {
    const std::size_t e = t.find('\n', p);
    if (e == std::string::npos) {
      out.push_back(t.substr(p));
      return out;
    }
    out.push_back(t.substr(p, e - p));
    p = e + 1;
  }
}

std::string join_lines(const std::vector<std::string>& l) {
  std::string s;
  for (std::size_t i = 0; i < l.size(); ++i) s += (i ? "\n" : "") + l[i];
  return s;
}

// A printable, bounded rendering of bytes for the reports (\xHH escapes, long runs cut).
std::string printable(const std::string& s, std::size_t max = 60) {
  std::string o;
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      o += "\\n";
    } else if (c < 0x20 || c >= 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  if (s.size() > max) o += "...(" + std::to_string(s.size()) + " bytes)";
  return o;
}

bool is_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

// Where the keys and [section] headers of a (possibly already mutated) TOML text are, line-wise.
struct KeyLine {
  std::size_t line;
  std::string section, name;
  std::size_t eq;  // position of '=' in the line
};
struct Layout {
  std::vector<KeyLine> keys;
  std::vector<std::pair<std::size_t, std::string>> headers;  // line, section name
};

Layout scan(const std::vector<std::string>& lines) {
  Layout L;
  std::string sec;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    std::size_t k = l.find_first_not_of(" \t");
    if (k == std::string::npos) continue;
    if (l[k] == '[') {
      std::size_t b = k;
      while (b < l.size() && (l[b] == '[' || l[b] == ' ')) ++b;
      std::size_t e = b;
      while (e < l.size() && l[e] != ']' && l[e] != ' ') ++e;
      sec = l.substr(b, e - b);
      L.headers.emplace_back(i, sec);
      continue;
    }
    const std::size_t b = k;
    while (k < l.size() && is_key_char(l[k])) ++k;
    const std::size_t e = k;
    while (k < l.size() && (l[k] == ' ' || l[k] == '\t')) ++k;
    if (e > b && k < l.size() && l[k] == '=') L.keys.push_back({i, sec, l.substr(b, e - b), k});
  }
  return L;
}

// Set section.name = value: replace the value of its line, or add the line under the section's
// header, or append the section.
void set_value(std::string& text, std::string_view section, std::string_view name, const std::string& value) {
  std::vector<std::string> lines = split_lines(text);
  const Layout L = scan(lines);
  for (const auto& k : L.keys)
    if (k.section == section && k.name == name) {
      lines[k.line] = lines[k.line].substr(0, k.eq + 1) + " " + value;
      text = join_lines(lines);
      return;
    }
  for (const auto& [line, sec] : L.headers)
    if (sec == section) {
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(line) + 1, std::string(name) + " = " + value);
      text = join_lines(lines);
      return;
    }
  text += "\n[" + std::string(section) + "]\n" + std::string(name) + " = " + value + "\n";
}

// ---- values ------------------------------------------------------------------------------------
std::string fmt(double v) {
  if (std::isnan(v)) return std::signbit(v) ? "-nan" : "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  std::string s(b, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // a TOML float, "-0" -> "-0.0"
  return s;
}

double default_number(const KeyDecl& d) {
  if (const double* x = std::get_if<double>(&d.dflt)) return *x;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&d.dflt)) return static_cast<double>(*i);
  return 0.0;
}

// A typo of a word: swapped, dropped, doubled or changed letter, case change, added blank,
// '-' <-> '_'.
std::string misspell(const std::string& w, Rng& r) {
  std::string s = w;
  if (s.empty()) return "x";
  const std::size_t i = r.below(s.size());
  switch (r.below(7)) {
    case 0:
      if (s.size() > 1) std::swap(s[i], s[(i + 1) % s.size()]);
      else s += s;
      break;
    case 1: s.erase(i, 1); break;
    case 2: s.insert(i, 1, s[i]); break;
    case 3: s[i] = static_cast<char>('a' + r.below(26)); break;
    case 4:
      for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      break;
    case 5: s = r.chance(0.5) ? s + " " : " " + s; break;
    default:
      for (auto& c : s) c = c == '-' ? '_' : (c == '_' ? '-' : c);
      if (s == w) s += "_";
      break;
  }
  return s;
}

std::string dq(const std::string& s) { return "\"" + s + "\""; }

// Values of any type, for "wrong type" mutations.
std::string wrong_type_value(Rng& r) {
  static const std::vector<std::string> v = {
      "\"text\"", "\"0.5\"", "''", "'literal'", "\"\"\"multi\nline\"\"\"", "true", "false", "[]", "[1.0, 2.0]",
      "[1, \"a\"]", "[[1.0]]", "[[]]", "{}", "{ a = 1 }", "{ x = { y = 2 } }", "1979-05-27", "07:32:00",
      "1979-05-27T07:32:00Z", "3", "3.5", "-7", "0", "0.0", "nan", "inf", "1e308"};
  return r.pick(v);
}

std::string float_value(const KeyDecl& d, Rng& r) {
  const double lo = d.range.lo, hi = d.range.hi, def = default_number(d);
  static const std::vector<double> special = {0.0,     -0.0,  1e308, -1e308, 1e-308, -1e-308,
                                              5e-324,  -5e-324, std::numeric_limits<double>::max(),
                                              kInf,    -kInf, kNaN,  -kNaN,  1e-300, 1e300, -1.0,
                                              1e9,     1e-9,  1e-12, 1e12};
  switch (r.below(7)) {
    case 0: return fmt(r.pick(special));
    case 1: {  // a boundary of the range and its neighbours on both sides
      std::vector<double> b;
      for (double x : {lo, hi})
        if (std::isfinite(x)) {
          b.push_back(x);
          b.push_back(std::nextafter(x, -kInf));
          b.push_back(std::nextafter(x, kInf));
        }
      return fmt(b.empty() ? r.pick(special) : r.pick(b));
    }
    case 2: {  // the default scaled
      static const std::vector<double> f = {-1.0, 0.5, 0.9, 1.1, 2.0, 10.0, 100.0, 1e3, 1e-3, 1e6, 1e-6};
      return fmt((def != 0.0 ? def : 0.1) * r.pick(f));
    }
    case 3: case 4: {  // in range (most are accepted: feeds the run sample)
      if (std::isfinite(lo) && std::isfinite(hi)) return fmt(lo + (hi - lo) * r.unit());
      const double base = def != 0.0 ? std::abs(def) : 0.1;
      const double x = base * std::pow(4.0, 2.0 * r.unit() - 1.0);
      return fmt(lo >= 0.0 || r.chance(0.7) ? x : -x);
    }
    case 5: {  // TOML spellings of numbers, valid and not
      static const std::vector<std::string> t = {
          "1_0.5", "+0.5", "0x1F", "0o17", "0b101", "1e400", "-1e400", "1E2", ".5", "5.", "00.5", "1e", "--1.0",
          "nan(0x1)", "NaN", "Inf", "1.0f", "0.5 0.5", "1,5", "1__0.0", "-inf", "+inf", "+nan", "0.1e-400",
          "9223372036854775807", "-9223372036854775808", "9223372036854775808", "1.7976931348623159e308"};
      return r.pick(t);
    }
    default: {  // an integer literal where a float is declared
      const double x = std::clamp(std::round(def * (0.5 + r.unit())), -1e15, 1e15);
      return std::to_string(static_cast<long long>(x));
    }
  }
}

std::string int_value(const KeyDecl& d, Rng& r) {
  const double lo = d.range.lo, hi = d.range.hi;
  auto i64 = [](double x) { return std::to_string(static_cast<long long>(x)); };
  switch (r.below(6)) {
    case 0: {
      std::vector<std::string> b;
      for (double x : {lo, hi})
        if (std::isfinite(x) && std::abs(x) < 9e18) {
          b.push_back(i64(x));
          b.push_back(i64(x - 1));
          b.push_back(i64(x + 1));
        }
      if (b.empty()) b.push_back("0");
      return r.pick(b);
    }
    case 1: {
      static const std::vector<std::string> s = {"0", "-1", "1", "2", "3", "9223372036854775807",
                                                 "-9223372036854775808", "9223372036854775808", "2147483647",
                                                 "2147483648", "4294967296", "-2147483649", "99999999999999999999"};
      return r.pick(s);
    }
    case 2: {
      static const std::vector<std::string> s = {"1e3", "4.0", "8.5", "0x10", "0o20", "0b100", "1_0", "+5",
                                                 "007", "-0", "16.0", "nan", "inf", "\"16\""};
      return r.pick(s);
    }
    default: {  // small in-range counts: cheap grids for the run sample
      const double a = std::isfinite(lo) ? lo : 0.0;
      const double b = std::min(std::isfinite(hi) ? hi : 1e9, a + 200.0);
      return i64(std::floor(a + (b - a + 1.0) * r.unit()));
    }
  }
}

// A string with TOML escapes and control characters (a test of the canonical text's quoting).
std::string tricky_string(Rng& r) {
  static const std::vector<std::string> s = {
      "\"\"", "\"tab\\there\"", "\"cr\\rhere\"", "\"bell\\u0007\"", "\"nul\\u0000nul\"", "\"del\\u007F\"",
      "\"bs\\b ff\\f\"", "\"quote \\\" backslash \\\\\"", "\"emoji \\U0001F600\"", "\"\\uD800\"",
      "'C:\\path\\n'", "\"\"\"two\nlines\"\"\"", "'''raw\nlines'''", "\"caf\xC3\xA9\"", "\"bad \xC3 utf8\"",
      "\"# not a comment\"", "\"[vessel]\"", "\"a = 1\"", "\"unterminated", "\"\\x41\""};
  return r.pick(s);
}

std::string enum_value(const KeyDecl& d, Rng& r) {
  std::vector<std::string> ch(d.choices.begin(), d.choices.end());
  if (ch.empty()) return tricky_string(r);
  switch (r.below(4)) {
    case 0: return dq(r.pick(ch));  // valid
    case 1: case 2: return dq(misspell(r.pick(ch), r));
    default: {
      static const std::vector<std::string> s = {"\"\"", "\" \"", "\"none\"", "\"hydrostatic,fluid\"", "\"fluid \"",
                                                 "\"FLUID\"", "\"box\\u0000\""};
      return r.pick(s);
    }
  }
}

std::string float_list(const KeyDecl& d, Rng& r) {
  const std::size_t n = r.chance(0.6) && d.width > 0 ? static_cast<std::size_t>(d.width) : r.below(9);
  std::string s = "[";
  for (std::size_t k = 0; k < n; ++k) s += (k ? ", " : "") + (r.chance(0.8) ? fmt(10.0 * r.unit()) : float_value(d, r));
  s += "]";
  switch (r.below(8)) {
    case 0: return "[" + s + "]";
    case 1: return "[1.0, \"a\", true, 2.0, 3.0, 4.0]";
    case 2: {
      std::string big = "[";
      for (int k = 0; k < 10000; ++k) big += (k ? ",0.5" : "0.5");
      return big + "]";
    }
    default: return s;
  }
}

std::string vec_list(const KeyDecl& d, Rng& r) {
  const std::size_t rows = r.chance(0.05) ? 1000 : r.below(4);
  std::string s = "[";
  for (std::size_t k = 0; k < rows; ++k) {
    const std::size_t w = r.chance(0.85) ? static_cast<std::size_t>(d.width) : r.below(8);
    s += k ? ", [" : "[";
    for (std::size_t q = 0; q < w; ++q) {
      // mostly plausible coordinates near the 2D domains of the presets, so some are accepted
      const double x = r.chance(0.9) ? (q % 2 == 0 ? -0.4 : 0.4) + 0.8 * (r.unit() - 0.5)
                                     : r.pick(std::vector<double>{kNaN, kInf, -kInf, 1e308, -0.0, 5e-324});
      s += (q ? ", " : "") + fmt(x);
    }
    s += "]";
  }
  s += "]";
  if (r.chance(0.1)) return "[[[0.0, 0.0, 0.0]]]";
  if (r.chance(0.1)) return "[1.0, 2.0, 3.0]";
  return s;
}

std::string enum_list(const KeyDecl& d, Rng& r) {
  std::vector<std::string> ch(d.choices.begin(), d.choices.end());
  std::string s = "[";
  const std::size_t n = r.below(ch.size() + 2);
  for (std::size_t k = 0; k < n; ++k) {
    std::string e = r.pick(ch);
    if (r.chance(0.15)) e = misspell(e, r);
    s += (k ? ", " : "") + dq(e);
  }
  return s + "]";
}

// A value for the key, of its type (most of them) or not.
std::string typed_value(const KeyDecl& d, Rng& r) {
  switch (d.type) {
    case Type::Float: return float_value(d, r);
    case Type::Int: return int_value(d, r);
    case Type::Bool: return r.chance(0.5) ? (r.chance(0.5) ? "true" : "false") : r.pick(std::vector<std::string>{"True", "1", "yes", "\"true\"", "tru"});
    case Type::String: return tricky_string(r);
    case Type::Enum: return enum_value(d, r);
    case Type::FloatList: return float_list(d, r);
    case Type::VecList: return vec_list(d, r);
    case Type::EnumList: return enum_list(d, r);
  }
  return "0";
}

const KeyDecl& random_decl(Rng& r) { return r.pick(sl::config::schema()); }

const KeyDecl& random_decl_of(Rng& r, std::initializer_list<Type> types) {
  std::vector<const KeyDecl*> v;
  for (const auto& d : sl::config::schema())
    if (std::find(types.begin(), types.end(), d.type) != types.end()) v.push_back(&d);
  return *r.pick(v);
}

std::string random_ident(Rng& r) {
  std::string s;
  const std::size_t n = 1 + r.below(12);
  for (std::size_t k = 0; k < n; ++k) s += static_cast<char>('a' + r.below(26));
  return s;
}

std::string random_section(Rng& r) { return std::string(r.pick(sl::config::sections())); }

// ---- mutations ---------------------------------------------------------------------------------
// Each changes `text` and returns a one-line description for the reports.
using Mutation = std::string (*)(std::string&, Rng&);

std::string m_set_typed(std::string& t, Rng& r) {
  const KeyDecl& d = random_decl(r);
  const std::string v = typed_value(d, r);
  set_value(t, d.section(), d.name(), v);
  return "set " + std::string(d.key) + " = " + printable(v);
}

std::string m_wrong_type(std::string& t, Rng& r) {
  const KeyDecl& d = random_decl(r);
  std::string v = wrong_type_value(r);
  if (d.type == Type::Float && r.chance(0.3)) v = std::to_string(r.below(100));  // integer for float
  if (d.type == Type::Int && r.chance(0.3)) v = fmt(static_cast<double>(r.below(100)) + 0.5);  // float for integer
  set_value(t, d.section(), d.name(), v);
  return "wrong type " + std::string(d.key) + " = " + printable(v);
}

std::string m_misspell_enum(std::string& t, Rng& r) {
  const KeyDecl& d = random_decl_of(r, {Type::Enum, Type::EnumList});
  const std::string v = d.type == Type::Enum ? dq(misspell(std::string(r.pick(d.choices)), r)) : enum_list(d, r);
  set_value(t, d.section(), d.name(), v);
  return "misspelt " + std::string(d.key) + " = " + printable(v);
}

std::string m_unknown_key(std::string& t, Rng& r) {
  const std::string sec = random_section(r);
  std::string name;
  switch (r.below(7)) {
    case 0: {
      std::vector<std::string_view> own;
      for (const auto& d : sl::config::schema())
        if (d.section() == sec) own.push_back(d.name());
      name = misspell(std::string(r.pick(own)), r);
      if (name.find(' ') != std::string::npos) name = dq(name);
      break;
    }
    case 1: {
      const auto& a = r.pick(sl::config::key_aliases()).first;
      name = std::string(a.substr(a.find('.') + 1));
      break;
    }
    case 2: name = std::string(random_decl(r).name()); break;  // maybe a key of another section
    case 3: name = random_ident(r); break;
    case 4: name = dq(std::string(random_decl(r).name())); break;  // a quoted key
    case 5: name = std::string(random_decl(r).name()) + "." + random_ident(r); break;  // dotted
    default: name = "\"l\xC3\xA4nge\""; break;
  }
  std::vector<std::string> lines = split_lines(t);
  const Layout L = scan(lines);
  const std::string line = name + " = " + (r.chance(0.5) ? "1.0" : wrong_type_value(r));
  std::size_t at = lines.size();
  for (const auto& [l, s] : L.headers)
    if (s == sec) at = l + 1;
  if (at == lines.size()) {
    lines.push_back("[" + sec + "]");
    at = lines.size();
  }
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), line);
  t = join_lines(lines);
  return "unknown key [" + sec + "] " + printable(line);
}

std::string m_unknown_section(std::string& t, Rng& r) {
  const std::string sec = random_section(r);
  static const std::vector<std::string> fmts = {"[%]", "[[%]]", "[%.sub]", "[\"%\"]", "[ % ]", "[]", "[%", "%]",
                                                "[#]", "[%.%]", "[a.b.c.d.e.f]"};
  std::string h = r.pick(fmts);
  const std::string name = r.chance(0.5) ? misspell(sec, r) : (r.chance(0.5) ? sec : random_ident(r));
  for (std::size_t p; (p = h.find('%')) != std::string::npos;) h.replace(p, 1, name);
  std::vector<std::string> lines = split_lines(t);
  if (r.chance(0.5)) h += "\nx = 1";
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(r.below(lines.size() + 1)), h);
  t = join_lines(lines);
  return "section header " + printable(h);
}

std::string m_duplicate_key(std::string& t, Rng& r) {
  std::vector<std::string> lines = split_lines(t);
  const Layout L = scan(lines);
  if (L.keys.empty()) return "duplicate key: none";
  const KeyLine& k = r.pick(L.keys);
  const KeyDecl* d = sl::config::find_decl(k.section + "." + k.name);
  const std::string v = d ? typed_value(*d, r) : "1.0";
  if (r.chance(0.7)) {
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(k.line) + 1, k.name + " = " + v);
  } else {  // the same section opened a second time
    lines.push_back("[" + k.section + "]");
    lines.push_back(k.name + " = " + v);
  }
  t = join_lines(lines);
  return "duplicate key " + k.section + "." + k.name + " = " + printable(v);
}

std::string m_delete_line(std::string& t, Rng& r) {
  std::vector<std::string> lines = split_lines(t);
  const std::size_t i = r.below(lines.size());
  const std::string gone = lines[i];
  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
  t = join_lines(lines);
  return "delete line " + std::to_string(i + 1) + " '" + printable(gone, 40) + "'";
}

std::string m_duplicate_line(std::string& t, Rng& r) {
  std::vector<std::string> lines = split_lines(t);
  const std::size_t i = r.below(lines.size());
  const std::size_t at = r.chance(0.5) ? i + 1 : r.below(lines.size() + 1);
  const std::string copy = lines[i];
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), copy);
  t = join_lines(lines);
  return "duplicate line " + std::to_string(i + 1) + " '" + printable(copy, 40) + "' at " + std::to_string(at + 1);
}

std::string m_move_key(std::string& t, Rng& r) {
  std::vector<std::string> lines = split_lines(t);
  const Layout L = scan(lines);
  if (L.keys.empty()) return "move key: none";
  const KeyLine k = r.pick(L.keys);
  std::string line = lines[k.line];
  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k.line));
  std::size_t at = 0;
  if (r.chance(0.4)) {  // to the top as a dotted key: section.name = value
    line = k.section + "." + line.substr(line.find_first_not_of(" \t"));
  } else {
    const Layout M = scan(lines);
    at = M.headers.empty() ? lines.size() : r.pick(M.headers).first + 1;
  }
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(std::min(at, lines.size())), line);
  t = join_lines(lines);
  return "move key " + k.section + "." + k.name + " to line " + std::to_string(at + 1) + ": '" + printable(line, 40) + "'";
}

std::string m_swap_values(std::string& t, Rng& r) {
  std::vector<std::string> lines = split_lines(t);
  const Layout L = scan(lines);
  if (L.keys.size() < 2) return "swap values: too few keys";
  const std::size_t ia = r.below(L.keys.size()), ib = (ia + 1 + r.below(L.keys.size() - 1)) % L.keys.size();
  const KeyLine &a = L.keys[ia], &b = L.keys[ib];
  const std::string va = lines[a.line].substr(a.eq + 1), vb = lines[b.line].substr(b.eq + 1);
  lines[a.line] = lines[a.line].substr(0, a.eq + 1) + vb;
  lines[b.line] = lines[b.line].substr(0, b.eq + 1) + va;
  t = join_lines(lines);
  return "swap values of " + a.section + "." + a.name + " and " + b.section + "." + b.name;
}

std::string m_truncate(std::string& t, Rng& r) {
  const std::size_t n = r.below(t.size() + 1);
  t.resize(n);
  return "truncate at byte " + std::to_string(n);
}

std::string m_insert_bytes(std::string& t, Rng& r) {
  static const std::vector<std::string> palette = {
      std::string(1, '\0'), "\xFF", "\xFE", "\xC3", "\x80", "\xED\xA0\x80", "\xEF\xBB\xBF", "\xF4\x90\x80\x80",
      "[", "]", "\"", "'", "=", "#", "\n", "\r", "\r\n", "\t", " ", "{", "}", ",", ".", "\\", "\x7F", "\x01"};
  std::string ins;
  const std::size_t n = 1 + r.below(16);
  for (std::size_t k = 0; k < n; ++k) {
    if (r.chance(0.2)) ins += static_cast<char>(r.byte());
    else ins += r.pick(palette);
  }
  const std::size_t at = r.below(t.size() + 1);
  t.insert(at, ins);
  return "insert bytes '" + printable(ins) + "' at byte " + std::to_string(at);
}

std::string m_long_string(std::string& t, Rng& r) {
  const std::string xs(kLong, 'x');
  switch (r.below(6)) {
    case 0: set_value(t, "run", "title", dq(xs)); return "run.title = \"x\" * 100 kB";
    case 1: {
      std::string u;
      while (u.size() < kLong) u += "\xC3\xA9\xE2\x82\xAC";  // valid multibyte UTF-8
      set_value(t, "run", "title", dq(u));
      return "run.title = UTF-8 text of 100 kB";
    }
    case 2: {
      const KeyDecl& d = random_decl_of(r, {Type::Enum});
      set_value(t, d.section(), d.name(), dq(xs));
      return std::string(d.key) + " = \"x\" * 100 kB";
    }
    case 3: t += "\n# " + xs + "\n"; return "a comment of 100 kB";
    case 4: {
      const KeyDecl& d = random_decl_of(r, {Type::Float});
      const std::string v = r.chance(0.5) ? "1" + std::string(kLong, '0') + ".0" : "0." + std::string(kLong, '1');
      set_value(t, d.section(), d.name(), v);
      return std::string(d.key) + " = a number of 100 kB of digits";
    }
    default: {
      // A long unknown key name in a known section: the did-you-mean search sees it. 8 kB, not
      // 100 kB: the search costs ~40 us per byte of the name (4 s at 100 kB, reported), which
      // would dominate the fuzz's time.
      t += "\n[" + random_section(r) + "]\n" + std::string(kLongKey, 'k') + " = 1.0\n";
      return "a key name of 8 kB";
    }
  }
}

std::string m_deep_nesting(std::string& t, Rng& r) {
  static const std::vector<std::size_t> depths = {50, 255, 256, 257, 1000, 10000, 100000};
  const std::size_t depth = r.pick(depths);
  const KeyDecl& d = random_decl(r);
  std::string v;
  switch (r.below(3)) {
    case 0: v = std::string(depth, '[') + "1.0" + std::string(depth, ']'); break;
    case 1: v = std::string(depth, '['); break;  // unbalanced
    default:
      for (std::size_t k = 0; k < depth; ++k) v += "{a=";
      v += "1";
      v += std::string(depth, '}');
  }
  set_value(t, d.section(), d.name(), v);
  return std::string(d.key) + " = nested to depth " + std::to_string(depth) + " '" + printable(v, 12) + "'";
}

std::string m_empty(std::string& t, Rng& r) {
  static const std::vector<std::string> e = {"", "\n", " \t\n\n  ", "\xEF\xBB\xBF", "# nothing here\n", "[run]\n",
                                             std::string(1, '\0'), "\r\n\r\n"};
  t = r.pick(e);
  return "empty file '" + printable(t) + "'";
}

struct Kind {
  Mutation f;
  int weight;
};
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> k = {
      {m_set_typed, 34}, {m_wrong_type, 8},     {m_misspell_enum, 4}, {m_unknown_key, 5},   {m_unknown_section, 3},
      {m_duplicate_key, 4}, {m_delete_line, 8}, {m_duplicate_line, 5}, {m_move_key, 3},    {m_swap_values, 6},
      {m_truncate, 4},   {m_insert_bytes, 6},   {m_long_string, 2},   {m_deep_nesting, 2}, {m_empty, 1}};
  return k;
}

struct Mutated {
  std::string preset, text;
  std::vector<std::string> what;
  std::string describe(const char* sep = "\n    - ") const {
    std::string s = "preset " + preset + ", mutations:";
    for (const auto& w : what) s += sep + w;
    return s;
  }
};

// File `index` of the fuzz: a preset with 1-4 mutations, a pure function of (kSeed, index).
Mutated mutate(std::size_t index) {
  Rng r(kSeed ^ (0x9E3779B97F4A7C15ULL * (index + 1)));
  const auto& ps = sl::config::presets();
  const auto& p = r.pick(ps);
  Mutated m{std::string(p.name), std::string(p.text), {}};
  int total = 0;
  for (const auto& k : kinds()) total += k.weight;
  const std::size_t n = 1 + r.below(4);
  for (std::size_t j = 0; j < n; ++j) {
    int x = static_cast<int>(r.below(static_cast<std::size_t>(total)));
    for (const auto& k : kinds()) {
      if (x < k.weight) {
        m.what.push_back(k.f(m.text, r));
        break;
      }
      x -= k.weight;
    }
  }
  return m;
}

// ---- harness -----------------------------------------------------------------------------------
fs::path scratch_root() {
  const fs::path q = fs::temp_directory_path() / ("sl_test_fuzz_" + std::to_string(getpid()));
  fs::create_directories(q);
  return q;
}

std::string case_name(std::size_t i) { return "fuzz_" + std::to_string(i); }

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// A failing case file is kept in $SL_FUZZ_KEEP (if set), for the bug report.
void keep(const fs::path& p) {
  if (const char* dir = std::getenv("SL_FUZZ_KEEP")) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::copy_file(p, fs::path(dir) / p.filename(), fs::copy_options::overwrite_existing, ec);
  }
}

// The file text for a report: whole if short, else its first 2 kB.
std::string excerpt(const std::string& text) { return printable(text, 2048); }

// std::cout / std::cerr into strings while an in-process command runs.
class Capture {
 public:
  Capture() : out_(std::cout.rdbuf(o_.rdbuf())), err_(std::cerr.rdbuf(e_.rdbuf())) {}
  ~Capture() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
    std::cout.clear();
    std::cerr.clear();
  }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  std::string err() const { return e_.str(); }

 private:
  std::ostringstream o_, e_;
  std::streambuf* out_;
  std::streambuf* err_;
};

int cli(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  return sl::cli_main(static_cast<int>(a.size()), argv.data());
}

// Aborts the process, naming the file, if one in-process check runs longer than the limit (a hang
// would otherwise only show as the ctest timeout).
class Watchdog {
 public:
  explicit Watchdog(double limit_s) : limit_(limit_s), th_([this] { loop(); }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    th_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
  void start(std::size_t index) {
    since_.store(now());
    current_.store(static_cast<long long>(index));
  }
  void done() { current_.store(-1); }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (!cv_.wait_for(l, std::chrono::milliseconds(200), [this] { return stop_; })) {
      const long long i = current_.load();
      if (i >= 0 && now() - since_.load() > limit_) {
        const std::string msg = "\nFuzz: `check` of " + case_name(static_cast<std::size_t>(i)) +
                                ".toml hangs (more than " + std::to_string(static_cast<int>(limit_)) +
                                " s): aborting\n" + mutate(static_cast<std::size_t>(i)).describe() + "\n";
        [[maybe_unused]] const auto w = ::write(2, msg.data(), msg.size());
        std::abort();
      }
    }
  }
  double limit_;
  std::atomic<long long> current_{-1};
  std::atomic<double> since_{0.0};
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread th_;
};

// The `sidelaunch` executable (it moves from app/ to the top of the build directory).
fs::path binary() {
  for (const char* p : {SIDELAUNCH_BINARY_DIR "/sidelaunch", SIDELAUNCH_BINARY_DIR "/app/sidelaunch"})
    if (fs::is_regular_file(p)) return p;
  return {};
}

struct Proc {
  int rc = -1;      // exit code if it exited
  int signal = 0;   // the signal that killed it
  bool hung = false;
  double seconds = 0.0;
  std::string log;  // stdout + stderr
};

// Run `args` (args[0] the executable) with stdout+stderr into `log`, killed after `limit_s` s
// of wall clock. The child is limited to 512 MB per output file: a runaway output loop dies of
// SIGXFSZ instead of filling the disk. (No address-space limit: ASan reserves terabytes of it;
// the grids of the sample are small.)
Proc spawn(const std::vector<std::string>& args, const fs::path& log, double limit_s) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (fd < 0 || in < 0) _exit(126);
    dup2(in, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    rlimit fsz{512ul << 20, 512ul << 20};
    setrlimit(RLIMIT_FSIZE, &fsz);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Proc p;
  if (pid < 0) return p;
  int st = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == pid) break;
    if (p.seconds > limit_s) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      p.hung = true;
      break;
    }
    usleep(10000);
  }
  if (!p.hung) {
    if (WIFEXITED(st)) p.rc = WEXITSTATUS(st);
    if (WIFSIGNALED(st)) p.signal = WTERMSIG(st);
  }
  std::ifstream in(log, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  p.log = ss.str();
  return p;
}

bool contains(const std::string& s, const char* t) { return s.find(t) != std::string::npos; }

// The last `n` bytes of a log, for the reports.
std::string tail(const std::string& s, std::size_t n = 1500) { return s.size() > n ? "..." + s.substr(s.size() - n) : s; }

// A float value far from the preset's: not finite, subnormal, or beyond a factor 1000 either way.
bool extreme(const sl::config::Value& v, const sl::config::Value& base) {
  const double* x = std::get_if<double>(&v);
  const double* b = std::get_if<double>(&base);
  if (!x || !b) return false;
  if (!std::isfinite(*x) || (*x != 0.0 && std::abs(*x) < std::numeric_limits<double>::min())) return true;
  const double ax = std::abs(*x), ab = std::abs(*b);
  return ab > 0.0 ? (ax > 1e3 * ab || (ax > 0.0 && ax < 1e-3 * ab)) : ax > 1e3;
}

}  // namespace

// 10,000 mutated files through `check` in-process: only 0 or 2, nothing thrown, no hang; an
// accepted case's canonical text is accepted again with the same values.
TEST(Fuzz, CheckTenThousandMutatedCases) {
  const fs::path dir = scratch_root();
  std::size_t accepted = 0, refused = 0, bad_exit = 0, thrown = 0, roundtrip = 0, reported = 0;
  double slowest = 0.0;
  std::size_t slowest_i = 0;
  const auto t_all = std::chrono::steady_clock::now();
  {
    Watchdog dog(kCheckWallLimit);
    for (std::size_t i = 0; i < kFiles; ++i) {
      const Mutated m = mutate(i);
      const fs::path p = dir / (case_name(i) + ".toml");
      write_file(p, m.text);
      int rc = -1;
      std::string what, err;
      const auto t0 = std::chrono::steady_clock::now();
      dog.start(i);
      {
        Capture cap;
        try {
          rc = cli({"sidelaunch", "check", p.string()});
        } catch (const std::exception& e) {
          what = std::string("exception: ") + e.what();
        } catch (...) {
          what = "exception of unknown type";
        }
        err = cap.err();
      }
      dog.done();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s > slowest) {
        slowest = s;
        slowest_i = i;
      }
      auto fail = [&](const std::string& why) {
        keep(p);
        if (++reported <= 25)
          ADD_FAILURE() << case_name(i) << ".toml: " << why << "\n  " << m.describe() << "\n  stderr: "
                        << printable(tail(err, 600), 600) << "\n  file: " << excerpt(m.text);
      };
      if (!what.empty()) {
        ++thrown;
        fail("`check` let an " + what + " escape");
      } else if (rc != 0 && rc != 2) {
        ++bad_exit;
        fail("`check` exit code " + std::to_string(rc) + " (only 0 and 2 are documented)");
      }
      if (rc == 0) {
        ++accepted;
        // The resolved case (`check --print`, the case recorded in a run's output) reads back.
        const auto r = sl::config::parse_case(m.text, p.string(), case_name(i));
        if (!r.ok()) {
          ++roundtrip;
          fail("cli check accepted it but parse_case refuses it:\n" + r.report());
        } else {
          const std::string canon = r.value->canonical_toml();
          const auto back = sl::config::parse_case(canon, "canonical.toml", case_name(i));
          std::string diff;
          if (!back.ok()) {
            diff = "its canonical text is refused:\n" + back.report();
          } else {
            for (const auto& d : sl::config::schema())
              if (!(r.value->value(d.key) == back.value->value(d.key)))
                diff += std::string(d.key) + ": " + printable(sl::config::to_toml(r.value->value(d.key))) + " reads back as " +
                        printable(sl::config::to_toml(back.value->value(d.key))) + "; ";
          }
          if (!diff.empty()) {
            ++roundtrip;
            fail("canonical text does not round-trip: " + printable(diff, 1500));
          }
        }
      } else if (rc == 2) {
        ++refused;
      }
      fs::remove(p);
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::cout << "[ fuzz     ] check of " << kFiles << " mutated case files in " << total << " s: " << accepted
            << " accepted (exit 0), " << refused << " refused (exit 2), " << bad_exit << " other exit codes, " << thrown
            << " exceptions, " << roundtrip << " canonical round-trip failures\n"
            << "[ fuzz     ] slowest check: " << case_name(slowest_i) << " (" << slowest * 1e3 << " ms), "
            << mutate(slowest_i).describe() << "\n";
  EXPECT_EQ(accepted + refused, kFiles);
  EXPECT_GT(accepted, kFiles / 20) << "too few accepted files: the mutations no longer reach the runs";
  EXPECT_GT(refused, kFiles / 4);
  fs::remove_all(dir);
}

// A sample of the accepted files run by the real executable for 0.05 s: exit code 0, 1, 3 or 4,
// no signal, no hang, no sanitizer report, the HDF5 file written.
TEST(Fuzz, RunSampleOfAcceptedCases) {
  const fs::path bin = binary();
  ASSERT_FALSE(bin.empty()) << "no sidelaunch executable in " SIDELAUNCH_BINARY_DIR;
  const fs::path dir = scratch_root();
  struct Pick {
    std::size_t index;
    std::vector<std::string> sets;
    double cells;
  };
  // One file per 1/48 of the indices: among the first kRunScan of the slot, the one accepted by
  // `check` (in-process, with the same overrides as its run) with a small enough grid that gives
  // the most keys a value other than its unmutated preset's, an extreme value counting thrice (the
  // most hostile case that still passes `check`). parse_case ranks the candidates; `check`, which
  // also tests the hull's start pose against the canal, has the last word.
  std::vector<Pick> picks;
  for (std::size_t k = 0; k < kRunSlots; ++k) {
    std::vector<std::string> sets = {"run.t_end=0.05"};
    if (k % 3 == 2) sets.push_back("run.model=fluid");
    std::vector<std::pair<std::size_t, Pick>> ranked;  // (score, candidate)
    const std::size_t first = k * kFiles / kRunSlots, last = std::min((k + 1) * kFiles / kRunSlots, first + kRunScan);
    for (std::size_t i = first; i < last; ++i) {
      const Mutated m = mutate(i);
      const auto r = sl::config::parse_case(m.text, case_name(i) + ".toml", case_name(i), sets);
      if (!r.ok()) continue;
      const auto& c = *r.value;
      const double cells = static_cast<double>(c.i("grid.nx")) * static_cast<double>(c.i("grid.ny")) *
                           static_cast<double>(c.i("grid.nz"));
      if (cells > kMaxRunCells) continue;
      const auto base = sl::config::parse_case(sl::config::find_preset(m.preset)->text, "preset", m.preset, sets);
      std::size_t score = 0;
      for (const auto& d : sl::config::schema())
        if (base.ok() && c.origin(d.key).kind == sl::config::Origin::Kind::File &&
            !(base.value->value(d.key) == c.value(d.key)))
          score += extreme(c.value(d.key), base.value->value(d.key)) ? 3 : 1;
      ranked.push_back({score, Pick{i, sets, cells}});
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [score, pk] : ranked) {
      const fs::path file = dir / (case_name(pk.index) + ".toml");
      write_file(file, mutate(pk.index).text);
      std::vector<std::string> args = {"sidelaunch", "check", file.string()};
      for (const auto& s : sets) {
        args.push_back("--set");
        args.push_back(s);
      }
      int rc = -1;
      {
        Capture cap;
        rc = cli(args);
      }
      fs::remove(file);
      if (rc == 0) {
        picks.push_back(pk);
        break;
      }
    }
  }
  ASSERT_GE(picks.size(), kMinRuns) << "too few accepted files with small grids";

  std::map<int, int> codes;  // exit code -> count (-1: hang, 1000+s: signal s)
  std::size_t failures = 0;
  double slowest = 0.0;
  std::size_t slowest_i = 0;
  for (const auto& pk : picks) {
    const Mutated m = mutate(pk.index);
    const std::string name = case_name(pk.index);
    const fs::path file = dir / (name + ".toml"), out = dir / ("out_" + name);
    write_file(file, m.text);
    // One thread: the runs share the machine (CI and the developers' sessions).
    std::vector<std::string> args = {bin.string(), "run", file.string()};
    for (const auto& s : pk.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    for (const char* a : {"--threads", "1", "--out"}) args.push_back(a);
    args.push_back(out.string());
    const Proc p = spawn(args, dir / (name + ".log"), kRunWallLimit);
    if (p.seconds > slowest) {
      slowest = p.seconds;
      slowest_i = pk.index;
    }
    ++codes[p.hung ? -1 : (p.signal ? 1000 + p.signal : p.rc)];
    std::string why;
    const bool sanitizer = contains(p.log, "Sanitizer") || contains(p.log, "runtime error:");
    if (p.hung) {
      why = "hangs: still running after " + std::to_string(static_cast<int>(kRunWallLimit)) + " s";
    } else if (p.signal) {
      why = std::string("killed by signal ") + std::to_string(p.signal) + " (" + strsignal(p.signal) + ")" +
            (p.signal == SIGXFSZ ? ": an output file grew beyond 512 MB" : "");
    } else if (sanitizer) {
      why = "sanitizer report (exit code " + std::to_string(p.rc) + ")";
    } else if (p.rc == 2) {
      why = "exit code 2 (bad input) although `check` accepted the same file and overrides";
    } else if (p.rc != 0 && p.rc != 1 && p.rc != 3 && p.rc != 4) {
      why = "exit code " + std::to_string(p.rc) + " is not documented for a run";
    } else if ((p.rc == 0 || p.rc == 3 || p.rc == 4) && !fs::exists(out / (name + ".h5"))) {
      why = "exit code " + std::to_string(p.rc) + " but no " + (out / (name + ".h5")).string();
    }
    std::cout << "[ fuzz     ] run " << name << " (" << pk.cells << " cells" << (pk.sets.size() > 1 ? ", fluid" : "")
              << "): " << (p.hung ? std::string("HANG") : p.signal ? "signal " + std::to_string(p.signal) : "exit " + std::to_string(p.rc))
              << " in " << p.seconds << " s" << (p.rc == 1 ? "  <- exit 1 (internal error): see its log" : "") << "\n"
              << "[ fuzz     ]   " << m.describe(" | ") << "\n";
    if (!why.empty()) {
      ++failures;
      keep(file);
      ADD_FAILURE() << name << ".toml: `run` " << why << "\n  " << m.describe() << "\n  command:"
                    << [&] { std::string s; for (const auto& x : args) s += " " + x; return s; }()
                    << "\n  output: " << tail(p.log) << "\n  file: " << excerpt(m.text);
    } else if (p.rc == 1) {
      // Accepted by the documented codes, but an internal error on a valid case is worth a look.
      std::cout << "[ fuzz     ]   output: " << tail(p.log, 400) << "\n";
    }
  }
  std::cout << "[ fuzz     ] " << picks.size() << " runs, exit codes:";
  for (const auto& [c, n] : codes)
    std::cout << " " << (c == -1 ? std::string("hang") : c >= 1000 ? "signal " + std::to_string(c - 1000) : std::to_string(c))
              << " x" << n;
  std::cout << "; " << failures << " failures; slowest run: " << case_name(slowest_i) << " (" << slowest << " s)\n";
  fs::remove_all(dir);
}
