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
  // Shear on solid walls inside the domain (cut cells): the closed part of each transverse
  // control-volume face acts as a no-slip wall there. Off: cut walls are free-slip (the thesis'
  // high-Re launch flows do not resolve the wall layer). Domain walls follow FlowBoundary.
  bool no_slip_cut_walls = false;
  // Zero viscous shear at the solid inside the domain (thesis (2.49), ∂u_t/∂n = 0 at the canal
  // and the hull): no diffusive coupling to closed faces (A = 0) and no cut-wall shear, whatever
  // no_slip_cut_walls says. Off: closed faces couple with their stored velocity (see
  // flow::SolidShear in momentum_kernels.hpp).
  bool free_slip_solids = false;
  // The rate of a face (−convection + ν diffusion)/V divides by the open part V of its control
  // volume; a moving hull's cut cells make V arbitrarily small (a sliver uncovered under a rising
  // keel) while the fluxes through its full-size transverse faces are not, and that face's ũ
  // blows up. V is bounded below by this fraction of the full control volume, which caps the rate
  // of a sliver at that of a control volume of this fraction (its velocity is set by the pressure
  // correction anyway). 0: the 1e-12 guard only (static geometry, where every result so far was
  // computed without a bound).
  double min_cv_fraction = 0.0;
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

// Forward-Euler stability limit of the explicit diffusion over the masked faces, apertures and
// cut-wall shear included: δt ≤ 1 / max_f ν Σ a S/(Δ V) (s). On an open uniform grid it equals
// diffusive_dt_limit; small cut cells lower it (∝ F_b h²/ν).
double momentum_diffusive_dt_limit(const Grid& g, const Comm& comm, const Apertures& ap, const FluidProps& fluid,
                                   const MomentumOptions& opt, const FaceMask& mask);

}  // namespace sl
