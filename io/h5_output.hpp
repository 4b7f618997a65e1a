// One output file set per run (DESIGN.md "Input and output"): HDF5 with /grid, /fields/<step>
// (cell-centred p, u, v, w, F_b, labels, ...; face velocities averaged to cell centres),
// /metadata, /case, /timeseries, /events and /status; an XDMF sidecar for ParaView; the time
// series as CSV. Every dataset carries the string attributes `unit` and `description`.
//
// The files are written under their final names from the start and are usable at any moment:
// a run that is killed, fails or is still running leaves an HDF5 file that opens, whose /status
// says how far the run got and why it ended, and (once there is a snapshot) an XDMF sidecar
// that lists only snapshots complete in the HDF5 file.
#pragma once
#include "solver/comm.hpp"
#include "solver/field.hpp"
#include "solver/grid.hpp"

#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sl::io {

namespace detail {
struct Xfer;  // how this process takes part in the file's data writes (h5_output.cpp)
}

// One set of fields at one output time.
struct Snapshot {
  long step = 0;
  double t = 0.0;
  std::vector<std::pair<std::string, const Field*>> fields;       // any Where: faces are averaged
  std::vector<std::pair<std::string, const LabelField*>> labels;  // cell-centred labels (uint8)
};

// A time-series column: its name (the dataset /timeseries/<name> and the CSV header), the unit
// of its values ("s", "m", "N", "1" for dimensionless numbers and codes) and one line saying what
// it is (sign convention, frame, codes).
struct Column {
  std::string name, unit, description;
};

// One event of a run (a phase change, a contact, the end): time [s], a short kind ("phase",
// "quay_contact", ...), a value whose meaning and unit the description states, and the text.
struct EventRow {
  double t = 0.0;
  std::string kind;
  double value = 0.0;
  std::string description;
};

// Writes <dir>/<stem>.h5, <stem>.xmf and <stem>.csv.
//
// A run replaces the previous results of the same stem: the constructor first deletes
// <stem>.h5, .xmf, .csv, .events.csv, .summary.csv and the temporary names
// <stem>.{h5,xmf,csv,summary.csv}.tmp and <stem>.{h5,xmf,csv,events.csv}.part from <dir> (no
// other file), so results in a folder are
// never a mix of two runs.
//
// The HDF5 file appears under its final name only once its first consistent state (/grid,
// /fields, /metadata, /timeseries, /status) is on disk, and is flushed after every change that
// matters (snapshot, metadata, case, events, status, and the buffered time-series samples at
// every snapshot and at least every 2 s of wall time). New objects are built unlinked, flushed,
// then linked and flushed again, and objects already on disk are only rewritten in place, so
// between flushes the file on disk is the last flushed state plus unreferenced bytes. A kill
// during a flush itself is not covered (HDF5 without SWMR offers no ordering): the file still
// opens, but the objects that flush was changing in place may be inconsistent: time-series
// columns of unequal length, or, rarely, /fields when that flush split its symbol-table node
// (once every 64 snapshots), referencing space the interrupted flush had not yet declared part
// of the file. The time-series group and its columns never gain space in place (one chunk each,
// rebuilt unlinked when it is full or an attribute is added), nor does /status, so they always
// read. The XDMF is rewritten after the
// HDF5 flush, so it may lag the HDF5 file by one snapshot but never lists one the file lacks.
// Nothing is fsync'ed: this is about killed processes, not power loss.
//
// The default file format is kept (no SWMR, no latest-format superblock: a killed file needs no
// h5clear). The writer does not lock the file (HDF5's advisory lock would only stop readers:
// each run creates a new file), so the file can be read while the run goes on.
//
// /status (a group; its attributes) records
//   state        "running" | "completed" | "stopped" (ended early by an event, e.g. a quay
//                contact) | "failed" (numerical failure or error) | "interrupted" (signal)
//   t_reached    simulated time reached [s] (float64): the latest snapshot time or last value of
//                a time-series column named "t", updated at every snapshot and sample write,
//                or the value given to set_status
//   t_end        simulated time requested [s] (float64; NaN until set_t_end)
//   wall_time_s  wall time since the output was opened [s] (float64)
//   reason       one line: why the run ended (empty unless set_status gave one)
// A file whose state is still "running" after its process is gone belongs to a run that was
// killed (SIGKILL: the out-of-memory killer, a batch system's time limit) at or after t_reached.
//
// Across MPI ranks (the second constructor, an MPI build with parallel HDF5) the one file is
// written collectively: every rank makes every call with the same arguments, in the same order
// (the file's metadata operations are collective), and a snapshot's fields are each rank's slab
// of x planes, written as its hyperslab of the whole grid's datasets. Rank 0 alone writes the CSV
// and the XDMF, removes the previous results and renames the files; the small datasets' data and
// the wall time in /status are rank 0's. The file holds the same datasets and values as a serial
// run's, except that /events/kind and /events/description are fixed-length strings (HDF5's
// parallel I/O cannot write variable-length ones). Continuing a previous output (adopt_*) is not
// yet supported across ranks. A rank that throws while the others go on leaves them waiting in
// the next collective call: across ranks an error must end every rank (MPI_Abort).
class RunOutput {
 public:
  RunOutput(const std::string& dir, const std::string& stem, const Grid& g);
  // The file of the whole grid `whole`, shared by the ranks of comm: comm.grid() is this rank's
  // slab (Axis::slab of whole's x planes from comm.x_offset()), the grid of the snapshot fields
  // it is given. On one rank the same as the serial constructor. Collective.
  RunOutput(const std::string& dir, const std::string& stem, const Grid& whole, const Comm& comm);
  // Without close() (an exception unwinding): a state still "running" becomes "failed" with
  // reason "aborted"; pending samples are written, the file is flushed and closed. The files
  // keep their final names: they are this run's results, marked failed.
  ~RunOutput();
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;

