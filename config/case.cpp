// Case-file loading: TOML (toml++) against the schema, --set overrides, defaults (literal and
// derived), and cross-key checks of the scenario geometry of thesis Appendix A (Figure A.2).
// Every problem becomes a Diagnostic with the key, the file and the line; all are reported together.
#include "config/case.hpp"

#include "config/forced_table.hpp"
#include "config/hull_case.hpp"
#include "config/presets.hpp"
#include "config/resources.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sl::config {

// ---- formatting ------------------------------------------------------------------------------

std::string Diagnostic::format() const {
  std::ostringstream o;
  o << file;
  if (line > 0) {
    o << ":" << line;
    if (column > 0) o << ":" << column;
  }
  o << ": " << (level == Level::Error ? "error" : "warning") << ": ";
  if (!key.empty()) o << key << ": ";
  o << message;
  return o.str();
}

int LoadResult::errors() const {
  return static_cast<int>(std::count_if(diagnostics.begin(), diagnostics.end(),
                                        [](const Diagnostic& d) { return d.level == Diagnostic::Level::Error; }));
}

std::string LoadResult::report() const {
  std::string s;
  for (const auto& d : diagnostics) s += d.format() + "\n";
  return s;
}

namespace {

std::string fmt_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that round-trips
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  // TOML needs a digit before the exponent's mantissa point: "1e-06" is fine, "1.0" too.
  return s;
}

// A TOML basic string. TOML forbids control characters other than tab in it, so they are
// escaped (\r, \u0000, \u007F, ...): a title holding one must read back (canonical_toml).
std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      case '\b': o += "\\b"; break;
      case '\f': o += "\\f"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
          char u[8];
          std::snprintf(u, sizeof u, "\\u%04X", static_cast<unsigned>(static_cast<unsigned char>(ch)));
          o += u;
        } else {
          o += ch;
        }
    }
  }
  return o + "\"";
}

// Whether `s` is well-formed UTF-8: no stray or missing continuation bytes, no overlong forms,
// no surrogates, nothing above U+10FFFF. TOML text must be; toml++ checks a file, but a --set
// bare word would reach the Case (and its canonical text) unchecked.
bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;  // continuation bytes
    char32_t cp = b, min = 0;
    if ((b >> 5) == 0x6) {
      n = 1;
      cp = b & 0x1fu;
      min = 0x80;
    } else if ((b >> 4) == 0xe) {
      n = 2;
      cp = b & 0x0fu;
      min = 0x800;
    } else if ((b >> 3) == 0x1e) {
      n = 3;
      cp = b & 0x07u;
      min = 0x10000;
    } else if (b >= 0x80) {
      return false;  // a continuation byte without a lead, or 0xf8..0xff
    }
    if (i + n >= s.size()) return false;  // truncated
    for (std::size_t k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c >> 6) != 0x2) return false;
      cp = (cp << 6) | (c & 0x3fu);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += n + 1;
  }
  return true;
}

std::string fmt_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt_double(v[i]);
  return s + "]";
}

}  // namespace

