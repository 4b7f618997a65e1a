// One time step of the filled-domain flow core, in the order of the thesis' Figure 3.5:
// predict (3.11), pressure Poisson (3.18), correct (3.17), divergence (3.12) and CFL (3.20).
#include "solver/flow/filled_flow.hpp"

namespace sl {

FilledFlow::FilledFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc,
                       const FluidProps& fluid, const FlowOptions& opt)
    : g_(g), comm_(comm), ap_(ap), bc_(bc), fluid_(fluid), opt_(opt), mask_(open_face_mask(g, comm, ap)), op_(g, comm),
      solver_(make_pressure_solver(opt.pressure_solver)), s_(g), star_(g), rhs_(g, Where::Cell, "rhs"),
      p_dyn_(g, Where::Cell, "p_dyn"), p_hyd_(g, Where::Cell, "p_hyd") {
  assemble_pressure_operator(g_, comm_, ap_, op_);
  solver_->setup(op_);
  if (opt_.hydrostatic_split) {
    opt_.momentum.gravity = false;
    hydrostatic_pressure(g_, fluid_.rho, fluid_.g, opt_.x_ref, p_hyd_);
  }
}

FlowStats FilledFlow::step(double dt) {
  FlowStats st;
  st.dt = dt;
  const double rho = fluid_.rho;
  apply_velocity_bc(g_, comm_, bc_, s_);                                      // ghosts of uⁿ
  predict_velocity(g_, comm_, ap_, s_, fluid_, opt_.momentum, mask_, dt, star_);  // ũ = uⁿ + δt Rⁿ (3.11)
  build_pressure_rhs(op_, ap_, star_, dt, rho, rhs_);                          // b = −(ρ/δt) D_h ũ (3.18)
  Field& p = opt_.hydrostatic_split ? p_dyn_ : s_.p;                           // unknown: p or p' = p − ρ g·x
  st.pressure = solver_->solve(op_, rhs_, p, opt_.pressure);                   // D_h G_h p = b, warm start
  correct_velocity(op_, mask_, p, dt, rho, star_, s_);                         // uⁿ⁺¹ = ũ − (δt/ρ) G_h p (3.17)
  if (opt_.hydrostatic_split) {                                                // total pressure
    const std::size_t n = g_.size();
#pragma omp parallel for
    for (std::size_t c = 0; c < n; ++c) s_.p[c] = p_dyn_[c] + p_hyd_[c];
  }
  apply_velocity_bc(g_, comm_, bc_, s_);                                      // ghosts of uⁿ⁺¹
  st.max_divergence = max_divergence(op_, ap_, s_);                            // D_h uⁿ⁺¹ (3.12)
  st.cfl = cfl_number(g_, comm_, s_, dt);                                      // (3.20)
  return st;
}

}  // namespace sl
