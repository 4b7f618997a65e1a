// One time step of hull and water together (DESIGN.md "The coupled step"; the thesis' Figure 3.5
// with the velocity coupling of 3.1.2), the one place where the launch model (motion/) and the
// free-surface flow (solver/) meet, through RigidState and Wrench:
//
//   pose*     launch.predict_coupled(δt): transitions, explicit Euler with the last wrench
//   place     flow.place_body(pose*), classify, predict ũ (3.11)
//   pressure  flow.solve_pressure(δt): (3.18) at pose*; the fluid's added-mass estimate ∂W/∂δ
//             (flow.wrench_sensitivity) when the wetted surface has changed, else the last one
//             with the secant updates of the steps since
//   couple    launch.step_coupled(δt, W): V_k → pose(V_k) → flow.pressure_wrench → V_k+1 until
//             |V_k+1 − V_k| <= numerics.coupling_tol; positions by Cash–Karp (3.1.1); events
//   finish    flow.finish_projection (3.17) with the body's new velocity; advect F_s (2.52)
//
// The run model (app/model_coupled.cpp) chooses δt and writes the output; validation programs
// drive the same step with their own hulls.
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "motion/launch.hpp"
#include "solver/surface/free_surface_flow.hpp"

namespace sl {

struct CoupledStepReport {
  int pressure_solves = 0;   // this step's solves (coupling iterations and added-mass estimates)
  bool refreshed = false;    // the added-mass estimate was recomputed in this step
};

class CoupledStep {
 public:
  // wrench_scale: the flow's wrench to the hull's (a 2D slice to the hull length; 1 in 3D);
  // filtered: the body moves under the median-filtered wrench (numerics.pressure_filter).
  CoupledStep(FreeSurfaceFlow& flow, motion::Launch& launch, double wrench_scale, bool filtered)
      : flow_(flow), launch_(launch), scale_(wrench_scale), filtered_(filtered) {
    const motion::BodyProperties& b = launch.params().body;
    const double r = std::sqrt(std::max(b.inertia_body.trace() / (2.0 * b.mass), 0.0));  // gyration radius
    weight_ << 1.0, 1.0, 1.0, r, r, r;
  }

  // The largest δt <= dt over which the hull moves no corner by more than half a cell, at tⁿ and
  // at the pose predicted for a step of that length.
  double hull_dt(double dt);
  // One step of length dt (the flow's clock and the launch's advance by dt).
  CoupledStepReport advance(double dt);
  // Checkpoints: the added-mass estimate and its bookkeeping (the flow and the launch save
  // their own state).
  void save(Archive& a, const std::string& prefix) const;
  void load(const Archive& a, const std::string& prefix);

 private:
  Wrench scaled(const HullWrench& w) const;
  Mat6 estimate(double area);  // ∂W/∂δ of the hull (scaled), and the bookkeeping of its refresh
  void secant_update(std::size_t first);  // dW_ from the pairs of evals_ from index `first` on

  FreeSurfaceFlow& flow_;
  motion::Launch& launch_;
  const double scale_;
  const bool filtered_;
  // the fluid's added-mass estimate ∂W/∂δ, the wetted area it was computed at, its age in steps
  Mat6 dW_ = Mat6::Zero();
  double dW_area_ = -1.0;
  int dW_age_ = 0;
  double dW_dt_ = 0.0;  // the δt dW_ is for
  Vec6 weight_;         // δ's norm in the secant update: 1 (translation), gyration radius (rotation)
  std::vector<std::pair<Vec6, Vec6>> evals_;  // this step's (δ, W) of every evaluation
};

}  // namespace sl
