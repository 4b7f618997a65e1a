// The flow core in a completely filled domain (thesis Figure 3.5, the COMFLO part without the
// free surface): momentum predictor (3.11), pressure Poisson equation (3.18) over cut cells,
// velocity correction (3.17), and the step's statistics (pressure iterations, divergence, CFL).
#pragma once
#include "solver/flow/cfl.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/flow/predict.hpp"
#include "solver/flow/project.hpp"
#include "solver/pressure/pressure_solver.hpp"

#include <memory>
#include <string>

namespace sl {

struct FlowOptions {
  MomentumOptions momentum;
  std::string pressure_solver = "pcg-jacobi";
  SolverOptions pressure;
  // Split p = ρ g·(x − x_ref) + p': gravity then cancels the hydrostatic gradient analytically
  // (exactly, face by face) and only p' is solved for; state().p still holds the total pressure.
  bool hydrostatic_split = false;
  Vec3 x_ref = Vec3::Zero();
};

struct FlowStats {
  SolveStats pressure;
  double max_divergence = 0.0;  // max |D_h uⁿ⁺¹| over open cells (1/s)
  double cfl = 0.0;             // (3.20) of uⁿ⁺¹ with this δt
  double dt = 0.0;
};

class FilledFlow {
 public:
  FilledFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc, const FluidProps& fluid,
             const FlowOptions& opt);
  FlowStats step(double dt);

  FlowState& state() { return s_; }
  const FlowState& state() const { return s_; }
  FaceMask& momentum_mask() { return mask_; }
  const PoissonOperator& pressure_operator() const { return op_; }
  const FluidProps& fluid() const { return fluid_; }
  const FlowOptions& options() const { return opt_; }
  // Forward-Euler limit of the explicit diffusion on this geometry (momentum_diffusive_dt_limit).
  double diffusive_dt_limit() const {
    return momentum_diffusive_dt_limit(g_, comm_, ap_, fluid_, opt_.momentum, mask_);
  }
  // Ghosts of the current velocity (call after setting an initial condition by hand).
  void apply_bc() { apply_velocity_bc(g_, comm_, bc_, s_); }

 private:
  const Grid& g_;
  const Comm& comm_;
  const Apertures& ap_;
  FlowBoundary bc_;
  FluidProps fluid_;
  FlowOptions opt_;
  FaceMask mask_;
  PoissonOperator op_;
  std::unique_ptr<PressureSolver> solver_;
  FlowState s_, star_;
  Field rhs_, p_dyn_, p_hyd_;
};

}  // namespace sl
