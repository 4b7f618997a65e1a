// The free-surface flow step (thesis Figure 3.5 with 3.2.1–3.2.3): labels → momentum on the wet
// faces (3.11) → pressure Poisson (3.18) over the cells whose centre is in the water, with
// p = p0 at the interface by the ghost-fluid Dirichlet form of (3.14) (free-surface condition
// (2.50) without viscous and surface-tension terms, (2.51) implied) → correction (3.17) →
// VOF advection of F_s (2.52) → relabel → extrapolation of velocities into dry faces; probes.
#pragma once
#include "solver/flow/cfl.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/flow/predict.hpp"
#include "solver/flow/project.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "solver/surface/curvature.hpp"
#include "solver/surface/vof.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace sl {

struct FreeSurfaceOptions {
  MomentumOptions momentum{Convection::Upwind, 0.5, true, true};
  std::string pressure_solver = "mgpcg";
  SolverOptions pressure{1e-10, 2000};
  double p0 = 0.0;            // atmospheric pressure at the interface (Pa)
  // Surface tension σ (N/m): the interface pressure is p0 + σκ with the height-function
  // curvature κ (curvature.hpp), and δt obeys the capillary limit √(ρ h³/(2πσ)). 0: off.
  double sigma = 0.0;
  double theta_min = 1e-3;    // lower clamp of the ghost-fluid fraction θ (coefficients <= c_f/θ_min)
  int extrapolation_layers = 2;  // dry faces next to wet ones receive extrapolated velocities
  // Convection in advective form, u·∇u: the flow core's conservative form ∇·(uu) minus u(∇·u).
  // The extrapolated velocities around the water are not divergence-free, and in conservative
  // form that divergence acts as a spurious momentum source at the surface (a runaway surge tip).
  bool advective_form = true;
  VofOptions vof;
};

// A pressure probe: name and position (m); its time series is recorded every step.
struct Probe {
  std::string name;
  Vec3 x = Vec3::Zero();
};

// The phases of a step, in order (Figure 3.5), for the timing breakdown.
enum class FreeSurfacePhase : int {
  Labels,       // pressure cells, wet faces, θ, curvature
  Momentum,     // boundary values, predictor ũ (3.11), advective form
  Operator,     // pressure operator with the free-surface Dirichlet terms, right-hand side
  Setup,        // pressure solver setup (multigrid hierarchy, factorisation)
  Solve,        // pressure solve (3.18)
  Correct,      // velocity correction (3.17), divergence check
  Extrapolate,  // velocities of dry faces next to the water, boundary values
  Advect,       // VOF advection and labels
  Diagnostics,  // volume, bounds, probes
  Count
};
const char* free_surface_phase_name(FreeSurfacePhase p);

struct FreeSurfaceStats {
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phase_seconds{};  // wall time per phase
  SolveStats pressure;
  double dt = 0.0;
  double volume = 0.0;         // Σ F_s V after the step (m³)
  double min_Fs = 0.0;         // min F_s after the step
  double max_excess = 0.0;     // max F_s − F_b after the step
  double max_divergence = 0.0; // max |D_h uⁿ⁺¹| over the pressure cells (1/s)
  std::size_t unknowns = 0;    // pressure cells
  std::size_t dirichlet_faces = 0;
  VofStats vof;
  CurvatureStats curvature;  // when σ > 0
};

class FreeSurfaceFlow {
 public:
  FreeSurfaceFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc, const FluidProps& fluid,
                  const FreeSurfaceOptions& opt);
  // Work storage is lent between members (see the constructor): not copyable.
  FreeSurfaceFlow(const FreeSurfaceFlow&) = delete;
  FreeSurfaceFlow& operator=(const FreeSurfaceFlow&) = delete;

  // After setting vof().Fs (fill_water_*) and optionally the velocity: reconstruct, label, and
  // set the pressure to p0 + hydrostatic below the interface as a warm start.
  void initialise();
  FreeSurfaceStats step(double dt);
  // Largest δt with CFL number (3.20) <= cfl for the current velocity (1e300 at rest).
  double cfl_dt(double cfl) const;

  void add_probe(const Probe& p) { probes_.push_back(p); probe_p_.emplace_back(); }
  const std::vector<Probe>& probes() const { return probes_; }
  const std::vector<double>& probe_times() const { return probe_t_; }
  const std::vector<double>& probe_series(std::size_t i) const { return probe_p_[i]; }
  // Pressure at a point: trilinear in the cell-centred p (p0 in cells outside the water).
  double pressure_at(const Vec3& x) const;

  Vof& vof() { return vof_; }
  const Vof& vof() const { return vof_; }
  FlowState& state() { return s_; }
  const FlowState& state() const { return s_; }
  const LabelField& pressure_cells() const { return pcell_; }
  // Curvature of the last step (empty unless σ > 0).
  const Field& curvature() const { return kappa_; }
  const FaceMask& wet_faces() const { return mask_; }
  const PoissonOperator& pressure_operator() const { return op_; }
  double time() const { return s_.t; }
  // Sets the clock, e.g. exactly onto an output time a step was shortened to reach (t + (t_out − t)
  // may differ from t_out by an ulp).
  void set_time(double t) { s_.t = t; }
  void apply_bc() { apply_velocity_bc(g_, comm_, bc_, s_); }
  // Largest |u|, |v|, |w| over wet faces (m/s).
  double max_wet_velocity() const;

 private:
  void classify();      // pressure cells and momentum mask
  // Pressure operator (3.18) with the ghost-fluid Dirichlet terms and its right-hand side for
  // the step (op_, rhs_); returns the unknowns, n_dirichlet the Dirichlet faces.
  std::size_t assemble_system(double dt, std::size_t& n_dirichlet);
  double interface_pressure(std::size_t c) const;  // p0 + σκ in cell c
  void extrapolate();   // velocities of dry open faces from their wet neighbours
  void record_probes();
  void to_advective_form(double dt);
  double theta(int d, int i, int j, int k, bool low_is_water) const;
  // θ of face (d; i,j,k) if it carries the ghost-fluid Dirichlet condition (a wet face between a
  // pressure cell and a cell that is not), else 0. Face indices of a periodic axis wrap, so the
  // image of a face gives bitwise its θ.
  double dirichlet_theta(int d, int i, int j, int k) const;

  const Grid& g_;
  const Comm& comm_;
  const Apertures& ap_;
  FlowBoundary bc_;
  FluidProps fluid_;
  FreeSurfaceOptions opt_;
  Vof vof_;
  // Memory: work arrays are borrowed from fields whose values are dead at the time instead of
  // being held apart (the budget is 250 B per cell): star_.p (never a pressure) is the
  // extrapolation's scratch; star_ (dead after the correction) the advection's scratch; s_'s
  // velocities (dead from the right-hand side to the correction, which rewrites them) and
  // star_.p the pressure solver's CG vectors; rhs_ holds the net outflow of uⁿ before it holds
  // the right-hand side.
  FlowState s_, star_;
  FaceMask mask_;
  LabelField pcell_;
  PoissonOperator op_;
  std::unique_ptr<PressureSolver> solver_;
  Field rhs_;
  LabelField known_;  // extrapolation state (face-located, reused for every family)
  Field kappa_, kappa_scratch_;  // interface curvature (1/m), only when σ > 0
  std::vector<Probe> probes_;
  std::vector<double> probe_t_;
  std::vector<std::vector<double>> probe_p_;
};

}  // namespace sl
