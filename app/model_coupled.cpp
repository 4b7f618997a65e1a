// The coupled model (run.model = "coupled"): the launch of chapter 2 (phases 1–3, transitions,
// events; motion/launch.hpp) with the hydrodynamic wrench (2.46)–(2.47) of the free-surface flow
// of chapter 3 in the case's canal, the hull moving through the grid as cut cells. Each step is
// app/coupled_step.hpp's; this model chooses δt — the CFL rule (3.20) on the volume fluxes with
// halving and doubling, the diffusive limit, at most half a cell of hull motion, the launch's
// event resolution, equal steps up to the output times — and writes the output: the launch's
// time-series columns with the coupling's iteration count, then the flow's health; the flow's
// fields; events and verdict as the hydrostatic model's (HDF5 /events, CSV).
#include "app/case_setup.hpp"
#include "app/coupled_step.hpp"
#include "app/model_outputs.hpp"
#include "app/exit_codes.hpp"
#include "app/output_docs.hpp"
#include "app/run_models.hpp"
#include "motion/launch_report.hpp"
#include "solver/apertures.hpp"
#include "solver/flow/cfl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

namespace sl {

namespace {

constexpr double kMaxCoupledStep = 5e-3;  // s, largest coupled time step (CoupledModel::CoupledModel)

std::vector<io::Column> coupled_columns(std::size_t probes) {
  std::vector<io::Column> c = launch_columns();
  for (io::Column& col : c) {
    if (col.name == "rk_evaluations") {
      col.name = "coupling_iterations";
      col.description = "fluid wrench evaluations of the velocity coupling in this step (numerics.coupling)";
    } else if (col.name == "dt") {
      col.description = "time step that led here (CFL rule (3.20), half a cell of hull motion, output times)";
    } else if (col.name.rfind("hydro_", 0) == 0) {
      col.description += col.name == "hydro_Fx" ? " (coupled model: the flow's pressure wrench (2.46)-(2.47); in 2D "
                                                  "scaled from the grid's slice to the hull length)"
                                                : "";
    }
  }
  const std::vector<io::Column> flow = {
      {"pressure_solves", "1", "pressure solves of the step: one per coupling iteration, the final full-tolerance projection, "
                          "and the added-mass estimate's unit-acceleration solves when it is refreshed (3 in 2D, 6 in 3D)"},
      {"pressure_iterations", "1", "iterations of the pressure solver, summed over the step's solves"},
      {"pressure_residual", "1", "relative residual of the last pressure solve"},
      {"added_mass_refreshed", "1", "1 when the fluid's added-mass estimate was recomputed in this step"},
      {"wetted_area", "m^2", "hull surface in the water (in 2D scaled to the hull length)"},
      {"water_volume", "m^3", "volume of water in the domain, sum of F_s V_c"},
      {"volume_error_rel", "1", "(water_volume - initial volume) / initial volume"},
      {"max_velocity", "m/s", "largest |u| on a wet face"},
      {"max_divergence", "1/s", "largest discrete divergence of a cell with the hull's swept volume"},
      {"min_F_s", "1", "smallest fluid fraction F_s (>= 0 up to round-off)"},
      {"max_F_s_excess", "1", "largest F_s - F_b (<= 0 up to round-off)"},
      {"pressure_pockets", "1", "components of the pressure cells without a free surface (water trapped by the hull)"},
  };
  c.insert(c.end(), flow.begin(), flow.end());
  for (std::size_t i = 0; i < probes; ++i)
    c.push_back({"p_probe" + std::to_string(i), "Pa", "pressure at probes.points[" + std::to_string(i) + "]"});
  return c;
}

class CoupledModel final : public RunModel {
 public:
  CoupledModel(const config::Case& c, const RunOptions& opt, io::RunOutput& out);
  CoupledModel(const CoupledModel&) = delete;
  CoupledModel& operator=(const CoupledModel&) = delete;

  double time() const override { return flow_->time(); }
  bool finished() const override { return launch_->finished(); }
  std::string advance(double t_target, const std::function<bool()>& interrupt_requested) override;
  std::string non_finite() const override { return finite_ ? "" : finite_what_; }
  void take_samples(std::vector<std::vector<double>>& rows) override {
    if (has_row_) rows.push_back(std::move(row_));
    has_row_ = false;
  }
  long steps() const override { return steps_; }
  double last_dt() const override { return dt_step_; }
  bool snapshot(io::Snapshot& snap) override;
  void write_records(io::RunOutput& out) override;
  RunEnding conclude(io::RunOutput& out) override;
  void print_summary(std::ostream& os) const override;
  void summary(std::vector<SummaryRow>& rows) const override;
  // The launch, the flow, the coupled step's added-mass estimate and the time-step control.
  bool can_checkpoint() const override { return true; }
  void save_state(Archive& a) const override;
  void load_state(const Archive& a) override;

