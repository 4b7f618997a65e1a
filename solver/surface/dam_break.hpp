// The dam-break case of Martin & Moyce (1952) for the free-surface solver: a column a wide and
// 2a high at the left wall of a 12a × 4.4a tank (y across, z up; 1 cell in x for 2D or nx cells
// with free-slip x walls), released at t = 0; surge front Z = x/a against T = t·sqrt(2g/a).
// Shared by tests/solver/test_surface_dam_break.cpp, validation/dam_break and benchmarks.
#pragma once
#include "solver/flow/open_apertures.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <memory>
#include <string>

namespace sl {

struct DamBreakOptions {
  double a = 0.05715;      // column width (m), Martin & Moyce's 2.25 in
  int cells_per_a = 20;    // grid: h = a / cells_per_a, tank 12a × 4.4a
  int nx = 1;              // cells in x (1: 2D); the x extent is nx·h, walls free-slip
  double cfl = 0.5;        // δt = min(cfl/CFL₁, δt_max), CFL₁ the (3.20) number at δt = 1
  double dt_max_factor = 0.25;  // δt_max = factor · h / sqrt(g a)
  std::string pressure_solver = "mgpcg";
  double rel_tol = 1e-10;
  Convection convection = Convection::Upwind;
  double theta_min = 1e-3;  // FreeSurfaceOptions::theta_min
  bool no_slip = true;      // tank walls and bottom no-slip (ν = 1e-6 m²/s); the x sides are always free-slip
  // The column's length in x as a fraction of the tank's, from x = 0 (1: the whole tank, the
  // flow has no x dependence; below 1 the column collapses along x too: a 3D dam break).
  double column_x = 1.0;
};

struct DamBreakSample {
  double t = 0.0, T = 0.0;  // s; T = t sqrt(2 g / a)
  double Z = 1.0;           // front position x/a (F = 1/2 contour in the bottom row)
  double Z_volume = 1.0;    // bottom-row water length / a
  double volume = 0.0;      // Σ F_s V (m³)
  double min_Fs = 0.0, max_excess = 0.0;
  int iterations = 0;       // pressure iterations of the step
  double dt = 0.0;
};

class DamBreak {
 public:
  explicit DamBreak(const DamBreakOptions& opt);
#ifdef SIDELAUNCH_HAVE_MPI
  // The same tank split into x slabs over the ranks of comm (Comm's decomposition), this rank
  // holding its slab. Collective: every rank constructs, steps and samples alike.
  DamBreak(const DamBreakOptions& opt, MPI_Comm comm);
#endif
  // Advance one step (δt from the CFL rule); returns the sample after it.
  DamBreakSample step();
  DamBreakSample sample() const;
  // Front position (m from the wall) of the x-column i (global; on slabs the rank that holds it
  // measures, every rank gets the value: collective): where the bottom row's F_s crosses 1/2
  // (linear between cell centres: the F = 1/2 contour at z = h/2, the usual VOF front), or with
  // volume_measure the water length Σ_j F_s(i, j, 0) h_y of the bottom row (counts thin films).
  double front(int i = 0, bool volume_measure = false) const;
  double initial_volume() const { return V0_; }
  const Grid& grid() const { return *g_; }  // this rank's (its slab on slabs)
  const Comm& comm() const { return *comm_; }
  FreeSurfaceFlow& flow() { return *flow_; }
  const FreeSurfaceFlow& flow() const { return *flow_; }
  const DamBreakOptions& options() const { return opt_; }
  double time() const { return flow_->time(); }
  int steps() const { return steps_; }
  // The free-surface step's statistics of the last step.
  const FreeSurfaceStats& last_stats() const { return last_stats_; }
  // Wall time per step phase summed over the steps so far (s).
  const std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)>& phase_seconds() const { return phase_total_; }

 private:
  double front_of_column(int i, bool volume_measure) const;  // front() of the local column i
  // The tank of opt on grid g_ with comm_ (both set).
  void set_up();
  // The whole tank's grid.
  static Grid tank_grid(const DamBreakOptions& opt);

  DamBreakOptions opt_;
  std::unique_ptr<Grid> g_;
  std::unique_ptr<Comm> comm_;
  std::unique_ptr<Apertures> ap_;
  std::unique_ptr<FreeSurfaceFlow> flow_;
  double V0_ = 0.0, dt_max_ = 0.0;
  int steps_ = 0, last_iterations_ = 0;
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phase_total_{};
  double last_dt_ = 0.0;
  FreeSurfaceStats last_stats_;
};

}  // namespace sl
