// The hydrostatic model: the launch of chapter 2 (phases 1-3, transitions, events;
// motion/launch.hpp) with the water's wrench from the exactly clipped submerged hull below the
// still-water level (Archimedes) plus a linear damping of the wetted hull: the quick first
// estimate of a launch, without the flow solver. Its time series is the launch's samples (one
// per Cash–Karp step); its fields are the solid's F_b and labels (canal and hull at its pose;
// those of output.fields); it records the events (HDF5 /events and CSV) and the verdict: ok only
// when t_end is reached with no risk event.
#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/model_outputs.hpp"
#include "app/output_docs.hpp"
#include "app/run_models.hpp"
#include "motion/launch_report.hpp"
#include "solver/apertures_builder.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <ostream>

namespace sl {

namespace {

class HydrostaticModel final : public RunModel {
 public:
  HydrostaticModel(const config::Case& c, const RunOptions& opt, io::RunOutput& out)
      : g_(make_grid(c)), comm_(g_), canal_(make_canal(c, g_)), hull_(make_hull(c)),
        hydro_(*hull_, make_hydrostatic_params(c, canal_)), launch_(make_launch_params(c), *hull_, hydro_, &canal_),
        apertures_(g_, comm_, canal_.convex_pieces()),  // canal cached, hull re-clipped at each output
        t_end_(c.f("run.t_end")),
        events_csv_(opt.out_dir + "/" + (opt.stem.empty() ? c.name() : opt.stem) + ".events.csv") {
    out.set_timeseries_columns(launch_columns());
    out.write_attribute("/timeseries", "phase_codes", kPhaseCodes);
    out.write_attribute("/timeseries", "heel_convention", kHeelConvention);
    // The solid's geometry at the output times: the fields of output.fields this model has.
    const auto& names = c.strings("output.fields");
    want_Fb_ = std::find(names.begin(), names.end(), "F_b") != names.end();
    want_labels_ = std::find(names.begin(), names.end(), "labels") != names.end();
    out.describe_field("F_b", "1", "open volume fraction of the cell: canal and hull at the pose of this time, exactly clipped");
    out.describe_field("labels", "1", std::string("geometry label of the cell: ") + kGeometryLabelCodes);
  }

  double time() const override { return launch_.time(); }
  bool finished() const override { return launch_.finished(); }
  // Slices of at most 0.02 s of simulated time, so that a signal is seen promptly.
  double max_slice() const override { return 0.02; }
  OutputClock output_clock() const override { return OutputClock::accumulated; }

  std::string advance(double t_target, const std::function<bool()>& interrupt_requested) override {
    launch_.run(t_target, interrupt_requested);  // adaptive Cash–Karp steps (or a terminal event)
    return launch_.failure();
  }
  std::string non_finite() const override {
    const RigidState& s = launch_.state();
    if (!s.x.allFinite() || !s.v.allFinite() || !s.omega.allFinite() || !s.q.coeffs().allFinite())
      return "the body state is not finite (NaN/Inf)";
    return "";
  }

  void take_samples(std::vector<std::vector<double>>& rows) override {
    // the samples from number taken_ on; once handed over the launch releases them (its memory
    // and checkpoints do not grow with the steps)
    const auto& S = launch_.samples();
    for (std::size_t i = taken_ - launch_.first_sample(); i < S.size(); ++i)
      rows.push_back(launch_row(S[i], launch_.params().edge));
    taken_ = launch_.sample_count();
    launch_.release_samples();
  }
  // The launch's samples are its start and one per accepted step.
  long steps() const override { return static_cast<long>(launch_.sample_count()) - 1; }
  double last_dt() const override { return launch_.samples().back().dt; }

  bool snapshot(io::Snapshot& snap) override {
    if (!want_Fb_ && !want_labels_) return false;
    hull_pieces_.clear();
    hull_->pieces_at(launch_.state().x, launch_.state().q, hull_pieces_);
    const Apertures& ap = apertures_.update(hull_pieces_);
    snap = io::Snapshot{snapshots_++, launch_.time(), {}, {}};
    if (want_Fb_) snap.fields.push_back({"F_b", &ap.Fb});
    if (want_labels_) snap.labels.push_back({"labels", &ap.label});
    return true;
  }

  void write_records(io::RunOutput& out) override { write_launch_events(out, launch_, events_csv_); }

  // The launch is the whole state (the water forces are a function of the pose).
  bool can_checkpoint() const override { return true; }
  void save_state(Archive& a) const override {
    launch_.save(a, "launch.");
    a.ints["hydrostatic.counters"] = {static_cast<std::int64_t>(taken_), snapshots_};
  }
  void load_state(const Archive& a) override {
    launch_.load(a, "launch.");
    const std::vector<std::int64_t>& n = a.get_ints("hydrostatic.counters");
    if (n.size() != 2) throw std::runtime_error("checkpoint: hydrostatic counters of the wrong size");
    taken_ = static_cast<std::size_t>(n[0]);
    snapshots_ = static_cast<long>(n[1]);
  }

  RunEnding conclude(io::RunOutput& out) override {
    summary_ = motion::summarise(launch_, t_end_);
    return launch_ending(*summary_, out);
  }
  void print_summary(std::ostream& os) const override { os << motion::format_summary(*summary_, launch_.events()); }
  void summary(std::vector<SummaryRow>& rows) const override {
    launch_summary_rows(summary_ ? *summary_ : motion::summarise(launch_, t_end_), rows);
  }

 private:
  const Grid g_;
  const Comm comm_;
  const geo::Canal canal_;
  const std::unique_ptr<geo::Hull> hull_;
  const motion::HydrostaticWrench hydro_;
  motion::Launch launch_;
  ApertureBuilder apertures_;
  std::vector<geo::ConvexPiece> hull_pieces_;
  const double t_end_;
  const std::string events_csv_;
  bool want_Fb_ = false, want_labels_ = false;
  std::size_t taken_ = 0;  // launch samples handed to take_samples
  long snapshots_ = 0;
  std::optional<motion::LaunchSummary> summary_;
};

}  // namespace

std::unique_ptr<RunModel> make_hydrostatic_model(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  return std::make_unique<HydrostaticModel>(c, opt, out);
}

}  // namespace sl