std::string to_toml(const Value& v) {
  struct V {
    std::string operator()(double d) const { return fmt_double(d); }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return quote(s); }
    std::string operator()(const std::vector<double>& l) const { return fmt_list(l); }
    std::string operator()(const std::vector<std::vector<double>>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + fmt_list(l[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + quote(l[i]);
      return s + "]";
    }
  };
  return std::visit(V{}, v);
}

// ---- Case ------------------------------------------------------------------------------------

const Value& Case::value(std::string_view key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("sl::config::Case: no key '" + std::string(key) + "'");
  return it->second;
}

const Origin& Case::origin(std::string_view key) const {
  static const Origin none{};
  auto it = origins_.find(key);
  return it == origins_.end() ? none : it->second;
}

bool Case::given(std::string_view key) const {
  const auto k = origin(key).kind;
  return k == Origin::Kind::File || k == Origin::Kind::Set;
}

namespace {
template <class T>
const T& get_as(const Case& c, std::string_view key, const char* what) {
  const T* p = std::get_if<T>(&c.value(key));
  if (!p) throw std::logic_error("sl::config::Case: key '" + std::string(key) + "' is not " + what);
  return *p;
}
}  // namespace

double Case::f(std::string_view key) const { return get_as<double>(*this, key, "a float"); }
std::int64_t Case::i(std::string_view key) const { return get_as<std::int64_t>(*this, key, "an integer"); }
bool Case::b(std::string_view key) const { return get_as<bool>(*this, key, "a boolean"); }
const std::string& Case::s(std::string_view key) const { return get_as<std::string>(*this, key, "a string"); }
const std::vector<double>& Case::list(std::string_view key) const {
  return get_as<std::vector<double>>(*this, key, "an array of floats");
}
const std::vector<std::vector<double>>& Case::vecs(std::string_view key) const {
  return get_as<std::vector<std::vector<double>>>(*this, key, "an array of arrays");
}
const std::vector<std::string>& Case::strings(std::string_view key) const {
  return get_as<std::vector<std::string>>(*this, key, "an array of strings");
}

void Case::set(std::string_view key, Value v, Origin o) {
  values_.insert_or_assign(std::string(key), std::move(v));
  origins_.insert_or_assign(std::string(key), std::move(o));
}

std::string Case::canonical_toml() const {
  std::ostringstream o;
  o << "# sidelaunch case '" << name_ << "' (from " << source_ << "), resolved: every key, defaults filled.\n";
  for (const auto& s : overrides_) o << "# --set " << s << "\n";
  std::string_view sec;
  for (const auto& d : schema()) {
    if (d.section() != sec) {
      sec = d.section();
      o << "\n[" << sec << "]\n";
    }
    o << d.name() << " = " << to_toml(value(d.key)) << "  #";
    if (!d.unit.empty() && d.unit != "1") o << " [" << d.unit << "]";
    o << " " << d.help;
    if (origin(d.key).kind == Origin::Kind::Derived) o << " (derived: " << d.derive_text << ")";
    if (origin(d.key).kind == Origin::Kind::Default) o << " (default)";
    o << "\n";
  }
  return o.str();
}

// ---- loading ---------------------------------------------------------------------------------

// Limits on what a valid case may ask for (see cross_checks).
constexpr double kMaxFieldOutputs = 1e4;  // run.t_end / output.interval
constexpr double kMaxSamples = 1e7;       // run.t_end / output.timeseries_interval
constexpr double kMaxSteps = 1e8;         // run.t_end / numerics.dt_max
constexpr double kMaxCells = 2e9;         // nx ny nz
constexpr double kMaxCellGrowth = 1e6;    // largest / smallest cell of a stretched axis

struct CaseLoader {
  Case c;
  std::vector<Diagnostic> diags;
  bool builtin_preset = false;  // the text is a built-in preset (load_case), not the user's file
  std::vector<std::array<double, 7>> forced_rows;  // forced.table, read by forced_checks

  // The hull is released at initial.G (initial.start = "free"), not on the slipway; the forced
  // model starts from forced.start instead.
  bool free_start() const { return c.s("run.model") != "forced" && c.s("initial.start") == "free"; }

  void init(const std::string& name, const std::string& file, const std::vector<std::string>& overrides) {
    c.name_ = name;
    c.source_ = file;
    c.overrides_ = overrides;
  }

  void add(Diagnostic::Level lv, const std::string& file, int line, int col, std::string key, std::string msg) {
    diags.push_back({lv, file, line, col, std::move(key), std::move(msg)});
  }
  void error(const std::string& file, int line, int col, std::string key, std::string msg) {
    add(Diagnostic::Level::Error, file, line, col, std::move(key), std::move(msg));
  }

  static std::string expects(const KeyDecl& d) {
    std::string s = "expects ";
    switch (d.type) {
      case Type::Float: s += "a float"; break;
      case Type::Int: s += "an integer"; break;
      case Type::Bool: s += "a boolean (true or false)"; break;
      case Type::String: s += "a string"; break;
      case Type::Enum: s += "a string"; break;
      case Type::FloatList: s += "an array of floats"; break;
      case Type::VecList: s += "an array of arrays of " + std::to_string(d.width) + " floats"; break;
      case Type::EnumList: s += "an array of strings"; break;
    }
    if (!d.unit.empty() && d.unit != "1") s += " in " + std::string(d.unit);
    if (!d.choices.empty()) {
      s += ", one of";
      for (auto ch : d.choices) s += " \"" + std::string(ch) + "\"";
    }
    return s;
  }

  static std::string node_type(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "the string \"" + n.as_string()->get() + "\"";
      case toml::node_type::integer: return "the integer " + std::to_string(n.as_integer()->get());
      case toml::node_type::floating_point: return "the float " + fmt_double(n.as_floating_point()->get());
      case toml::node_type::boolean: return n.as_boolean()->get() ? "true" : "false";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      default: return "nothing";
    }
  }

  static std::optional<double> number(const toml::node& n) {
    if (auto* fl = n.as_floating_point()) return fl->get();
    if (auto* in = n.as_integer()) return static_cast<double>(in->get());
    return std::nullopt;
  }

  // inf and nan are TOML floats, but no key means them: an infinite length or time would pass
  // every "(0, inf)" range and fail later, far from the input.
  static bool check_finite(double v, std::string& why) {
    if (std::isfinite(v)) return true;
    why = "must be finite, got " + fmt_double(v);
    return false;
  }

  static bool check_range(const KeyDecl& d, double v, std::string& why) {
    if (!check_finite(v, why)) return false;
    if (!d.range.contains(v)) {
      why = "value " + fmt_double(v) + " is out of range " + d.range.describe();
      if (d.range.lo == 0.0 && (v < 0.0 || (d.range.lo_open && v == 0.0)))
        why += (d.range.lo_open ? ": it must be positive" : ": it must not be negative");
      return false;
    }
    return true;
  }

  static std::string enum_hint(const KeyDecl& d, const std::string& v) {
    std::string h = closest(v, d.choices);
    return h.empty() ? std::string() : "; did you mean \"" + h + "\"?";
  }

  // Convert a TOML node to the declared type; on failure return nullopt and the reason.
  static std::optional<Value> convert(const KeyDecl& d, const toml::node& n, std::string& why) {
    auto bad = [&]() -> std::optional<Value> {
      why = expects(d) + ", got " + node_type(n);
      return std::nullopt;
    };
    switch (d.type) {
      case Type::Float: {
        auto v = number(n);
        if (!v) return bad();
        if (!check_range(d, *v, why)) return std::nullopt;
        return Value(*v);
      }
      case Type::Int: {
        auto* in = n.as_integer();
        if (!in) return bad();
        const auto v = in->get();
        if (!check_range(d, static_cast<double>(v), why)) return std::nullopt;
        return Value(static_cast<std::int64_t>(v));
      }
      case Type::Bool: {
        auto* b = n.as_boolean();
        if (!b) return bad();
        return Value(b->get());
      }
      case Type::String: {
        auto* s = n.as_string();
        if (!s) return bad();
        if (!valid_utf8(s->get())) {
          why = "is not valid UTF-8 text";
          return std::nullopt;
        }
        return Value(s->get());
      }
      case Type::Enum: {
        auto* s = n.as_string();
        if (!s) return bad();
        if (std::find(d.choices.begin(), d.choices.end(), s->get()) == d.choices.end()) {
          why = "\"" + s->get() + "\" is not allowed: " + expects(d) + enum_hint(d, s->get());
          return std::nullopt;
        }
        return Value(s->get());
      }
      case Type::FloatList: {
        auto* a = n.as_array();
        if (!a) return bad();
        std::vector<double> out;
        for (std::size_t k = 0; k < a->size(); ++k) {
          auto v = number(*a->get(k));
          if (!v) {
            why = expects(d) + ", element " + std::to_string(k) + " is " + node_type(*a->get(k));
            return std::nullopt;
          }
          if (!check_range(d, *v, why)) {
            why = "element " + std::to_string(k) + ": " + why;
            return std::nullopt;
          }
          out.push_back(*v);
        }
        if (d.width > 0 && out.size() != static_cast<std::size_t>(d.width)) {
          why = expects(d) + " of length " + std::to_string(d.width) + ", got " + std::to_string(out.size());
          return std::nullopt;
        }
        return Value(std::move(out));
      }
      case Type::VecList: {
        auto* a = n.as_array();
        if (!a) return bad();
        std::vector<std::vector<double>> out;
        for (std::size_t k = 0; k < a->size(); ++k) {
          auto* row = a->get(k)->as_array();
          if (!row || row->size() != static_cast<std::size_t>(d.width)) {
            why = expects(d) + ", element " + std::to_string(k) + " is " + node_type(*a->get(k)) +
                  (row ? " of length " + std::to_string(row->size()) : std::string());
            return std::nullopt;
          }
          std::vector<double> r;
          for (std::size_t q = 0; q < row->size(); ++q) {
            auto v = number(*row->get(q));
            if (!v) {
              why = expects(d) + ", element [" + std::to_string(k) + "][" + std::to_string(q) + "] is " +
                    node_type(*row->get(q));
              return std::nullopt;
            }
            if (!check_finite(*v, why)) {
              why = "element [" + std::to_string(k) + "][" + std::to_string(q) + "] " + why;
              return std::nullopt;
            }
            r.push_back(*v);
          }
          out.push_back(std::move(r));
        }
        return Value(std::move(out));
      }
      case Type::EnumList: {
        auto* a = n.as_array();
        if (!a) return bad();
        std::vector<std::string> out;
        for (std::size_t k = 0; k < a->size(); ++k) {
          auto* s = a->get(k)->as_string();
          if (!s) {
            why = expects(d) + ", element " + std::to_string(k) + " is " + node_type(*a->get(k));
            return std::nullopt;
          }
          if (!d.choices.empty() && std::find(d.choices.begin(), d.choices.end(), s->get()) == d.choices.end()) {
            why = "element \"" + s->get() + "\" is not allowed: " + expects(d) + enum_hint(d, s->get());
            return std::nullopt;
          }
          if (std::find(out.begin(), out.end(), s->get()) != out.end()) {
            why = "element \"" + s->get() + "\" appears twice";
            return std::nullopt;
          }
          out.push_back(s->get());
        }
        return Value(std::move(out));
      }
    }
    return bad();
  }

  static std::vector<std::string_view> keys_of_section(std::string_view sec) {
    std::vector<std::string_view> out;
    for (const auto& d : schema())
      if (d.section() == sec) out.push_back(d.name());
    return out;
  }

  std::string unknown_key_hint(std::string_view sec, std::string_view name) {
    const std::string near = closest(name, keys_of_section(sec));
    if (!near.empty()) return "; did you mean '" + std::string(sec) + "." + near + "'?";
    // A descriptive word for a key ("length" for l_v), possibly misspelt.
    std::vector<std::string_view> words;
    for (const auto& [alias, key] : key_aliases())
      if (alias.substr(0, alias.find('.')) == sec) words.push_back(alias.substr(alias.find('.') + 1));
    const std::string word = closest(name, words);
    if (!word.empty())
      for (const auto& [alias, key] : key_aliases())
        if (alias == std::string(sec) + "." + word) return "; did you mean '" + std::string(key) + "'?";
    // The same (or a close) name in another section?
    std::vector<std::string_view> all;
    for (const auto& d : schema()) all.push_back(d.key);
    const std::string other = closest(std::string(sec) + "." + std::string(name), all);
    if (!other.empty()) return "; did you mean '" + other + "'?";
    for (const auto& d : schema())
      if (edit_distance(d.name(), name) <= 1) return "; did you mean '" + std::string(d.key) + "'?";
    return "; the keys of [" + std::string(sec) + "] are listed by `sidelaunch keys`";
  }

  // "section.key" of a `key = ...` line (1-based) of a TOML text, or "" if the line holds none;
  // the section is that of the last [header] above it. Used to name the key of a syntax error.
  static std::string key_on_line(std::string_view text, int line) {
    std::string section;
    int n = 1;
    std::size_t pos = 0;
    while (pos <= text.size() && n <= line) {
      const std::size_t e = std::min(text.find('\n', pos), text.size());
      std::string_view l = text.substr(pos, e - pos);
      while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
      if (!l.empty() && l.front() == '[') {
        const auto close = l.find(']');
        if (close != std::string_view::npos) {
          std::string_view h = l.substr(1, close - 1);
          while (!h.empty() && (h.front() == '[' || h.front() == ' ')) h.remove_prefix(1);
          while (!h.empty() && h.back() == ' ') h.remove_suffix(1);
          section = std::string(h);
        }
      } else if (n == line) {
        std::size_t k = 0;
        while (k < l.size() && (std::isalnum(static_cast<unsigned char>(l[k])) || l[k] == '_' || l[k] == '-' || l[k] == '.')) ++k;
        std::size_t q = k;
        while (q < l.size() && (l[q] == ' ' || l[q] == '\t')) ++q;
        if (k > 0 && q < l.size() && l[q] == '=')
          return section.empty() ? std::string(l.substr(0, k)) : section + "." + std::string(l.substr(0, k));
      }
      if (e >= text.size()) break;
      pos = e + 1;
      ++n;
    }
    return std::string();
  }

  void read_file(std::string_view text, const std::string& file) {
    toml::table root;
    try {
      root = toml::parse(text, file);
    } catch (const toml::parse_error& e) {
      const int line = static_cast<int>(e.source().begin.line);
      error(file, line, static_cast<int>(e.source().begin.column), key_on_line(text, line),
            "malformed TOML: " + std::string(e.description()));
      return;
    }
    const auto secs = sections();
    for (auto&& [k, node] : root) {
      const std::string sec(k.str());
      const int line = static_cast<int>(k.source().begin.line), col = static_cast<int>(k.source().begin.column);
      auto* tbl = node.as_table();
      if (!tbl) {
        std::string hint;
        for (const auto& d : schema())
          if (d.name() == sec) {
            hint = "; did you mean '" + std::string(d.key) + "' (under [" + std::string(d.section()) + "])?";
            break;
          }
        error(file, line, col, sec, "a key outside any section; every key belongs to a section such as [vessel]" + hint);
        continue;
      }
      if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
        const std::string near = closest(sec, secs);
        error(file, line, col, "[" + sec + "]",
              "unknown section" + (near.empty() ? std::string() : "; did you mean [" + near + "]?"));
        continue;
      }
      for (auto&& [kk, v] : *tbl) {
        const std::string name(kk.str());
        const std::string full = sec + "." + name;
        const int kl = static_cast<int>(kk.source().begin.line), kc = static_cast<int>(kk.source().begin.column);
        const KeyDecl* d = find_decl(full);
        if (!d) {
          error(file, kl, kc, full, "unknown key" + unknown_key_hint(sec, name));
          continue;
        }
        std::string why;
        auto val = convert(*d, v, why);
        if (!val) {
          error(file, kl, kc, full, why);
          continue;
        }
        c.set(full, std::move(*val), Origin{Origin::Kind::File, file, kl, kc});
      }
    }
  }

  void apply_override(const std::string& arg) {
    const std::string where = "--set " + arg;
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      error(where, 0, 0, "", "expected --set section.key=value");
      return;
    }
    auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    const std::string key = trim(arg.substr(0, eq)), text = trim(arg.substr(eq + 1));
    const KeyDecl* d = find_decl(key);
    if (!d) {
      const auto dot = key.find('.');
      if (dot == std::string::npos) {
        std::vector<std::string_view> all;
        for (const auto& dd : schema()) all.push_back(dd.key);
        const std::string near = closest(key, all);
        error(where, 0, 0, key,
              "unknown key (write section.key)" + (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
      } else {
        const std::string sec = key.substr(0, dot), name = key.substr(dot + 1);
        const auto secs = sections();
        if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
          const std::string near = closest(sec, secs);
          error(where, 0, 0, key,
                "unknown section [" + sec + "]" + (near.empty() ? std::string() : "; did you mean [" + near + "]?"));
        } else {
          error(where, 0, 0, key, "unknown key" + unknown_key_hint(sec, name));
        }
      }
      return;
    }
    std::optional<Value> val;
    std::string why;
    toml::table t;
    bool parsed = false;
    try {
      t = toml::parse("v = " + text, where);
      parsed = t.get("v") != nullptr;
    } catch (const toml::parse_error&) {
      parsed = false;
    }
    if (parsed) {
      val = convert(*d, *t.get("v"), why);
    } else if (d->type == Type::String || d->type == Type::Enum) {
      // Bare words are strings: --set numerics.convection=central.
      toml::value<std::string> s(text);
      val = convert(*d, s, why);
    } else {
      why = expects(*d) + ", got '" + text + "'";
    }
    if (!val) {
      error(where, 0, 0, key, why);
      return;
    }
    c.set(key, std::move(*val), Origin{Origin::Kind::Set, where, 0, 0});
  }

  void fill_defaults(const std::string& file) {
    for (const auto& d : schema())
      if (c.values_.find(d.key) == c.values_.end() && !d.derive) c.set(d.key, d.dflt, Origin{Origin::Kind::Default, file, 0, 0});
    for (const auto& d : schema()) {
      if (c.values_.find(d.key) != c.values_.end()) continue;
      Value v = d.derive(c);
      if (const double* x = std::get_if<double>(&v)) {
        std::string why;
        if (!check_range(d, *x, why))
          error(file, 0, 0, std::string(d.key), "derived value (" + std::string(d.derive_text) + ") " + why + "; set it explicitly");
      }
      c.set(d.key, std::move(v), Origin{Origin::Kind::Derived, file, 0, 0});
    }
  }

  // Where to point a diagnostic about `key`: its line in the file, its --set, or the file.
  void at(Diagnostic::Level lv, const std::string& file, const std::string& key, const std::string& msg) {
    const Origin& o = c.origin(key);
    if (o.kind == Origin::Kind::File || o.kind == Origin::Kind::Set)
      add(lv, o.file, o.line, o.column, key, msg);
    else
      add(lv, file, 0, 0, key, msg + (o.kind == Origin::Kind::Derived ? " (derived default)" : " (default)"));
  }
  // A diagnostic about two keys goes to the first (its subject) if the user gave it, else to
  // the second if given, else to the first's default.
  void at2(Diagnostic::Level lv, const std::string& file, const std::string& k1, const std::string& k2,
           const std::string& msg) {
    at(lv, file, !c.given(k1) && c.given(k2) ? k2 : k1, msg);
  }

  void cross_checks(const std::string& file) {
    using L = Diagnostic::Level;
    const auto E = L::Error, W = L::Warning;
    auto F = [&](const char* k) { return c.f(k); };
    auto v = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", x);
      return std::string(b);
    };
    // Keys the chosen model does not read: the user gave them, so say that they do nothing.
    const std::string& model = c.s("run.model");
    const std::uint8_t model_mask = model_bit(model);
    {  // (a scope for the user_gave below: this file's keys and --set, not a built-in preset's)
      // Not for the keys of a built-in preset: it is written for the launch model, and who runs
      // it with --set run.model=fluid cannot remove them.
      auto user_gave = [&](std::string_view k) { return this->user_gave(k, file); };
      for (const auto& d : schema())
        if (user_gave(d.key) && !(d.models & model_mask))
          at(W, file, std::string(d.key), "has no effect with run.model = \"" + model + "\"");
      if (model_mask == kHydrostatic && user_gave("output.fields")) {
        // The launch model has no flow: of the fields it writes the solid's F_b and labels only.
        std::string flow;
        int n = 0;
        for (const auto& f : c.strings("output.fields"))
          if (f != "F_b" && f != "labels") {
            flow += (n++ ? ", \"" : "\"") + f + "\"";
          }
        if (n > 0)
          at(W, file, "output.fields",
             flow + (n > 1 ? " have" : " has") + " no effect with run.model = \"hydrostatic\" (it writes F_b and labels only)");
      }
      // (in a model without the flow the loop above has said it already)
      if ((find_decl("numerics.blend")->models & model_mask) && user_gave("numerics.blend") &&
          c.s("numerics.convection") != "blend")
        at(W, file, "numerics.blend",
           "has no effect with numerics.convection = \"" + c.s("numerics.convection") + "\" (only \"blend\" uses it)");
    }
    if (model == "forced") forced_checks(file);
    const double hull_volume = hull_checks(file);
    if (F("initial.Z0") < F("vessel.KG"))
      at2(E, file, "initial.Z0", "vessel.KG",
          "G starts Z0 = " + v(F("initial.Z0")) + " m above the slope, less than its height above the keel (vessel.KG = " +
              v(F("vessel.KG")) + " m): the keel would be below the slope");
    // The vessel rests on the sleigh, so Z0 = KG + h_s (the launch model takes h_s = Z0 - KG);
    // one of the two follows from the other (derive_hs, derive_z0), both given must agree.
    if (c.given("initial.Z0") && c.given("sleigh.h_s") &&
        std::abs(F("initial.Z0") - (F("vessel.KG") + F("sleigh.h_s"))) > 1e-9)
      at(E, file, "initial.Z0",
         "initial.Z0 = " + fmt_double(F("initial.Z0")) + " m contradicts sleigh.h_s = " + fmt_double(F("sleigh.h_s")) +
             " m: the vessel rests on the sleigh, G at vessel.KG + sleigh.h_s = " +
             fmt_double(F("vessel.KG") + F("sleigh.h_s")) + " m above the slope; give only one of them");
    // Vessel: G inside the hull.
    if (F("vessel.KG") >= F("vessel.h_v"))
      at2(E, file, "vessel.KG", "vessel.h_v",
          "the centre of gravity (vessel.KG = " + v(F("vessel.KG")) + " m) must lie below the deck (vessel.h_v = " +
              v(F("vessel.h_v")) + " m)");
    // (IG and JG are measured from midship and the centreline, except for a mesh placed by its
    // file's own origin, for which hull_checks tests G against the mesh's extent)
    const bool file_origin = c.s("vessel.hull") == "stl" && c.s("vessel.stl_origin") == "file";
    if (!file_origin && std::abs(F("vessel.IG")) >= 0.5 * F("vessel.l_v"))
      at2(E, file, "vessel.IG", "vessel.l_v", "|vessel.IG| must be less than half the vessel length vessel.l_v");
    if (!file_origin && std::abs(F("vessel.JG")) >= 0.5 * F("vessel.b_v"))
      at2(E, file, "vessel.JG", "vessel.b_v", "|vessel.JG| must be less than half the beam vessel.b_v");
    // Vessel in the canal.
    if (F("vessel.b_v") >= F("canal.b_c"))
      at2(E, file, "vessel.b_v", "canal.b_c",
          "the vessel (vessel.b_v = " + v(F("vessel.b_v")) + " m) is wider than the canal (canal.b_c = " +
              v(F("canal.b_c")) + " m)");
    if (!c.is_2d() && F("vessel.l_v") > F("canal.l_c"))
      at2(E, file, "vessel.l_v", "canal.l_c", "the vessel is longer than the canal (canal.l_c)");
    // G starts on the slipway: y = -canal.b_lk..0, from the top of the slope to the quay edge.
    // Past the edge (Y0 > 0) the hull would start over the water or beyond the far wall. Behind
    // the slope top, the launch model carries the sleigh along the slope's line, above the flat
    // quay: allowed while the sleigh (centred under the hull's centreline, Y0 - JG, half width
    // b_s/2 along the slope) still reaches the slope, i.e. G at most (b_s/2) cos(alpha) - JG behind
    // the slope top. (The hull fits the canal then: Y0 + b_v/2 <= b_v/2 < b_c is the check of
    // vessel.b_v against canal.b_c above. A flat quay, h_lk = 0 or b_lk = 0, has no slope top.)
    // A free start (initial.start = "free") puts G at initial.G instead: the upright hull there
    // must lie between the quay edge and the canal's far side, above the canal bottom.
    const bool released = free_start();
    const double y_start = released ? c.list("initial.G")[0] : F("initial.Y0");
    const char* y_key = released ? "initial.G" : "initial.Y0";
    if (released) {
      const double gy = c.list("initial.G")[0], gz = c.list("initial.G")[1], half = 0.5 * F("vessel.b_v");
      if (gy - half < 0.0 || gy + half > F("canal.b_c"))
        at2(E, file, "initial.G", "canal.b_c",
            "the hull released at y = " + v(gy) + " m (initial.G) spans y = " + v(gy - half) + ".." + v(gy + half) +
                " m, outside the canal between the quay edge (y = 0) and its far side (canal.b_c = " + v(F("canal.b_c")) + " m)");
      if (gz - F("vessel.KG") < -F("canal.h_lc"))
        at2(E, file, "initial.G", "canal.h_lc",
            "the hull released at z = " + v(gz) + " m (initial.G) has its keel at z = " + v(gz - F("vessel.KG")) +
                " m, below the canal bottom (-canal.h_lc = " + v(-F("canal.h_lc")) + " m)");
    } else if (F("initial.Y0") > 0.0)
      at(E, file, "initial.Y0",
         "G starts past the quay edge, over the water (initial.Y0 = " + v(F("initial.Y0")) +
             " m; y = 0 is the left quay's edge, the slipway spans y = -canal.b_lk..0)");
    else if (F("canal.b_lk") > 0.0 && F("canal.h_lk") > 0.0) {
      const double y_min = -F("canal.b_lk") - 0.5 * F("sleigh.b_s") * std::cos(F("sleigh.alpha")) + F("vessel.JG");
      if (F("initial.Y0") < y_min - 1e-12)
        at2(E, file, "initial.Y0", "canal.b_lk",
            "G starts behind the top of the slipway (initial.Y0 = " + v(F("initial.Y0")) +
                " m): the sleigh would not reach the slope, which spans y = " + v(-F("canal.b_lk")) +
                "..0 m; the sleigh's half width (sleigh.b_s/2) allows Y0 >= " + v(y_min) + " m");
    }
    const double displaced = F("fluid.rho") * hull_volume;
    if (hull_volume > 0.0 && F("vessel.m") >= displaced)
      at(W, file, "vessel.m",
         "the vessel (" + v(F("vessel.m")) + " kg) is heavier than the water its hull can displace (" + v(displaced) +
             " kg): it will sink");
    if (F("sleigh.b_s") > F("vessel.b_v") + 1e-12)
      at2(W, file, "sleigh.b_s", "vessel.b_v", "the sleigh is wider than the vessel");
    // Canal: taluses fit, water below the quays.
    if (F("canal.h_lwt") > F("canal.h_lc"))
      at2(E, file, "canal.h_lwt", "canal.h_lc", "the left talus is higher than the left quay (canal.h_lc)");
    // The right wall carries the underwater talus at its foot and the edge talus at its top
    // (geometry/canal.hpp): together they must fit its height.
    if (F("canal.h_rwt") + F("canal.h_rkt") > F("canal.h_rc"))
      at2(E, file, F("canal.h_rwt") > F("canal.h_rc") || !c.given("canal.h_rkt") ? "canal.h_rwt" : "canal.h_rkt",
          "canal.h_rc",
          "the right taluses (canal.h_rwt + canal.h_rkt = " + v(F("canal.h_rwt") + F("canal.h_rkt")) +
              " m) are higher than the right quay (canal.h_rc = " + v(F("canal.h_rc")) + " m)");
    if (F("canal.b_lwt") + F("canal.b_rwt") > F("canal.b_c"))
      at2(E, file, "canal.b_lwt", "canal.b_rwt", "the taluses (canal.b_lwt + canal.b_rwt) are wider than the canal (canal.b_c)");
    if (F("canal.h_w") > F("canal.h_lc") && F("canal.h_w") > F("canal.h_rc"))
      at(E, file, "canal.h_w",
         "the water (canal.h_w = " + v(F("canal.h_w")) + " m) is deeper than the canal: it stands above both quays (canal.h_lc = " +
             v(F("canal.h_lc")) + " m, canal.h_rc = " + v(F("canal.h_rc")) + " m)");
    else if (F("canal.h_w") > F("canal.h_lc"))
      at2(W, file, "canal.h_w", "canal.h_lc",
          "the water (canal.h_w = " + v(F("canal.h_w")) + " m) stands above the left quay (canal.h_lc = " +
              v(F("canal.h_lc")) + " m): the quay is submerged");
    else if (F("canal.h_w") > F("canal.h_rc"))
      at2(W, file, "canal.h_w", "canal.h_rc", "the water stands above the right quay (canal.h_rc): the quay is submerged");
    if (c.given("sleigh.alpha") && F("canal.b_lk") > 0.0) {
      const double a = std::atan2(F("canal.h_lk"), F("canal.b_lk"));
      if (std::abs(a - F("sleigh.alpha")) > 1e-3)
        at(W, file, "sleigh.alpha",
           "differs from the left slope's angle atan(canal.h_lk/canal.b_lk) = " + v(a) + " rad");
    }
    // Counts that pass each key's range and then fail: every output and step costs time and space.
    const double t_end = F("run.t_end");
    const double n_fields = t_end / F("output.interval");
    if (n_fields > kMaxFieldOutputs)
      at2(E, file, "output.interval", "run.t_end",
          "would write " + v(n_fields) + " field outputs (run.t_end / output.interval = " + v(t_end) + " s / " +
              v(F("output.interval")) + " s); at most " + v(kMaxFieldOutputs) + ": raise output.interval");
    if (F("output.timeseries_interval") > 0.0 && t_end / F("output.timeseries_interval") > kMaxSamples)
      at2(E, file, "output.timeseries_interval", "run.t_end",
          "would write " + v(t_end / F("output.timeseries_interval")) +
              " time-series samples (run.t_end / output.timeseries_interval); at most " + v(kMaxSamples));
    const bool steps_ok = t_end / F("numerics.dt_max") <= kMaxSteps;
    if (!steps_ok)
      at2(E, file, "numerics.dt_max", "run.t_end",
          "the run would take at least " + v(t_end / F("numerics.dt_max")) +
              " time steps (run.t_end / numerics.dt_max); at most " + v(kMaxSteps));
    // Memory: refuse what cannot fit this machine now, not with bad_alloc minutes into the run.
    const double n_cells = static_cast<double>(c.i("grid.nx")) * static_cast<double>(c.i("grid.ny")) *
                           static_cast<double>(c.i("grid.nz"));
    if (n_cells <= kMaxCells && steps_ok) {
      const MemoryEstimate me = estimate_memory(c);
      const MachineMemory mm = machine_memory();
      // Blame what dominates: the grid (the first grid size given) or the launch's step count.
      std::string key = "grid.nx", what;
      if (me.steps > me.grid + me.solver) {
        key = c.given("numerics.dt_max") ? "numerics.dt_max" : "run.t_end";
        what = "the hydrostatic launch keeps all of its " + v(me.launch_steps) + " or more time steps";
      } else {
        for (const char* k : {"grid.nx", "grid.ny", "grid.nz"})
          if (c.given(k)) {
            key = k;
            break;
          }
        what = "run.model = \"" + model + "\", " + (c.is_2d() ? "2D" : "3D") + " grid of " + v(n_cells) + " cells";
        if (me.solver > me.grid) what += ", most of it the Cholesky factor of numerics.pressure_solver = \"cholmod\"";
      }
      if (mm.physical > 0 && me.total > mm.physical)
        at(E, file, key,
           "the run needs about " + format_bytes(me.total) + " (" + what + "); this machine has " +
               format_bytes(mm.physical));
      else if (mm.available > 0 && me.total > mm.available)
        at(W, file, key,
           "the run needs about " + format_bytes(me.total) + " (" + what + "); only " + format_bytes(mm.available) +
               " of this machine's " + format_bytes(mm.physical) + " are available now");
    }
    // Domain and grid.
    const char* lo[3] = {"grid.x_lo", "grid.y_lo", "grid.z_lo"};
    const char* hi[3] = {"grid.x_hi", "grid.y_hi", "grid.z_hi"};
    const char* num[3] = {"grid.nx", "grid.ny", "grid.nz"};
    const char* stretch[3] = {"grid.stretch_x", "grid.stretch_y", "grid.stretch_z"};
    if (c.is_2d() && c.given("grid.stretch_x") && F("grid.stretch_x") != 1.0)
      at(W, file, "grid.stretch_x", "has no effect in a 2D run (grid.nx = 1): its one cell spans the slab");
    // canal.l_c is the 3D domain's x extent and the bound of the vessel's length; a 2D run is a
    // slice. Only a value set on the command line or by a sweep is flagged: every preset names
    // it, 2D or 3D, and a sweep over it in 2D would run the same case again and again.
    if (c.is_2d() && c.origin("canal.l_c").kind == Origin::Kind::Set)
      at(W, file, "canal.l_c",
         "has no effect in a 2D run (grid.nx = 1): the run is a slice of the canal, its slab grid.x_lo..x_hi");
    bool domain_ok = true;
    for (int d = 0; d < 3; ++d) {
      if (!(F(lo[d]) < F(hi[d]))) {
        at2(E, file, lo[d], hi[d], std::string("the domain is empty: ") + lo[d] + " must be less than " + hi[d]);
        domain_ok = false;
        continue;
      }
      if (!std::isfinite(F(hi[d]) - F(lo[d]))) {  // e.g. -1e308 .. 1e308
        at2(E, file, lo[d], hi[d], std::string("the domain's extent ") + hi[d] + " - " + lo[d] + " overflows");
        domain_ok = false;
        continue;
      }
      // A stretched axis grows its cells by the ratio r from one to the next (solver/grid.cpp):
      // r^(n-1) between the largest and the smallest. Beyond 1e6 the smallest cells dictate a
      // vanishing time step, and soon (2^160) they fall below the resolution of a double.
      const double n = static_cast<double>(c.i(num[d]));
      const double growth = (n - 1.0) * std::abs(std::log(F(stretch[d])));
      if (growth > std::log(kMaxCellGrowth)) {
        at2(E, file, stretch[d], num[d],
            std::string(stretch[d]) + " = " + v(F(stretch[d])) + " over " + num[d] + " = " + v(n) +
                " cells makes the largest cell " + v(std::exp(growth)) + " times the smallest; at most " +
                v(kMaxCellGrowth));
        domain_ok = false;
        continue;
      }
      // Cells must stay resolvable at the coordinates they sit at (the smallest is at least the
      // mean width / growth).
      const double h_min = (F(hi[d]) - F(lo[d])) / n / std::exp(growth);
      if (h_min < 1e-9 * std::max(std::abs(F(lo[d])), std::abs(F(hi[d])))) {
        at2(E, file, lo[d], hi[d],
            std::string("cells of ") + v(h_min) + " m cannot be told apart at coordinates of " +
                v(std::max(std::abs(F(lo[d])), std::abs(F(hi[d])))) + " m: the domain lies too far from the origin");
        domain_ok = false;
      }
    }
    if (!domain_ok) return;
    const double water_top = F("canal.h_w") - F("canal.h_lc");
    if (F("grid.z_lo") > -F("canal.h_lc") + 1e-12)
      at2(E, file, "grid.z_lo", "canal.h_lc", "the domain bottom (grid.z_lo = " + v(F("grid.z_lo")) +
                                                  " m) lies above the canal bottom (-canal.h_lc = " + v(-F("canal.h_lc")) + " m)");
    if (water_top >= F("grid.z_hi"))
      at2(E, file, "canal.h_w", "grid.z_hi",
          "the water (canal.h_w = " + v(F("canal.h_w")) + " m, surface at z = " + v(water_top) +
              " m) is deeper than the domain (grid.z_hi = " + v(F("grid.z_hi")) + " m)");
    if (F("grid.y_hi") < F("canal.b_c") - 1e-12 && F("grid.y_hi") <= y_start + 0.5 * F("vessel.b_v"))
      at(E, file, "grid.y_hi", "the domain ends before the vessel's far side");
    if (F("grid.y_lo") > y_start - 0.5 * F("vessel.b_v") + 1e-12)
      at2(E, file, "grid.y_lo", y_key,
          std::string("the vessel at its start position (") + y_key + " y - vessel.b_v/2 = " + v(y_start - 0.5 * F("vessel.b_v")) +
              " m) sticks out of the domain (grid.y_lo = " + v(F("grid.y_lo")) + " m)");
    const double keel = released ? c.list("initial.G")[1] - F("vessel.KG") : F("canal.h_lk") + F("initial.Z0") - F("vessel.KG");
    if (keel + F("vessel.h_v") > F("grid.z_hi"))
      at(E, file, "grid.z_hi", "the vessel's deck at its start position (z = " + v(keel + F("vessel.h_v")) +
                                   " m) is above the domain top");
    if (!c.is_2d() && F("grid.x_hi") - F("grid.x_lo") < F("vessel.l_v"))
      at2(E, file, "grid.x_lo", "grid.x_hi", "the domain is shorter along x than the vessel (vessel.l_v)");
    else if (!c.is_2d()) {
      // G starts at x = 0, the hull's middle at x = -IG (a 2D run's slab cuts the hull instead).
      const double x0 = -F("vessel.IG") - 0.5 * F("vessel.l_v"), x1 = -F("vessel.IG") + 0.5 * F("vessel.l_v");
      if (F("grid.x_lo") > x0 + 1e-12 || F("grid.x_hi") < x1 - 1e-12)
        at2(E, file, F("grid.x_lo") > x0 + 1e-12 ? "grid.x_lo" : "grid.x_hi", "vessel.l_v",
            "the vessel at its start position (x = " + v(x0) + ".." + v(x1) + " m) sticks out of the domain (grid.x_lo..x_hi = " +
                v(F("grid.x_lo")) + ".." + v(F("grid.x_hi")) + " m)");
    }
    // Resolution: the hull must span at least 2 cells in y and z (mean spacing).
    const double dy = (F("grid.y_hi") - F("grid.y_lo")) / static_cast<double>(c.i("grid.ny"));
    const double dz = (F("grid.z_hi") - F("grid.z_lo")) / static_cast<double>(c.i("grid.nz"));
    if (F("vessel.b_v") < 2.0 * dy)
      at(E, file, "grid.ny", "grid too small: the vessel's beam spans " + v(F("vessel.b_v") / dy) + " cells (need >= 2)");
    if (F("vessel.h_v") < 2.0 * dz)
      at(E, file, "grid.nz", "grid too small: the vessel's height spans " + v(F("vessel.h_v") / dz) + " cells (need >= 2)");
    if (!c.is_2d()) {
      const double dx = (F("grid.x_hi") - F("grid.x_lo")) / static_cast<double>(c.i("grid.nx"));
      if (F("vessel.l_v") < 2.0 * dx)
        at(E, file, "grid.nx", "grid too small: the vessel's length spans " + v(F("vessel.l_v") / dx) + " cells (need >= 2)");
    }
    if (n_cells > kMaxCells) at(E, file, "grid.nx", "the grid has more than 2e9 cells");
    // Points and boxes inside the domain.
    auto inside = [&](double x, double y, double z) {
      return x >= F("grid.x_lo") && x <= F("grid.x_hi") && y >= F("grid.y_lo") && y <= F("grid.y_hi") &&
             z >= F("grid.z_lo") && z <= F("grid.z_hi");
    };
    const auto& pts = c.vecs("probes.points");
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (!inside(pts[k][0], pts[k][1], pts[k][2]))
        at(E, file, "probes.points", "point " + std::to_string(k) + " " + fmt_list(pts[k]) + " lies outside the domain");
    const auto& boxes = c.vecs("water.boxes");
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const auto& b = boxes[k];
      if (!(b[0] < b[1] && b[2] < b[3] && b[4] < b[5]))
        at(E, file, "water.boxes", "box " + std::to_string(k) + " " + fmt_list(b) + " is empty (need x0<x1, y0<y1, z0<z1)");
      else if (!inside(b[0], b[2], b[4]) || !inside(b[1], b[3], b[5]))
        at(E, file, "water.boxes", "box " + std::to_string(k) + " " + fmt_list(b) + " reaches outside the domain");
    }
    // Numerics and output.
    if (F("numerics.dt_initial") > F("numerics.dt_max"))
      at2(E, file, "numerics.dt_initial", "numerics.dt_max", "numerics.dt_initial must not exceed numerics.dt_max");
    if (F("output.interval") > F("run.t_end"))
      at2(W, file, "output.interval", "run.t_end", "the output interval is longer than the run: only the initial state is written");
    if (c.strings("output.fields").empty()) at(W, file, "output.fields", "no fields are written");
    if (find_decl("absorb.x")->models & model_bit(model)) absorb_checks(file);  // the models with a flow
    if (model == "forced") forced_path_checks(file);
  }

  // Given by the user: in the file or by --set, and not a key of the built-in preset being run
  // (written for the launch model: who runs it with --set run.model=fluid cannot remove them).
  bool user_gave(std::string_view k, const std::string& file) const {
    return c.given(k) && !(builtin_preset && c.origin(k).file == file);
  }

  static std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
  }

  // The file a path key names: a relative path is relative to the folder of the case file that
  // gives it (to the working directory for --set); made absolute so that the resolved case reads
  // it from anywhere.
  std::string resolved_path(const std::string& key) const {
    namespace fs = std::filesystem;
    const std::string& written = c.s(key);
    const Origin o = c.origin(key);
    if (written.find('\0') != std::string::npos || !fs::path(written).is_relative()) return written;
    const fs::path base = o.kind == Origin::Kind::File && !builtin_preset ? fs::path(o.file).parent_path() : fs::path();
    std::error_code ec;
    const fs::path abs = fs::absolute(base / written, ec);
    return ec ? written : abs.lexically_normal().string();
  }

  // vessel.hull: the keys of the forms not chosen, the offsets file (its path made absolute, as
  // forced.table's), the form built as the run will build it (config/hull_case.hpp), an offsets
  // table against l_v, b_v, h_v, and a 2D slice of a fine-ended hull. Returns the hull's volume
  // (0 if it cannot be built).
  double hull_checks(const std::string& file) {
    using L = Diagnostic::Level;
    const auto E = L::Error, W = L::Warning;
    const std::string& form = c.s("vessel.hull");
    for (const HullKey& k : kHullFormKeys)
      if (user_gave(k.key, file) && !hull_reads(k, form))
        at(W, file, std::string(k.key),
           "has no effect with vessel.hull = \"" + form + "\" (only " + std::string(k.forms) + " use" +
               (std::string(k.forms).find(',') == std::string::npos ? "s" : "") + " it)");
    const std::string file_key = form == "offsets" ? "vessel.offsets" : form == "stl" ? "vessel.stl" : "";
    if (!file_key.empty()) {
      const std::string& written = c.s(file_key);
      if (written.empty()) {
        at2(E, file, file_key, "vessel.hull",
            "vessel.hull = \"" + form + "\" needs " + file_key +
                (form == "stl" ? ", the path of a closed triangle mesh (STL)" : ", the path of a CSV table of half-breadths"));
        return 0.0;
      }
      c.set(file_key, resolved_path(file_key), c.origin(file_key));
    }
    std::unique_ptr<geo::Hull> hull;
    try {
      hull = hull_from_case(c);
    } catch (const std::exception& e) {
      // the key the form's refusal names (geometry/hull_forms.cpp words them by their symbols)
      std::string key = !file_key.empty() ? file_key : "vessel.hull";
      const std::string what = e.what();
      const std::pair<const char*, const char*> named[] = {
          {"C_B", "vessel.C_B"}, {"C_M", "vessel.C_M"}, {"LCB", "vessel.lcb"}, {"middle body", "vessel.midbody"},
          {"bilge radius", "vessel.bilge_radius"}, {"rake length", "vessel.rake_length"},
          {"rake height", "vessel.rake_height"}, {"design draft", "vessel.T"}};
      // the first named key the user gave, else the first named
      std::string first;
      if (file_key.empty())
        for (const auto& [word, k] : named)
          if (what.find(word) != std::string::npos) {
            if (first.empty()) first = k;
            if (user_gave(k, file)) {
              key = k;
              first.clear();
              break;
            }
          }
      if (!first.empty()) key = first;
      at2(E, file, key, "vessel.hull", what);
      return 0.0;
    }
    if (!file_key.empty()) {
      // the table's or the mesh's extents: length, beam, keel to the top
      const geo::Aabb b = hull->body_bounds();
      const std::pair<const char*, double> dims[] = {
          {"vessel.l_v", b.hi.x() - b.lo.x()}, {"vessel.b_v", b.hi.y() - b.lo.y()}, {"vessel.h_v", b.hi.z() - b.lo.z()}};
      for (const auto& [k, table] : dims)
        if (std::abs(c.f(k) - table) > 5e-3 * table)
          at2(E, file, k, file_key,
              std::string(k) + " = " + num(c.f(k)) + " m, but the " + (form == "stl" ? "mesh" : "offsets table") + " gives " + num(table) +
                  " m (the main dimensions must match the hull; they set the derived defaults)");
    }
    if (form == "stl" && c.s("vessel.stl_origin") == "file") {
      const geo::Aabb b = hull->body_bounds();  // body frame: G at the origin
      if (!(b.lo.x() < 0.0 && b.hi.x() > 0.0 && b.lo.y() < 0.0 && b.hi.y() > 0.0))
        at2(E, file, "vessel.IG", "vessel.stl_origin",
            "G (vessel.IG, JG from the file's origin) lies outside the mesh's length or beam");
    }
    if (c.is_2d() && model_bit(c.s("run.model")) != kHydrostatic && !hull_is_prismatic(form))
      at2(E, file, "vessel.hull", "grid.nx",
          "a 2D grid (grid.nx = 1) holds one slice of the hull, scaled to its length: that is the hull only for a box or "
          "a barge; run vessel.hull = \"" + form + "\" in 3D (grid.nx > 1) or with run.model = \"hydrostatic\"");
    return hull->volume();
  }

  // run.model = "forced": keys of the kinds not chosen, a motion that does not move, the table
  // file (read and checked here, its path made absolute so that the resolved case reads it from
  // anywhere), and whole periods for the added-mass and damping fit of a harmonic motion.
  void forced_checks(const std::string& file) {
    using L = Diagnostic::Level;
    const auto E = L::Error, W = L::Warning;
    const std::string& kind = c.s("forced.kind");
    const std::pair<const char*, const char*> kind_of[] = {
        {"forced.velocity", "constant"}, {"forced.omega", "constant"}, {"forced.amplitude", "harmonic"},
        {"forced.period", "harmonic"},   {"forced.phase", "harmonic"}, {"forced.fit_skip", "harmonic"},
        {"forced.table", "table"},
    };
    for (const auto& [k, used_by] : kind_of)
      if (user_gave(k, file) && kind != used_by)
        at(W, file, k, "has no effect with forced.kind = \"" + kind + "\" (only \"" + used_by + "\" uses it)");
    auto all_zero = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
    };
    const char* dof[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    if (kind == "constant" && all_zero(c.list("forced.velocity")) && all_zero(c.list("forced.omega")))
      at2(W, file, "forced.velocity", "forced.omega", "forced.velocity and forced.omega are zero: the hull does not move");
    if (kind == "harmonic") {
      const auto& a = c.list("forced.amplitude");
      const auto& T = c.list("forced.period");
      if (all_zero(a)) at(W, file, "forced.amplitude", "is zero in every degree of freedom: the hull does not move");
      // The fit (motion/harmonic_fit.hpp) needs a whole period after the skipped ones, and the
      // skipped ones should cover the ramp.
      const double skip = c.f("forced.fit_skip"), ramp = c.f("forced.ramp"), t_end = c.f("run.t_end");
      std::string short_run, in_ramp;
      for (int i = 0; i < 6; ++i) {
        if (a[static_cast<std::size_t>(i)] == 0.0) continue;
        const double Ti = T[static_cast<std::size_t>(i)];
        if (t_end < (skip + 1.0) * Ti * (1.0 - 1e-12))
          short_run += (short_run.empty() ? "" : ", ") + std::string(dof[i]) + " (T = " + num(Ti) + " s)";
        if (skip * Ti < ramp) in_ramp += (in_ramp.empty() ? "" : ", ") + std::string(dof[i]) + " from t = " + num(skip * Ti) + " s";
      }
      if (!short_run.empty())
        at2(W, file, "run.t_end", "forced.period",
            "run.t_end = " + num(t_end) + " s leaves no whole period after the forced.fit_skip = " + num(skip) +
                " skipped periods for " + short_run + ": no added mass and damping are fitted for it");
      if (!in_ramp.empty())
        at2(W, file, "forced.fit_skip", "forced.ramp",
            "the added-mass and damping fit starts inside the ramp (forced.ramp = " + num(ramp) + " s) for " + in_ramp +
                ": the fitted force includes the start");
    }
    if (kind != "table") return;
    const std::string& written = c.s("forced.table");
    if (written.empty()) {
      at2(E, file, "forced.table", "forced.kind",
          "forced.kind = \"table\" needs forced.table, the path of a CSV file with the columns t, x, y, z, roll, pitch, "
          "yaw");
      return;
    }
    const Origin o = c.origin("forced.table");
    const std::string path = resolved_path("forced.table");
    const ForcedTable t = read_forced_table(path);
    for (const TableProblem& p : t.problems) {
      if (p.line == 0)
        at(E, file, "forced.table", "'" + written + "'" + (path != written ? " (" + path + ")" : std::string()) + ": " + p.message);
      else
        add(E, path, p.line, 0, "forced.table", p.message);
    }
    if (!t.ok()) return;
    forced_rows = t.rows;
    c.set("forced.table", path, o);
    const double t_last = t.rows.back()[0];
    if (t_last < c.f("run.t_end"))
      at(W, file, "forced.table",
         "the table ends at t = " + num(t_last) + " s, before run.t_end = " + num(c.f("run.t_end")) +
             " s: the hull then holds the last row's pose (its velocity drops to 0)");
  }

  // The path of a forced motion (after the domain checks): G stays inside the domain, and the
  // hull, moving at most half a cell per time step, does not need more than kMaxSteps steps.
  // Bounds from the motion's parameters: the displacement of G (harmonic ±a, constant v t up to
  // run.t_end, the table's range), its speed and the rotation rate (the ramp's factor up to
  // max(ṙ t + r) = 2.875 and max ṙ = 1.875/ramp included), the rim speed at half the hull's
  // diagonal. G starts at x = 0, y = initial.Y0, z ≈ canal.h_lk + initial.Z0 (upright at the edge),
  // or, with forced.start = "floating", at y = forced.y0 and z = water level − T + KG (T the upright
  // floating draft).
  void forced_path_checks(const std::string& file) {
    const std::string& kind = c.s("forced.kind");
    const double t_end = c.f("run.t_end"), ramp = c.f("forced.ramp");
    // The errors go to the motion's key the user gave.
    const char* key = kind == "constant" ? "forced.velocity" : (kind == "table" ? "forced.table" : "forced.amplitude");
    const char* key2 = kind == "constant" ? "forced.omega" : (kind == "table" ? "forced.table" : "forced.period");
    std::array<double, 3> d_lo{}, d_hi{};
    double speed = 0.0, spin = 0.0;
    if (kind == "harmonic") {
      const auto& a = c.list("forced.amplitude");
      const auto& T = c.list("forced.period");
      double v2 = 0.0;
      for (std::size_t i = 0; i < 6; ++i) {
        const double rate = std::abs(a[i]) * (2.0 * std::numbers::pi / T[i] + (ramp > 0.0 ? 1.875 / ramp : 0.0));
        if (i < 3) {
          d_lo[i] = -std::abs(a[i]);
          d_hi[i] = std::abs(a[i]);
          v2 += rate * rate;
        } else {
          spin += rate;
        }
      }
      speed = std::sqrt(v2);
    } else if (kind == "constant") {
      const auto& vel = c.list("forced.velocity");
      const auto& om = c.list("forced.omega");
      const double factor = ramp > 0.0 ? 2.875 : 1.0;
      for (std::size_t i = 0; i < 3; ++i) {
        d_lo[i] = std::min(0.0, vel[i] * t_end);
        d_hi[i] = std::max(0.0, vel[i] * t_end);
      }
      speed = factor * std::hypot(vel[0], vel[1], vel[2]);
      spin = factor * std::hypot(om[0], om[1], om[2]);
    } else {
      if (forced_rows.empty()) return;  // refused already
      for (std::size_t i = 0; i < 3; ++i) d_lo[i] = d_hi[i] = forced_rows.front()[i + 1];
      for (std::size_t r = 0; r < forced_rows.size(); ++r) {
        for (std::size_t i = 0; i < 3; ++i) {
          d_lo[i] = std::min(d_lo[i], forced_rows[r][i + 1]);
          d_hi[i] = std::max(d_hi[i], forced_rows[r][i + 1]);
        }
        if (r == 0) continue;
        // The spline's slope may exceed the chords' by about half (overshoot between rows).
        const double dt = forced_rows[r][0] - forced_rows[r - 1][0];
        double v2 = 0.0, w = 0.0;
        for (std::size_t i = 1; i <= 6; ++i) {
          const double rate = 1.5 * std::abs(forced_rows[r][i] - forced_rows[r - 1][i]) / dt;
          if (i <= 3) v2 += rate * rate;
          else w += rate;
        }
        speed = std::max(speed, std::sqrt(v2));
        spin = std::max(spin, w);
      }
      if (ramp > 0.0) {
        double d_max = 0.0, a_max = 0.0;
        for (const auto& row : forced_rows) {
          d_max = std::max(d_max, std::hypot(row[1], row[2], row[3]));
          a_max = std::max(a_max, std::abs(row[4]) + std::abs(row[5]) + std::abs(row[6]));
        }
        speed += 1.875 / ramp * d_max;
        spin += 1.875 / ramp * a_max;
      }
    }
    const char* lo[3] = {"grid.x_lo", "grid.y_lo", "grid.z_lo"};
    const char* hi[3] = {"grid.x_hi", "grid.y_hi", "grid.z_hi"};
    const char* axis[3] = {"x", "y", "z"};
    const bool floating = c.s("forced.start") == "floating";
    const double g0[3] = {0.0, floating ? c.f("forced.y0") : c.f("initial.Y0"),
                          floating ? c.f("canal.h_w") - c.f("canal.h_lc") - floating_draft(c) + c.f("vessel.KG")
                                   : c.f("canal.h_lk") + c.f("initial.Z0")};
    for (int d = c.is_2d() ? 1 : 0; d < 3; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const double from = g0[d] + d_lo[k], to = g0[d] + d_hi[k];
      if (from < c.f(lo[d]) || to > c.f(hi[d]))
        at2(Diagnostic::Level::Error, file, key, key2,
            std::string("moves G out of the domain along ") + axis[d] + ": from about " + num(g0[d]) + " m to " + num(from) +
               ".." + num(to) + " m (the domain spans " + lo[d] + ".." + hi[d] + " = " + num(c.f(lo[d])) + ".." +
               num(c.f(hi[d])) + " m)");
    }
    const double l = c.is_2d() ? 0.0 : c.f("vessel.l_v");
    const double rim = 0.5 * std::sqrt(l * l + c.f("vessel.b_v") * c.f("vessel.b_v") + c.f("vessel.h_v") * c.f("vessel.h_v"));
    double h = std::numeric_limits<double>::infinity();
    const char* n[3] = {"grid.nx", "grid.ny", "grid.nz"};
    for (int d = c.is_2d() ? 1 : 0; d < 3; ++d)
      h = std::min(h, (c.f(hi[d]) - c.f(lo[d])) / static_cast<double>(c.i(n[d])));
    const double fastest = speed + spin * rim, steps = fastest * t_end / (0.5 * h);
    if (steps > kMaxSteps)
      at2(Diagnostic::Level::Error, file, key, key2,
          "moves the hull at up to about " + num(fastest) + " m/s: at half a cell (" + num(0.5 * h) +
             " m) per time step, the run would take at least " + num(steps) + " time steps; at most " + num(kMaxSteps));
  }

  // Absorbing zones (fluid and forced models): along x only in 3D, together shorter than the
  // domain along their axis, clear of the hull at its start.
  void absorb_checks(const std::string& file) {
    using L = Diagnostic::Level;
    const auto E = L::Error, W = L::Warning;
    const auto& ax = c.list("absorb.x");
    const auto& ay = c.list("absorb.y");
    const bool zones_x = !c.is_2d() && (ax[0] > 0.0 || ax[1] > 0.0), zones_y = ay[0] > 0.0 || ay[1] > 0.0;
    if (c.is_2d() && (ax[0] > 0.0 || ax[1] > 0.0))
      at(W, file, "absorb.x", "has no effect in a 2D run (grid.nx = 1): the x ends are the faces of its one-cell slab");
    if (c.given("absorb.rate") && !zones_x && !zones_y)
      at(W, file, "absorb.rate", "has no effect: there is no absorbing zone (absorb.x and absorb.y are 0)");
    if (c.s("run.model") == "forced" && c.s("forced.start") == "floating" &&
        (c.f("forced.y0") - 0.5 * c.f("vessel.b_v") < 0.0 || c.f("forced.y0") + 0.5 * c.f("vessel.b_v") > c.f("canal.b_c")))
      at2(Diagnostic::Level::Error, file, "forced.y0", "canal.b_c",
          "the floating hull (beam vessel.b_v = " + num(c.f("vessel.b_v")) + " m) at y = forced.y0 = " + num(c.f("forced.y0")) +
              " m does not fit between the quay edge (y = 0) and the far side of the canal (canal.b_c = " + num(c.f("canal.b_c")) + " m)");
    // The hull's start extent along the axis (upright; a heel widens it a little).
    const bool floating = c.s("run.model") == "forced" && c.s("forced.start") == "floating";
    const double x_mid = floating ? 0.0 : -c.f("vessel.IG"),
                 y_mid = floating ? c.f("forced.y0") : (free_start() ? c.list("initial.G")[0] : c.f("initial.Y0"));
    struct Axis {
      const char* key;
      const char* name;
      const char* lo;
      const char* hi;
      bool zones;
      double hull_lo, hull_hi;
    };
    const Axis axes[2] = {
        {"absorb.x", "x", "grid.x_lo", "grid.x_hi", zones_x, x_mid - 0.5 * c.f("vessel.l_v"), x_mid + 0.5 * c.f("vessel.l_v")},
        {"absorb.y", "y", "grid.y_lo", "grid.y_hi", zones_y, y_mid - 0.5 * c.f("vessel.b_v"), y_mid + 0.5 * c.f("vessel.b_v")},
    };
    for (const Axis& a : axes) {
      if (!a.zones) continue;
      const auto& z = c.list(a.key);
      const double lo = c.f(a.lo), hi = c.f(a.hi), length = hi - lo;
      if (z[0] + z[1] >= length) {
        at(E, file, a.key,
           std::string("the absorbing zones (") + a.key + " = [" + num(z[0]) + ", " + num(z[1]) + "] m) are together " +
               "as long as the domain along " + a.name + " or longer (" + a.hi + " - " + a.lo + " = " + num(length) +
               " m): they must leave some of it undamped");
        continue;
      }
      if (z[0] > 0.0 && lo + z[0] > a.hull_lo)
        at(W, file, a.key,
           std::string("the absorbing zone at the low ") + a.name + " end (" + a.name + " < " + num(lo + z[0]) +
               " m) reaches the vessel at its start position (" + a.name + " = " + num(a.hull_lo) + ".." + num(a.hull_hi) +
               " m): it damps the flow around the hull");
      if (z[1] > 0.0 && hi - z[1] < a.hull_hi)
        at(W, file, a.key,
           std::string("the absorbing zone at the high ") + a.name + " end (" + a.name + " > " + num(hi - z[1]) +
               " m) reaches the vessel at its start position (" + a.name + " = " + num(a.hull_lo) + ".." + num(a.hull_hi) +
               " m): it damps the flow around the hull");
    }
  }
};

