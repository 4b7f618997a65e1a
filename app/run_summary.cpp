// The run's summary file (app/run_summary.hpp).
#include "app/run_summary.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sl {

std::string summary_number(double v) {
  if (!std::isfinite(v) || std::abs(v) > 1e299) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void launch_summary_rows(const motion::LaunchSummary& s, std::vector<SummaryRow>& rows) {
  auto t = [](double x) { return x < 0.0 ? std::string() : summary_number(x); };
  rows.push_back({"verdict", s.ok() ? "ok" : "failed", "", "launch ok: t_end reached with no risk event"});
  rows.push_back({"risk_events", std::to_string(s.risks.size()), "1", "risk events (quay, bottom, far side, capsize, heel limit)"});
  rows.push_back({"t_slide_to_tilt", t(s.t_slide_to_tilt), "s", "CoG past the quay edge (phase 1 -> 2)"});
  rows.push_back({"t_contact_lost", t(s.t_contact_lost), "s", "contact with the quay edge lost for good (the last phase 2 -> 3)"});
  rows.push_back({"max_heel", summary_number(s.max_heel), "rad", "largest heel toward the water (thesis sign)"});
  rows.push_back({"t_max_heel", summary_number(s.t_max_heel), "s", "time of max_heel"});
  rows.push_back({"min_heel", summary_number(s.min_heel), "rad", "largest heel toward the quay (most negative)"});
  rows.push_back({"t_min_heel", summary_number(s.t_min_heel), "s", "time of min_heel"});
  rows.push_back({"max_y_G", summary_number(s.max_y_G), "m", "largest drift of G from the quay edge"});
  rows.push_back({"min_keel_clearance", summary_number(s.min_keel_clearance), "m",
                  "phase 3: least height of the hull's lowest point above the canal's bed (vertices over the water)"});
  rows.push_back({"t_min_keel_clearance", t(s.t_min_keel_clearance), "s", "time of min_keel_clearance"});
  rows.push_back({"min_chine_clearance", summary_number(s.min_chine_clearance), "m",
                  "phase 3: least distance of the quay-side chine to the canal's profile (< 0: inside the quay)"});
  rows.push_back({"t_min_chine_clearance", t(s.t_min_chine_clearance), "s", "time of min_chine_clearance"});
  rows.push_back({"min_left_chine_y", summary_number(s.min_left_chine_y), "m",
                  "phase 3: least y of the quay-side chine from the quay edge (thesis frame)"});
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << "quantity,value,unit,description\n";
    for (const auto& r : rows)
      f << csv_field(r.name) << ',' << csv_field(r.value) << ',' << csv_field(r.unit) << ',' << csv_field(r.description) << '\n';
    f.flush();
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

std::string RunSummary::text(const std::string& name) const {
  const auto it = rows.find(name);
  return it == rows.end() ? std::string() : it->second.value;
}

std::optional<double> RunSummary::number(const std::string& name) const {
  const std::string v = text(name);
  if (v.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (errno != 0 || end != v.c_str() + v.size()) return std::nullopt;
  return x;
}

RunSummary read_summary_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the run summary");
  RunSummary s;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    const std::vector<std::string> v = split_csv_line(line);
    if (n == 1) {
      if (v.size() != 4 || v[0] != "quantity" || v[1] != "value")
        throw std::runtime_error(path + ":1: not a run summary (its header is not quantity,value,unit,description)");
      continue;
    }
    if (line.empty()) continue;
    if (v.size() != 4)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 4 fields, found " + std::to_string(v.size()));
    s.rows[v[0]] = {v[0], v[1], v[2], v[3]};
  }
  if (n == 0) throw std::runtime_error(path + ": empty run summary");
  return s;
}

}  // namespace sl
