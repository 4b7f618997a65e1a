// Reading and checking the CSV table of a forced motion (config/forced_table.hpp): numbers are
// parsed with std::from_chars (independent of the locale), every problem is reported with its line.
#include "config/forced_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace sl::config {

namespace {

constexpr std::uintmax_t kMaxTableBytes = std::uintmax_t{256} << 20;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    out.push_back(trim(line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos)));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string o(s);
  for (char& ch : o) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// A shortened, printable copy of a cell for a message.
std::string shown(std::string_view s) {
  std::string o;
  for (char ch : s.substr(0, 40)) o += (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ? '?' : ch;
  return s.size() > 40 ? o + "..." : o;
}

std::string column_list() {
  std::string s;
  for (std::size_t k = 0; k < kForcedTableColumns.size(); ++k)
    s += (k ? ", " : "") + std::string(kForcedTableColumns[k]);
  return s;
}

}  // namespace

ForcedTable read_forced_table(const std::string& path) {
  namespace fs = std::filesystem;
  ForcedTable out;
  int listed = 0;
  bool truncated = false;
  auto problem = [&](int line, std::string msg) {
    if (listed < kMaxTableProblems) {
      out.problems.push_back({line, std::move(msg)});
    } else if (!truncated) {
      out.problems.back().message += " (more problems follow; fix these first)";
      truncated = true;
    }
    ++listed;
  };
  std::error_code ec;
  if (path.empty() || path.find('\0') != std::string::npos) {
    problem(0, "no file named");
    return out;
  }
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    problem(0, "cannot read the table: no such file");
    return out;
  }
  if (!fs::is_regular_file(st)) {
    problem(0, "cannot read the table: not a regular file");
    return out;
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxTableBytes) {
    problem(0, "the table is larger than 256 MiB");
    return out;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problem(0, "cannot read the table: the file cannot be opened");
    return out;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    problem(0, "cannot read the table: reading the file failed");
    return out;
  }
  const std::string text = ss.str();

  bool have_header = false;
  int line_no = 0, last_line = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t e = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(std::string_view(text).substr(pos, e - pos));
    pos = e + 1;
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    last_line = line_no;
    const std::vector<std::string_view> cells = split(line);
    if (!have_header) {
      have_header = true;
      bool names_ok = cells.size() == kForcedTableColumns.size();
      for (std::size_t k = 0; names_ok && k < cells.size(); ++k) {
        const std::string_view name = cells[k].substr(0, cells[k].find_first_of(" \t[("));
        names_ok = lower(name) == kForcedTableColumns[k];
      }
      if (!names_ok)
        problem(line_no,
                "the header must name the columns " + column_list() + " (in this order), got '" + shown(line) + "'");
      continue;
    }
    if (cells.size() != kForcedTableColumns.size()) {
      problem(line_no, std::to_string(cells.size()) + (cells.size() == 1 ? " column" : " columns") + ", expected 7 (" +
                           column_list() + ")");
      continue;
    }
    std::array<double, 7> row{};
    bool row_ok = true;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::string_view c = cells[k];
      double v = 0.0;
      const char* first = c.data();
      if (!c.empty() && c.front() == '+') ++first;  // from_chars takes no '+'
      const auto [ptr, err] = std::from_chars(first, c.data() + c.size(), v);
      const std::string where = "column " + std::to_string(k + 1) + " (" + std::string(kForcedTableColumns[k]) + ")";
      if (c.empty() || err != std::errc() || ptr != c.data() + c.size()) {
        problem(line_no, where + ": '" + shown(c) + "' is not a number");
        row_ok = false;
        break;
      }
      if (!std::isfinite(v)) {
        problem(line_no, where + ": must be finite, got " + shown(c));
        row_ok = false;
        break;
      }
      row[k] = v;
    }
    if (!row_ok) continue;
    if (out.rows.empty() && row[0] != 0.0)
      problem(line_no, "the first row's t must be 0 (the start of the run), got " + num(row[0]) + " s");
    else if (!out.rows.empty() && !(row[0] > out.rows.back()[0]))
      problem(line_no, "t = " + num(row[0]) + " s does not increase (the row before has t = " +
                           num(out.rows.back()[0]) + " s): t must increase strictly");
    out.rows.push_back(row);
  }
  if (!have_header)
    problem(0, "the table is empty: expected a header line (" + column_list() + ") and at least 2 rows");
  else if (out.rows.size() < 2 && out.problems.empty())
    problem(last_line, "the table has " + std::to_string(out.rows.size()) + (out.rows.size() == 1 ? " row" : " rows") +
                           "; at least 2 are needed");
  if (!out.ok()) out.rows.clear();
  return out;
}

}  // namespace sl::config
