// The flow models: the free-surface flow of chapter 3 in the case's canal (quays, taluses, slopes
// as cut cells), with the hull either held at its start pose (run.model = "fluid") or moved by a
// prescribed motion (run.model = "forced", [forced]): water from canal.h_w and water.boxes, the
// time step by the CFL rule (3.20), the diffusive limit and, for a moving hull, at most half a
// cell of hull motion per step; fields at the output times; a time series of the solver's health
// (δt, pressure iterations and residual, water volume, velocity, divergence), the probes'
// pressures and, for a moving hull, its pose and the pressure wrench (2.46)–(2.47), raw and
// median-filtered, in the internal and the thesis frame. A harmonic forced run ends with the
// added-mass and damping coefficients fitted over whole periods after the transient. NaN, a
// collapsing δt, a CFL number beyond 2 and an unconverged pressure solve are numerical failures.
#include "app/case_setup.hpp"
#include "app/exit_codes.hpp"
#include "app/model_outputs.hpp"
#include "app/output_docs.hpp"
#include "app/run_models.hpp"
#include "motion/harmonic_fit.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/thesis_frame.hpp"
#include "solver/apertures.hpp"
#include "solver/flow/cfl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

namespace sl {

namespace {

// G at y0 (x = 0), upright, at the draft where ρ g ∇ = m g in the canal's still water: bisection
// on the exactly clipped submerged volume (monotone in z_G).
RigidState floating_start(const config::Case& c, const geo::Hull& hull, double z_water) {
  const double target = c.f("vessel.m") / c.f("fluid.rho");
  const geo::Aabb b = hull.body_bounds();
  RigidState s;
  s.x = Vec3(0.0, c.f("forced.y0"), 0.0);
  double lo = z_water - b.hi.z(), hi = z_water - b.lo.z();  // deck at the level .. keel at the level
  for (int it = 0; it < 200 && hi - lo > 1e-14 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    s.x.z() = mid;
    if (hull.cut_at(s.x, s.q, z_water, true).volume > target) lo = mid; else hi = mid;
  }
  s.x.z() = 0.5 * (lo + hi);
  return s;
}

const char* kDofNames[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

class FlowModel final : public RunModel {
 public:
  FlowModel(const config::Case& c, io::RunOutput& out);
  FlowModel(const FlowModel&) = delete;
  FlowModel& operator=(const FlowModel&) = delete;

  double time() const override { return flow_->time(); }
  std::string advance(double t_target, const std::function<bool()>& interrupt_requested) override;
  std::string non_finite() const override {
    return finite_ ? "" : "NaN or Inf in the velocity, the pressure or the hull wrench";
  }
  void take_samples(std::vector<std::vector<double>>& rows) override {
    if (has_row_) rows.push_back(std::move(row_));
    has_row_ = false;
  }
  long steps() const override { return steps_; }
  double last_dt() const override { return dt_step_; }
  bool snapshot(io::Snapshot& snap) override;
  RunEnding conclude(io::RunOutput& out) override;
  void print_summary(std::ostream& os) const override;
  // The flow's state and the time-step control's (the forced motion is a function of t).
  bool can_checkpoint() const override { return true; }
  void save_state(Archive& a) const override {
    flow_->save(a, "flow.");
    a.num["model.scalars"] = {dt_, dt_cfl_, dt_step_};
    a.ints["model.counters"] = {steps_, control_.small_steps, finite_ ? 1 : 0};
    a.num["model.fit_t"] = fit_t_;
    for (std::size_t d = 0; d < 6; ++d) a.num["model.fit_" + std::to_string(d)] = fit_f_[d];
  }
  void load_state(const Archive& a) override {
    flow_->load(a, "flow.");
    const std::vector<double>& sc = a.get_num("model.scalars");
    const std::vector<std::int64_t>& co = a.get_ints("model.counters");
    if (sc.size() != 3 || co.size() != 3) throw std::runtime_error("checkpoint: flow model state of the wrong size");
    dt_ = sc[0], dt_cfl_ = sc[1], dt_step_ = sc[2];
    steps_ = static_cast<long>(co[0]);
    control_.small_steps = static_cast<int>(co[1]);
    finite_ = co[2] != 0;
    fit_t_ = a.get_num("model.fit_t");
    for (std::size_t d = 0; d < 6; ++d) fit_f_[d] = a.get_num("model.fit_" + std::to_string(d));
  }
  void summary(std::vector<SummaryRow>& rows) const override {
    rows.push_back({"water_volume_change",
                    summary_number(V0_ > 0 ? (water_volume(g_, comm_, flow_->vof()) - V0_) / V0_ : 0.0), "1",
                    "relative change of the water volume over the run"});
    probe_summary_rows(*flow_, rows);
  }

 private:
  // The time-series row of the step just made.
  void make_row(const FreeSurfaceStats& st, double umax, const Wrench& raw, const Wrench& filt);

  const config::Case& c_;
  const bool forced_;
  const Grid g_;
  const Comm comm_;
  const geo::Canal canal_;
  const std::unique_ptr<geo::Hull> hull_;
  RigidState start_;
  std::optional<motion::ForcedMotion> motion_;
  std::unique_ptr<FreeSurfaceFlow> flow_;
  std::size_t n_probes_ = 0;
  double scale_ = 1.0;  // wrench scale of a 2D slice to the whole hull
  std::vector<std::string> fields_;  // output.fields
  double V0_ = 0.0;     // water volume at the start (m³)
  // The time-step control: the CFL rule (3.20), the diffusive limit, the floor below which δt
  // has collapsed; dt_ is the controller's δt, dt_cfl_ the CFL bound of the current velocity.
  double cfl_ = 0.0, dt_floor_ = 0.0, dt_diff_ = 0.0, dt_ = 0.0, dt_cfl_ = 0.0;
  TimeStepControl control_;
  long steps_ = 0;
  double dt_step_ = 0.0;  // the last step's δt
  bool finite_ = true;    // the last step's velocity, pressure and wrench are finite
  std::vector<double> row_;
  bool has_row_ = false;
  // the forced run's wrench history for the harmonic fit (every step)
  std::vector<double> fit_t_;
  std::array<std::vector<double>, 6> fit_f_;
};

FlowModel::FlowModel(const config::Case& c, io::RunOutput& out)
    : c_(c), forced_(c.s("run.model") == "forced"), g_(make_grid(c)), comm_(g_), canal_(make_canal(c, g_)),
      hull_(make_hull(c)) {
  const motion::LaunchParams lp = make_launch_params(c);
  start_ = forced_ && c.s("forced.start") == "floating" ? floating_start(c, *hull_, canal_.water_level())
                                                        : start_state(lp);
  if (forced_) motion_.emplace(make_forced_spec(c), start_);

  // The flow: a fixed solid (canal and the hull at its start pose) or the canal with a moving
  // hull whose apertures the flow re-clips around it every step.
  const FlowBoundary bc = make_flow_boundary(c, g_);
  if (forced_) {
    flow_ = std::make_unique<FreeSurfaceFlow>(g_, comm_, canal_.convex_pieces(),
                                              MovingBody{hull_->body_pieces(), hull_->body_piece_vertices()}, start_, bc,
                                              make_fluid(c), make_free_surface_options(c));
  } else {
    std::vector<geo::ConvexPiece> solid = canal_.convex_pieces();
    hull_->pieces_at(start_.x, start_.q, solid);
    flow_ = std::make_unique<FreeSurfaceFlow>(g_, comm_, std::move(solid), bc, make_fluid(c), make_free_surface_options(c));
  }
  FreeSurfaceFlow& flow = *flow_;

  fill_case_water(c, g_, canal_, flow);
  flow.initialise();
  const auto& probes = c.vecs("probes.points");
  n_probes_ = probes.size();
  for (std::size_t i = 0; i < probes.size(); ++i)
    flow.add_probe({"probe" + std::to_string(i), Vec3(probes[i][0], probes[i][1], probes[i][2])});

  // In 2D the grid holds a slice of the hull (the x cell); its wrench is scaled to the whole
  // hull length (strip theory), so that it compares with the 3D hull and the hydrostatics.
  const geo::Aabb hb = hull_->body_bounds();
  const double slice = g_.x().hi() - g_.x().lo();
  scale_ = g_.is_2d() ? std::max(1.0, (hb.hi.x() - hb.lo.x()) / slice) : 1.0;

  out.set_timeseries_columns(forced_ ? forced_columns(probes.size()) : fluid_columns(probes.size()));
  describe_flow_fields(out);
  fields_ = c.strings("output.fields");

  V0_ = water_volume(g_, comm_, flow.vof());
  cfl_ = c.f("numerics.cfl");
  control_.cfl_max = cfl_;
  control_.cfl_small = 0.4 * cfl_;
  control_.dt_max = c.f("numerics.dt_max");
  dt_floor_ = 1e-9 * std::max(control_.dt_max, 1e-12);
  dt_diff_ = diffusive_dt_limit(g_, c.f("fluid.nu"));
  dt_ = std::min({c.f("numerics.dt_initial"), control_.dt_max, dt_diff_});
  dt_cfl_ = flow.cfl_dt(cfl_);  // largest δt with CFL (3.20) <= cfl for the current velocity
}

// One step toward t_target.
std::string FlowModel::advance(double t_target, const std::function<bool()>& /*interrupt_requested*/) {
  FreeSurfaceFlow& flow = *flow_;
  finite_ = true;
  // δt: the thesis' rule on the CFL number (3.20), bounded by the diffusive limit, the CFL
  // bound of the current velocity and the hull's motion (half a cell).
  dt_ = std::min({dt_, 0.999 * dt_cfl_, dt_diff_});
  if (forced_) {
    const double t = flow.time();
    dt_ = std::min({dt_, flow.body_dt(motion_->at(t)), flow.body_dt(motion_->at(t + dt_))});
  }
  if (dt_ < dt_floor_) return "the time step collapsed (δt = " + std::to_string(dt_) + " s): the flow is diverging";
  // The steps up to t_target (the next output time) are made equal (the remaining interval over
  // the number of steps of at most δt it needs) rather than the last one shortened: a moving
  // hull's velocity enters as its mean over the step, so a short step followed by a long one
  // is a false acceleration and a pressure spike.
  const double remain = t_target - flow.time();
  const double n_steps = std::max(1.0, std::ceil(remain / dt_ - 1e-9));
  dt_step_ = n_steps == 1.0 ? remain : remain / n_steps;
  const bool lands = n_steps == 1.0;
  const FreeSurfaceStats st = forced_ ? flow.step(dt_step_, motion_->at(flow.time() + dt_step_)) : flow.step(dt_step_);
  if (lands) flow.set_time(t_target);  // exactly on the output time, not a sum of steps
  ++steps_;
  const double umax = flow.max_wet_velocity();
  finite_ = std::isfinite(umax) && std::isfinite(st.pressure.residual) && std::isfinite(st.volume) &&
            std::isfinite(st.wrench.raw.force.norm()) && std::isfinite(st.wrench.raw.torque.norm());
  if (!finite_) return "";  // reported by non_finite()
  if (!st.pressure.converged) {
    std::ostringstream m;
    m << "the pressure solver (" << c_.s("numerics.pressure_solver") << ") did not converge: residual "
      << st.pressure.residual << " after " << st.pressure.iterations << " iterations";
    return m.str();
  }
  const double cfl_unit = cfl_number(g_, comm_, flow.state(), 1.0);  // CFL (3.20) is linear in δt
  const double cfl_now = cfl_unit * dt_step_;
  dt_cfl_ = cfl_unit > 0.0 ? cfl_ / cfl_unit : 1e300;
  if (cfl_now > 2.0) return "CFL number " + std::to_string(cfl_now) + " > 2: the velocity is blowing up";
  Wrench raw = st.wrench.raw, filt = st.wrench.filtered;
  raw.force *= scale_;
  raw.torque *= scale_;
  filt.force *= scale_;
  filt.torque *= scale_;
  if (forced_) {
    fit_t_.push_back(flow.time());
    for (int d = 0; d < 3; ++d) {
      fit_f_[static_cast<std::size_t>(d)].push_back(filt.force[d]);
      fit_f_[static_cast<std::size_t>(d + 3)].push_back(filt.torque[d]);
    }
  }
  make_row(st, umax, raw, filt);
  // The controller sees the step it chose, not one shortened to meet an output time.
  dt_ = control_.next(dt_, cfl_unit * dt_, dt_diff_);
  return "";
}

void FlowModel::make_row(const FreeSurfaceStats& st, double umax, const Wrench& raw, const Wrench& filt) {
  const FreeSurfaceFlow& flow = *flow_;
  row_ = {flow.time(), dt_step_, static_cast<double>(st.pressure.iterations), st.pressure.residual, st.volume,
          V0_ > 0 ? (st.volume - V0_) / V0_ : 0.0, umax, st.max_divergence, st.min_Fs, st.max_excess};
  for (std::size_t i = 0; i < n_probes_; ++i) row_.push_back(flow.probe_stats(i).last);
  if (forced_) {
    const RigidState& b = flow.body();
    for (double x : {b.x.x(), b.x.y(), b.x.z(), motion::thesis_heel(b.q), b.v.x(), b.v.y(), b.v.z(), b.omega.x(),
                     b.omega.y(), b.omega.z()})
      row_.push_back(x);
    for (const Wrench* w : {&raw, &filt}) {
      for (int d = 0; d < 3; ++d) row_.push_back(w->force[d]);
      for (int d = 0; d < 3; ++d) row_.push_back(w->torque[d]);
      const motion::PlanarLoads pl = motion::to_thesis(*w);
      row_.push_back(pl.R_y);
      row_.push_back(pl.R_z);
      row_.push_back(pl.M_x);
    }
    row_.push_back(st.wrench.wetted_area * scale_);
    row_.push_back(static_cast<double>(st.reclipped_cells));
    row_.push_back(static_cast<double>(st.pockets));
  }
  has_row_ = true;
}

bool FlowModel::snapshot(io::Snapshot& snap) {
  flow_snapshot(*flow_, fields_, steps_, snap);
  return true;
}

// Added mass and damping of each harmonically forced degree of freedom: F = −m_a ξ̈ − b ξ̇ − c ξ
// + F0 fitted over the whole periods after forced.fit_skip, with the restoring c from the
// hydrostatics of the hull at its start pose (central difference of ρ g ∇ and its moment).
RunEnding FlowModel::conclude(io::RunOutput& out) {
  if (forced_ && c_.s("forced.kind") == "harmonic") {
    const motion::ForcedMotionSpec& sp = motion_->spec();
    const motion::HydrostaticWrench hw(*hull_, make_hydrostatic_params(c_, canal_));
    const geo::Aabb hb = hull_->body_bounds();
    for (std::size_t d = 0; d < 6; ++d) {
      const double a = sp.amplitude[d];
      if (a == 0.0) continue;
      const double eps = 1e-4 * (d < 3 ? std::max(1e-3, hb.hi.z() - hb.lo.z()) : 1.0);
      auto displaced = [&](double x) {
        RigidState r = start_;
        if (d < 3) r.x[static_cast<int>(d)] += x;
        else r.q = Quat(Eigen::AngleAxisd(x, Vec3::Unit(static_cast<int>(d - 3)))) * start_.q;
        return r;
      };
      auto component = [&](const Wrench& w) { return d < 3 ? w.force[static_cast<int>(d)] : w.torque[static_cast<int>(d - 3)]; };
      const double restoring = -(component(hw(displaced(eps))) - component(hw(displaced(-eps)))) / (2.0 * eps);
      std::ostringstream m;
      try {
        const motion::HarmonicFit f =
            motion::fit_harmonic(fit_t_, fit_f_[d], a, sp.period[d], sp.phase[d], restoring, c_.f("forced.fit_skip"));
        const bool lin = d < 3;
        m << "added_mass " << f.added_mass << (lin ? " kg" : " kg m^2") << ", damping " << f.damping
          << (lin ? " kg/s" : " kg m^2/s") << ", restoring " << restoring << (lin ? " N/m" : " N m/rad") << ", over "
          << f.periods << " periods from t = " << f.t_from << " to " << f.t_to << " s, rms residual " << f.rms_residual;
        std::cout << "sidelaunch: forced " << kDofNames[d] << ": " << m.str() << "\n";
      } catch (const std::exception& e) {
        m << "not fitted: " << e.what();
        std::cerr << "sidelaunch: forced " << kDofNames[d] << " " << m.str() << "\n";
      }
      out.write_attribute("/timeseries", std::string("fit_") + kDofNames[d], m.str());
    }
  }
  return {"completed", "reached run.t_end", kExitOk};
}

void FlowModel::print_summary(std::ostream& os) const {
  os << "sidelaunch: " << (forced_ ? "forced" : "fluid") << " run of " << g_.describe() << " to t = " << flow_->time()
     << " s in " << steps_ << " steps, water volume change "
     << (V0_ > 0 ? (water_volume(g_, comm_, flow_->vof()) - V0_) / V0_ : 0.0) << " (relative)\n";
}

}  // namespace

std::unique_ptr<RunModel> make_flow_model(const config::Case& c, const RunOptions& /*opt*/, io::RunOutput& out) {
  return std::make_unique<FlowModel>(c, out);
}

}  // namespace sl
