// Time-step control of the flow core: the CFL number (3.20), CFL = max over cells of
// Σ_d |u_d| δt / h_d, the thesis rule (halve when too large, double after ten small steps,
// bounded by dt_max) and the stability limits of explicit central diffusion/convection.
#pragma once
#include "solver/apertures.hpp"
#include "solver/flow/flow_state.hpp"

namespace sl {

// max over cells of Σ_d max(|q_d| on the cell's two d-faces) δt / h_d (3.20; the thesis writes
// the sum, ComFLO bounds the largest cell value).
double cfl_number(const Grid& g, const Comm& comm, const FlowState& s, double dt);
// (3.20) with the volume flux per face area, |A_d q_d|, in place of |q_d|: the transport a face
// carries. Equal to cfl_number where no face is cut; a sliver face of a cell the moving hull is
// about to cover or has just uncovered carries the cell's tiny swept volume at a large velocity
// through a tiny aperture, which moves next to no water and is no reason to shrink δt. Only the
// cells holding more than min_Fs of water count: a dry face's velocity is an extrapolation, and a
// wisp of spray (F_s ~ 1e-6) flung at its extrapolated speed transports nothing that matters.
double cfl_number_flux(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const Field& Fs,
                       double min_Fs, double dt);

// Forward-Euler stability of central diffusion: ν δt Σ_d 2/h_d² ≤ 1 (von Neumann), over all cells.
double diffusive_dt_limit(const Grid& g, double nu);

struct TimeStepControl {
  double cfl_max = 0.5;     // halve δt when CFL exceeds this
  double cfl_small = 0.2;   // a step is "small" when CFL < cfl_small (must be < cfl_max/2)
  double dt_max = 1e300;    // upper bound (s)
  double dt_min = 0.0;      // lower bound (s); 0: none
  int small_steps = 0;      // consecutive small steps so far
  // δt for the next step after a step of size dt with CFL number cfl; dt_limit is a further
  // bound (e.g. the diffusive limit).
  double next(double dt, double cfl, double dt_limit = 1e300);
};

}  // namespace sl