  // String attributes of /metadata (version, date, threads, grid, ...); a key given again
  // replaces its value.
  void write_metadata(const std::vector<std::pair<std::string, std::string>>& kv);
  // The resolved case file text, as the string dataset /case (once).
  void write_case(const std::string& toml_text);
  // Columns of the time series (once, before the first sample): datasets /timeseries/<name>
  // and the CSV header. The names-only form records unit "unknown".
  void set_timeseries_columns(const std::vector<Column>& columns);
  void set_timeseries_columns(const std::vector<std::string>& names);
  // One sample (one value per column). Buffered in memory; written to the HDF5 file and the CSV
  // at every snapshot, at least every 2 s of wall time, and when 65536 samples are pending (one
  // CSV write per batch: a kill during a large one can leave a partial last line).
  void append_sample(const std::vector<double>& row);
  // Unit and description of the snapshot field `name` in datasets written afterwards. Without
  // it, a built-in table describes p, u, v, w, F_s, F_b, labels, geometry_labels and
  // surface_labels; other names get unit "unknown".
  void describe_field(const std::string& name, const std::string& unit, const std::string& description);
  // Cell-centred datasets /fields/<step, 6 digits>/<name>, chunked and deflate-compressed,
  // with attributes time and step on the group; then flushed, /status updated and the XDMF
  // sidecar rewritten (atomically: <stem>.xmf.tmp renamed over <stem>.xmf).
  void write_snapshot(const Snapshot& s);
  // A restart's continuation of a previous output: the first `count` snapshots of the previous
  // file `old_h5` (its /fields/<step> groups, copied as they are) become this file's, as if
  // written by write_snapshot. Call before any write_snapshot. Throws if they cannot be read.
  void adopt_snapshots(const std::string& old_h5, std::size_t count);
  // A restart's continuation of the time series: the first `count` samples of the previous file
  // `old_h5` (/timeseries/<name> of this output's columns) become this file's, as if given to
  // append_sample. Call after set_timeseries_columns, before any append_sample. Throws if a
  // column is missing or holds fewer samples.
  void adopt_samples(const std::string& old_h5, std::size_t count);
  // The samples appended and not yet written to the HDF5 file and the CSV (the last of
  // samples()): a checkpoint keeps them itself, the file holds the ones before.
  const std::vector<std::vector<double>>& pending_samples() const { return pending_; }
  // The string attribute `name` = `text` on the object (group or dataset) at `object_path`, e.g.
  // the codes of a phase column or a sign convention; replaces an attribute of that name. Groups
  // that are rebuilt keep theirs only if written afterwards: /timeseries (set_timeseries_columns)
  // and /events (write_events); on /metadata it is a write_metadata key. Throws
  // std::invalid_argument if there is no such object.
  void write_attribute(const std::string& object_path, const std::string& name, const std::string& text);
  // /events/t, kind, value, description (one entry per row); each call replaces the group.
  void write_events(const std::vector<EventRow>& events);
  // The requested end time t_end [s] in /status.
  void set_t_end(double t_end);
  // Rewrites /status (state as listed above, t_reached [s], one-line reason) after writing the
  // pending samples, and flushes. t_reached < 0 (or NaN) keeps the last recorded time (the last
  // snapshot or sample). Throws std::invalid_argument for an unknown state.
  void set_status(const std::string& state, double t_reached, const std::string& reason);
  // Finalises: writes pending samples; a state still "running" becomes "completed"; flushes,
  // writes the XDMF one last time (if there is a snapshot) and closes the files.
  void close();

