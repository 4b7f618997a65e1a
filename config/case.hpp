// A resolved sidelaunch case: a TOML case file (toml++) checked against the schema
// (config/schema.hpp), with --set overrides, derived defaults and cross-key checks; every
// problem is collected as a Diagnostic naming the key, the file and the line.
#pragma once
#include "config/schema.hpp"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sl::config {

struct Diagnostic {
  enum class Level : std::uint8_t { Error, Warning };
  Level level = Level::Error;
  std::string file;  // file name, "<preset NAME>", or "--set ARG"
  int line = 0;      // 1-based; 0 if unknown (a default)
  int column = 0;
  std::string key;   // "section.key" if the problem concerns a key
  std::string message;
  // "FILE:LINE:COL: error: KEY: MESSAGE"
  std::string format() const;
};

// Where a key's value came from.
struct Origin {
  enum class Kind : std::uint8_t { Default, Derived, File, Set };
  Kind kind = Kind::Default;
  std::string file;
  int line = 0, column = 0;
};

class Case {
 public:
  // Typed getters; throw std::logic_error if `key` is undeclared or of another type (a
  // programming error: a validated Case holds every declared key).
  double f(std::string_view key) const;
  std::int64_t i(std::string_view key) const;
  bool b(std::string_view key) const;
  const std::string& s(std::string_view key) const;  // String and Enum
  const std::vector<double>& list(std::string_view key) const;
  const std::vector<std::vector<double>>& vecs(std::string_view key) const;
  const std::vector<std::string>& strings(std::string_view key) const;
  const Value& value(std::string_view key) const;
  const Origin& origin(std::string_view key) const;
  bool given(std::string_view key) const;  // set in the file or by --set

  // Short name (preset name or file stem) and where it came from (path or "preset NAME").
  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::vector<std::string>& overrides() const { return overrides_; }
  bool is_2d() const { return i("grid.nx") == 1; }

  // Every key, defaults filled, in schema order, with unit/help comments: parses back into
  // the same Case.
  std::string canonical_toml() const;

  // Used by the loader and by derived defaults.
  void set(std::string_view key, Value v, Origin o);

 private:
  friend struct CaseLoader;
  std::map<std::string, Value, std::less<>> values_;
  std::map<std::string, Origin, std::less<>> origins_;
  std::string name_, source_;
  std::vector<std::string> overrides_;
};

struct LoadResult {
  std::optional<Case> value;  // set when there is no error
  std::vector<Diagnostic> diagnostics;  // errors and warnings, in file order then cross-checks
  bool ok() const { return value.has_value(); }
  int errors() const;
  std::string report() const;  // every diagnostic, one per line
};

// Parse TOML `text` from `file` (a path or "<preset 2a>"), apply `overrides` ("section.key=value"),
// fill defaults, validate.
LoadResult parse_case(std::string_view text, const std::string& file, const std::string& name,
                      const std::vector<std::string>& overrides = {});
// CASE is a file path or a preset name.
LoadResult load_case(const std::string& case_arg, const std::vector<std::string>& overrides = {});

// Format a value as TOML (floats round-trip exactly and always read back as floats).
std::string to_toml(const Value& v);

}  // namespace sl::config