namespace {
LoadResult parse(std::string_view text, const std::string& file, const std::string& name,
                 const std::vector<std::string>& overrides, bool builtin_preset) {
  CaseLoader L;
  L.builtin_preset = builtin_preset;
  L.init(name, file, overrides);
  L.read_file(text, file);
  for (const auto& o : overrides) L.apply_override(o);
  LoadResult r;
  const bool malformed = !L.diags.empty() && L.diags.front().message.rfind("malformed TOML", 0) == 0;
  if (!malformed) {
    L.fill_defaults(file);
    L.cross_checks(file);
  }
  r.diagnostics = std::move(L.diags);
  if (r.errors() == 0) r.value = std::move(L.c);
  // Errors first, then warnings; within each, the case file's in line order, then the --set ones.
  auto group = [&](const Diagnostic& d) { return d.file == file ? 0 : (d.file.rfind("--set ", 0) == 0 ? 1 : 2); };
  std::stable_sort(r.diagnostics.begin(), r.diagnostics.end(), [&](const Diagnostic& a, const Diagnostic& b) {
    if (a.level != b.level) return a.level == Diagnostic::Level::Error;
    if (group(a) != group(b)) return group(a) < group(b);
    if (group(a) != 0) return false;
    const int la = a.line > 0 ? a.line : 1 << 30, lb = b.line > 0 ? b.line : 1 << 30;
    return la != lb ? la < lb : a.column < b.column;
  });
  return r;
}
}  // namespace