 private:
  void make_row(const FreeSurfaceStats& st, double umax, int solves, bool refreshed);

  const config::Case& c_;
  const Grid g_;
  const Comm comm_;
  const geo::Canal canal_;
  const std::unique_ptr<geo::Hull> hull_;
  Wrench last_fluid_;  // the flow's wrench of the last step: the launch's wrench between steps
  std::unique_ptr<motion::Launch> launch_;
  std::unique_ptr<FreeSurfaceFlow> flow_;
  const double t_end_;
  const std::string events_csv_;
  double scale_ = 1.0;  // wrench scale of a 2D slice to the whole hull
  std::vector<std::string> fields_;
  double V0_ = 0.0;
  double cfl_ = 0.0, dt_floor_ = 0.0, dt_diff_ = 0.0, dt_ = 0.0, dt_cfl_ = 1e300;
  TimeStepControl control_;
  std::unique_ptr<CoupledStep> step_;
  // wall time per flow phase, coupling iterations and pressure solves, summed over the run
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phase_seconds_{};
  long coupling_sum_ = 0, solves_sum_ = 0;
  long steps_ = 0;
  double dt_step_ = 0.0;
  bool finite_ = true;
  std::string finite_what_;
  std::vector<double> row_;
  bool has_row_ = false;
  long snapshots_ = 0;
  std::optional<motion::LaunchSummary> summary_;
};

CoupledModel::CoupledModel(const config::Case& c, const RunOptions& opt, io::RunOutput& out)
    : c_(c), g_(make_grid(c)), comm_(g_), canal_(make_canal(c, g_)), hull_(make_hull(c)), t_end_(c.f("run.t_end")),
      events_csv_(opt.out_dir + "/" + (opt.stem.empty() ? c.name() : opt.stem) + ".events.csv") {
  motion::LaunchParams lp = make_launch_params(c);
  lp.position_update = motion::PositionUpdate::new_velocity;  // the hull sweeps with V^{n+1} (launch.hpp)
  lp.planar = g_.is_2d();  // a slab of the section: plane motion (launch.hpp)
  const RigidState start = start_state(lp);
  // Before the first step the hull's water wrench is that of still water (Archimedes, no
  // damping): the first predictor of a hull released in the water starts from it.
  motion::HydrostaticParams hp = make_hydrostatic_params(c, canal_);
  hp.damping.setZero();
  last_fluid_ = motion::HydrostaticWrench(*hull_, hp)(start);
  launch_ = std::make_unique<motion::Launch>(lp, *hull_, [this](const RigidState&) { return last_fluid_; }, &canal_);

  flow_ = std::make_unique<FreeSurfaceFlow>(g_, comm_, canal_.convex_pieces(),
                                            MovingBody{hull_->body_pieces(), hull_->body_piece_vertices()}, start,
                                            make_flow_boundary(c, g_), make_fluid(c), make_free_surface_options(c));
  fill_case_water(c, g_, canal_, *flow_);
  flow_->initialise();
  const auto& probes = c.vecs("probes.points");
  for (std::size_t i = 0; i < probes.size(); ++i)
    flow_->add_probe({"probe" + std::to_string(i), Vec3(probes[i][0], probes[i][1], probes[i][2])});

  // In 2D the grid holds a slice of the hull; its wrench is scaled to the whole hull length.
  const geo::Aabb hb = hull_->body_bounds();
  const double slice = g_.x().hi() - g_.x().lo();
  scale_ = g_.is_2d() ? std::max(1.0, (hb.hi.x() - hb.lo.x()) / slice) : 1.0;
  step_ = std::make_unique<CoupledStep>(*flow_, *launch_, scale_, c.b("numerics.pressure_filter"));

  out.set_timeseries_columns(coupled_columns(probes.size()));
  out.write_attribute("/timeseries", "phase_codes", kPhaseCodes);
  out.write_attribute("/timeseries", "heel_convention", kHeelConvention);
  describe_flow_fields(out);
  fields_ = c.strings("output.fields");

  V0_ = water_volume(g_, comm_, flow_->vof());
  cfl_ = c.f("numerics.cfl");
  control_.cfl_max = cfl_;
  control_.cfl_small = 0.4 * cfl_;
  // At most 5 ms: at δt ≈ 10 ms the coupled step's roll response turns unstable, a period-2
  // oscillation of ω_x that grows from one-step moment kicks (the 2a box's 2D heave decay: ω_x's
  // odd-even part 0.17 rad/s at numerics.dt_max = 10 ms, 0.02 at 5 ms, 0.012 at 3 ms). Not yet
  // understood (issue 12's note); 5 ms is above the CFL steps of the 2D launches (<= 4.55 ms).
  control_.dt_max = std::min(c.f("numerics.dt_max"), kMaxCoupledStep);
  dt_floor_ = 1e-9 * std::max(control_.dt_max, 1e-12);
  dt_diff_ = diffusive_dt_limit(g_, c.f("fluid.nu"));
  dt_ = std::min({c.f("numerics.dt_initial"), control_.dt_max, dt_diff_});
  dt_cfl_ = 1e300;  // at rest
}

std::string CoupledModel::advance(double t_target, const std::function<bool()>& /*interrupt_requested*/) {
  FreeSurfaceFlow& flow = *flow_;
  motion::Launch& launch = *launch_;
  finite_ = true;
  // δt: the CFL rule (3.20) with halving and doubling, the diffusive limit, numerics.dt_max (at
  // most 5 ms), and at most half a cell of hull motion. Not the hydrostatic model's 2 ms event
  // resolution: heel extrema are interpolated within a step, and on 2a (2D 160x60) that cap
  // changed the path by less than the entry's own sensitivity to δt (validation/coupled/time_step.md).
  dt_ = step_->hull_dt(std::min({dt_, 0.999 * dt_cfl_, dt_diff_}));
  if (dt_ < dt_floor_) return "the time step collapsed (δt = " + std::to_string(dt_) + " s): the flow is diverging";
  // Equal steps up to the output time (as the flow models: no short step before a long one).
  const double remain = t_target - flow.time();
  const double n_steps = std::max(1.0, std::ceil(remain / dt_ - 1e-9));
  const double dt = n_steps == 1.0 ? remain : remain / n_steps;
  dt_step_ = dt;
  const CoupledStepReport rep = step_->advance(dt);
  last_fluid_ = launch.samples().back().hydro;
  if (n_steps == 1.0) flow.set_time(t_target);
  ++steps_;

  const FreeSurfaceStats& st = flow.stats();
  for (std::size_t ph = 0; ph < phase_seconds_.size(); ++ph) phase_seconds_[ph] += st.phase_seconds[ph];
  coupling_sum_ += launch.coupling_report().iterations;
  solves_sum_ += rep.pressure_solves;
  const double umax = flow.max_wet_velocity();
  const RigidState& b = launch.state();
  const bool body_ok = b.x.allFinite() && b.v.allFinite() && b.omega.allFinite() && b.q.coeffs().allFinite();
  const bool flow_ok = std::isfinite(umax) && std::isfinite(st.pressure.residual) && std::isfinite(st.volume);
  if (!body_ok || !flow_ok) {
    finite_ = false;
    finite_what_ = !body_ok ? "the body state is not finite (NaN/Inf)" : "NaN or Inf in the velocity or the pressure";
    return "";
  }
  make_row(st, umax, rep.pressure_solves, rep.refreshed);
  if (!launch.failure().empty()) return launch.failure();
  if (!st.pressure.converged) {
    std::ostringstream m;
    m << "the pressure solver (" << c_.s("numerics.pressure_solver") << ") did not converge: residual "
      << st.pressure.residual << " after " << st.pressure.iterations << " iterations";
    return m.str();
  }
  const motion::CouplingReport& cr = launch.coupling_report();
  if (!cr.converged) {
    std::ostringstream m;
    m << "the velocity coupling (numerics.coupling = \"" << c_.s("numerics.coupling") << "\") did not converge in "
      << cr.iterations << " iterations (numerics.coupling_max_iter), last change "
      << (cr.changes.empty() ? 0.0 : cr.changes.back()) << " m/s";
    return m.str();
  }
  const double cfl_unit = cfl_number_flux(g_, comm_, flow.apertures(), flow.state(), flow.vof().Fs, 1e-3, 1.0);
  dt_cfl_ = cfl_unit > 0.0 ? cfl_ / cfl_unit : 1e300;
  if (cfl_unit * dt > 2.0) return "CFL number " + std::to_string(cfl_unit * dt) + " > 2: the velocity is blowing up";
  dt_ = control_.next(dt_, cfl_unit * dt_, dt_diff_);
  return "";
}

void CoupledModel::make_row(const FreeSurfaceStats& st, double umax, int solves, bool refreshed) {
  row_ = launch_row(launch_->samples().back(), launch_->params().edge);
  launch_->release_samples();  // the row is all the run keeps of them (the summary: extremes())
  row_[0] = flow_->time();
  for (double x : {static_cast<double>(solves), static_cast<double>(st.pressure.iterations), st.pressure.residual,
                   refreshed ? 1.0 : 0.0, st.wrench.wetted_area * scale_, st.volume,
                   V0_ > 0 ? (st.volume - V0_) / V0_ : 0.0, umax, st.max_divergence, st.min_Fs, st.max_excess,
                   static_cast<double>(st.pockets)})
    row_.push_back(x);
  for (std::size_t i = 0; i < flow_->probes().size(); ++i) row_.push_back(flow_->probe_stats(i).last);
  has_row_ = true;
}

bool CoupledModel::snapshot(io::Snapshot& snap) {
  flow_snapshot(*flow_, fields_, snapshots_++, snap);
  return true;
}

void CoupledModel::write_records(io::RunOutput& out) { write_launch_events(out, *launch_, events_csv_); }

RunEnding CoupledModel::conclude(io::RunOutput& out) {
  summary_ = motion::summarise(*launch_, t_end_);
  return launch_ending(*summary_, out);
}

void CoupledModel::save_state(Archive& a) const {
  launch_->save(a, "launch.");
  flow_->save(a, "flow.");
  step_->save(a, "coupled_step.");
  std::vector<double> sc = {dt_, dt_cfl_, dt_step_};
  for (int i = 0; i < 3; ++i) sc.push_back(last_fluid_.force[i]);
  for (int i = 0; i < 3; ++i) sc.push_back(last_fluid_.torque[i]);
  a.num["model.scalars"] = sc;
  a.num["model.phase_seconds"] = std::vector<double>(phase_seconds_.begin(), phase_seconds_.end());
  a.ints["model.counters"] = {steps_, control_.small_steps, coupling_sum_, solves_sum_, snapshots_};
}

void CoupledModel::load_state(const Archive& a) {
  launch_->load(a, "launch.");
  flow_->load(a, "flow.");
  step_->load(a, "coupled_step.");
  const std::vector<double>& sc = a.get_num("model.scalars");
  const std::vector<std::int64_t>& co = a.get_ints("model.counters");
  const std::vector<double>& ps = a.get_num("model.phase_seconds");
  if (sc.size() != 9 || co.size() != 5 || ps.size() != phase_seconds_.size())
    throw std::runtime_error("checkpoint: coupled model state of the wrong size");
  dt_ = sc[0], dt_cfl_ = sc[1], dt_step_ = sc[2];
  for (int i = 0; i < 3; ++i) last_fluid_.force[i] = sc[3 + static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) last_fluid_.torque[i] = sc[6 + static_cast<std::size_t>(i)];
  std::copy(ps.begin(), ps.end(), phase_seconds_.begin());
  steps_ = static_cast<long>(co[0]);
  control_.small_steps = static_cast<int>(co[1]);
  coupling_sum_ = static_cast<long>(co[2]);
  solves_sum_ = static_cast<long>(co[3]);
  snapshots_ = static_cast<long>(co[4]);
}

void CoupledModel::summary(std::vector<SummaryRow>& rows) const {
  const double n = static_cast<double>(std::max(1L, steps_));
  rows.push_back({"coupling_iterations_per_step", summary_number(static_cast<double>(coupling_sum_) / n), "1",
                  "mean fluid-body coupling iterations per step"});
  rows.push_back({"pressure_solves_per_step", summary_number(static_cast<double>(solves_sum_) / n), "1",
                  "mean pressure solves per step"});
  rows.push_back({"water_volume_change", summary_number(V0_ > 0 ? (water_volume(g_, comm_, flow_->vof()) - V0_) / V0_ : 0.0),
                  "1", "relative change of the water volume over the run"});
  probe_summary_rows(*flow_, rows);
  launch_summary_rows(summary_ ? *summary_ : motion::summarise(*launch_, t_end_), rows);
}

void CoupledModel::print_summary(std::ostream& os) const {
  os << "sidelaunch: coupled run of " << g_.describe() << " to t = " << flow_->time() << " s in " << steps_
     << " steps, water volume change " << (V0_ > 0 ? (water_volume(g_, comm_, flow_->vof()) - V0_) / V0_ : 0.0)
     << " (relative)\n";
  if (steps_ > 0) {
    double total = 0.0;
    for (double x : phase_seconds_) total += x;
    os << "sidelaunch: per step " << 1e3 * total / static_cast<double>(steps_) << " ms in the flow, "
       << static_cast<double>(coupling_sum_) / static_cast<double>(steps_) << " coupling iterations, "
       << static_cast<double>(solves_sum_) / static_cast<double>(steps_) << " pressure solves; flow phases:";
    for (std::size_t ph = 0; ph < phase_seconds_.size(); ++ph)
      if (phase_seconds_[ph] > 0.0)
        os << " " << free_surface_phase_name(static_cast<FreeSurfacePhase>(ph)) << " "
           << static_cast<int>(std::lround(100.0 * phase_seconds_[ph] / total)) << "%";
    os << "\n";
  }
  if (summary_) os << motion::format_summary(*summary_, launch_->events());
}

}  // namespace

std::unique_ptr<RunModel> make_coupled_model(const config::Case& c, const RunOptions& opt, io::RunOutput& out) {
  return std::make_unique<CoupledModel>(c, opt, out);
}

}  // namespace sl
