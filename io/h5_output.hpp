// One output file set per run (DESIGN.md "Input and output"): HDF5 with /grid, /fields/<step>
// (cell-centred p, u, v, w, F_b, labels, ...; face velocities averaged to cell centres),
// /metadata, /case and /timeseries; an XDMF sidecar for ParaView; the time series as CSV.
#pragma once
#include "solver/field.hpp"
#include "solver/grid.hpp"

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sl::io {

// One set of fields at one output time.
struct Snapshot {
  long step = 0;
  double t = 0.0;
  std::vector<std::pair<std::string, const Field*>> fields;       // any Where: faces are averaged
  std::vector<std::pair<std::string, const LabelField*>> labels;  // cell-centred labels (uint8)
};

// Writes <dir>/<stem>.h5, <stem>.xmf and <stem>.csv. Everything goes to "<name>.part" files
// that close() renames onto the final names, so an aborted run never leaves a truncated file
// under a final name and an earlier run's files stay intact until the new ones are complete.
// The HDF5 file is flushed after every snapshot, so even the .part holds every complete output.
class RunOutput {
 public:
  RunOutput(const std::string& dir, const std::string& stem, const Grid& g);
  ~RunOutput();  // without close(): abort (handles closed, .part files left, final names untouched)
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;

  // String attributes of /metadata (version, date, threads, grid, ... ; call at most once per key).
  void write_metadata(const std::vector<std::pair<std::string, std::string>>& kv);
  // The resolved case file text, as the string dataset /case.
  void write_case(const std::string& toml_text);
  // Columns of the time series (once, before the first sample).
  void set_timeseries_columns(const std::vector<std::string>& names);
  void append_sample(const std::vector<double>& row);
  // Cell-centred datasets /fields/<step, 6 digits>/<name>, chunked and deflate-compressed,
  // with attributes time and step.
  void write_snapshot(const Snapshot& s);
  // Flush, write the XDMF sidecar, rename the .part files onto the final names.
  void close();

  const std::string& h5_path() const { return h5_; }
  const std::string& xmf_path() const { return xmf_; }
  const std::string& csv_path() const { return csv_; }
  std::size_t samples() const { return samples_; }

 private:
  struct SnapInfo {
    long step;
    double t;
    std::vector<std::string> names;     // float64 datasets
    std::vector<std::string> u8_names;  // uint8 datasets
  };
  void flush_timeseries();
  void write_xdmf(const std::string& path) const;

  const Grid* g_;
  std::string h5_, xmf_, csv_;
  std::int64_t file_ = -1;  // hid_t
  bool closed_ = false;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> pending_;  // samples not yet in the HDF5 file
  std::size_t samples_ = 0;
  std::ofstream csv_out_;
  std::vector<SnapInfo> snaps_;
};

// Cell-centred copy of a field's interior, x fastest (size nx*ny*nz): face fields are averaged
// from the two faces of each cell.
std::vector<double> cell_centred(const Field& f);

// The XDMF 3 text for a temporal collection of 3DRectMesh grids over `h5_name`'s datasets.
std::string xdmf_text(const Grid& g, const std::string& h5_name,
                      const std::vector<std::pair<long, double>>& steps_times,
                      const std::vector<std::vector<std::string>>& f64_names,
                      const std::vector<std::vector<std::string>>& u8_names);

// Group name of a step, e.g. 42 -> "000042".
std::string step_name(long step);

}  // namespace sl::io