LoadResult parse_case(std::string_view text, const std::string& file, const std::string& name,
                      const std::vector<std::string>& overrides) {
  return parse(text, file, name, overrides, false);
}

LoadResult load_case(const std::string& case_arg, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(case_arg, ec)) {
    std::ifstream in(case_arg, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in && !in.eof()) {
      LoadResult r;
      r.diagnostics.push_back({Diagnostic::Level::Error, case_arg, 0, 0, "", "cannot read the file"});
      return r;
    }
    return parse_case(ss.str(), case_arg, fs::path(case_arg).stem().string(), overrides);
  }
  if (const Preset* p = find_preset(case_arg))
    return parse(p->text, "preset " + std::string(p->name), std::string(p->name), overrides, true);
  LoadResult r;
  std::string msg;
  if (fs::exists(case_arg, ec)) {
    msg = "is not a regular file";
  } else {
    std::vector<std::string_view> names;
    for (const auto& p : presets()) names.push_back(p.name);
    const std::string near = closest(case_arg, names);
    msg = "no such file, and no built-in preset of that name";
    if (!near.empty() && case_arg.find('/') == std::string::npos && case_arg.find('.') == std::string::npos)
      msg += "; did you mean the preset '" + near + "'?";
    msg += " (`sidelaunch presets` lists the presets)";
  }
  r.diagnostics.push_back({Diagnostic::Level::Error, case_arg, 0, 0, "", msg});
  return r;
}

}  // namespace sl::config