  const std::string& h5_path() const { return h5_; }
  const std::string& xmf_path() const { return xmf_; }
  const std::string& csv_path() const { return csv_; }
  const Grid& grid() const { return *g_; }
  std::size_t samples() const { return samples_; }
  std::size_t snapshots() const { return snaps_.size(); }
  const std::string& state() const { return state_; }

 private:
  struct SnapInfo {
    long step;
    double t;
    std::vector<std::string> names;     // float64 datasets
    std::vector<std::string> u8_names;  // uint8 datasets
    bool adopted = false;               // copied by adopt_snapshots (names in alphabetical order)
  };
  void write_pending_samples();
  // Flushes the unlinked object obj, links it as /name over the old one, flushes again.
  void publish(const char* name, std::int64_t obj);
  // /timeseries built anew, unlinked: the first rows_on_disk rows and the old attributes copied,
  // the rows `add` appended, in chunks of sample_capacity(all rows); edit(group), if given, before
  // it is published.
  void rebuild_timeseries(std::size_t rows_on_disk, const std::vector<std::vector<double>>& add,
                          const std::function<void(std::int64_t)>& edit);
  void write_status_attributes();
  void flush_file();
  void write_xdmf() const;
  void require_open(const char* what) const;
  void open(const std::string& dir, const std::string& stem);
  detail::Xfer xfer() const;
  // fn() on rank 0 (files other than the HDF5 one); its exception thrown on every rank.
  template <class Fn>
  void on_root(Fn&& fn, const char* what) const;

  const Grid* g_;      // the whole grid (the datasets' extent, /grid, the XDMF)
  const Grid* local_;  // the cells this process holds (g_ unless the file is shared by ranks)
  const Comm* comm_ = nullptr;
  bool parallel_ = false;  // the file is open on every rank of comm_ (MPI-IO)
  bool root_ = true;       // rank 0 (or serial)
  std::int64_t dxpl_ = -1;  // collective transfer property list (parallel)
  std::string h5_, xmf_, csv_;
  std::int64_t file_ = -1;  // hid_t
  int csv_fd_ = -1;
  bool closed_ = false;
  std::vector<Column> columns_;
  int t_column_ = -1;                    // the column named "t", if any: its last value is t_reached
  std::vector<std::vector<double>> pending_;  // samples not yet in the HDF5 file and the CSV
  std::size_t samples_ = 0;
  std::vector<SnapInfo> snaps_;
  std::map<std::string, std::pair<std::string, std::string>> field_docs_;  // name -> (unit, description)
  std::vector<std::pair<std::string, std::string>> metadata_;
  std::string state_ = "running", reason_;
  double t_reached_ = 0.0, t_end_;
  std::chrono::steady_clock::time_point opened_, last_sample_write_;
};

// Cell-centred copy of a field's interior, x fastest (size nx*ny*nz): face fields are averaged
// from the two faces of each cell.
std::vector<double> cell_centred(const Field& f);
// The same for planes k0 <= k < k1 only, into out (size nx*ny*(k1 - k0)); also for label fields
// (cell-centred: copied as they are). Instantiated for Field and LabelField.
template <class T>
void cell_centred_planes(const BasicField<T>& f, int k0, int k1, T* out);

// The XDMF 3 text for a temporal collection of 3DRectMesh grids over `h5_name`'s datasets.
std::string xdmf_text(const Grid& g, const std::string& h5_name,
                      const std::vector<std::pair<long, double>>& steps_times,
                      const std::vector<std::vector<std::string>>& f64_names,
                      const std::vector<std::vector<std::string>>& u8_names);

// Group name of a step, e.g. 42 -> "000042".
std::string step_name(long step);

}  // namespace sl::io
