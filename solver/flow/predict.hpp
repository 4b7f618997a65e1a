// Momentum predictor of the flow core (thesis 3.2.2, (3.11) and (3.17)): Rⁿ = −convection +
// ν·diffusion + g on the masked faces and the tentative velocity ũ = uⁿ + δt Rⁿ (forward Euler).
#pragma once
#include "solver/apertures.hpp"
#include "solver/flow/flow_state.hpp"

namespace sl {

enum class Convection : std::uint8_t { Upwind, Central, Blend };

struct MomentumOptions {
  Convection convection = Convection::Central;
  double beta = 0.5;     // Blend: weight of first-order upwind (0 = central, 1 = upwind)
  bool convect = true;   // false: Stokes flow (no convective term)
  bool gravity = true;   // add g as a face force (false when the hydrostatic part is split off)
  double upwind_weight() const {
    return convection == Convection::Upwind ? 1.0 : (convection == Convection::Central ? 0.0 : beta);
  }
};

// R = −convection + ν·diffusion (+ g) on the faces where `mask` is set, 0 elsewhere. `s` must
// have its ghost velocities set (apply_velocity_bc).
void momentum_rhs(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const FluidProps& fluid,
                  const MomentumOptions& opt, const FaceMask& mask, Field& Ru, Field& Rv, Field& Rw);

// ũ = uⁿ + δt Rⁿ on masked faces, ũ = uⁿ elsewhere (velocities held, the thesis' "u^{n+1} = u^n
// on the boundary"); `star`'s periodic ghosts are refreshed. star.p is not touched.
void predict_velocity(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const FluidProps& fluid,
                      const MomentumOptions& opt, const FaceMask& mask, double dt, FlowState& star);

}  // namespace sl
