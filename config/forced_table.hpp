// The table of a forced motion (forced.table, run.model = "forced"): a CSV file with a header line
// and the columns t, x, y, z, roll, pitch, yaw (s, m, rad), the displacements of the hull from its
// start pose. Read and checked here, once for `check` (config/case.cpp) and once for the run
// (app/case_setup.cpp make_forced_spec), so that both accept the same files.
#pragma once
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace sl::config {

inline constexpr std::array<std::string_view, 7> kForcedTableColumns = {"t", "x", "y", "z", "roll", "pitch", "yaw"};

// One problem of a table file: its line (1-based; 0: the file as a whole) and what is wrong.
struct TableProblem {
  int line = 0;
  std::string message;
};

struct ForcedTable {
  std::vector<std::array<double, 7>> rows;  // t, x, y, z, roll, pitch, yaw
  std::vector<TableProblem> problems;       // empty if the table is valid (then rows holds it)
  bool ok() const { return problems.empty(); }
};

// Read the CSV file at `path`. Format: blank lines and lines starting with '#' are skipped; the
// first other line is the header, naming the seven columns in the order above (case-insensitive,
// each name optionally followed by a unit, "t [s]"); every following line holds seven numbers
// separated by commas. Checked: a readable regular file of at most 256 MiB, at least 2 rows, 7
// columns per row, every value a finite number, the first t = 0 and t strictly increasing. At most
// kMaxTableProblems problems are listed (the last one says that more follow).
ForcedTable read_forced_table(const std::string& path);
inline constexpr int kMaxTableProblems = 10;

}  // namespace sl::config
