// Absorbing (damping) zones at the open ends of the canal (issue #11, item 5): a relaxation of
// the predicted velocity toward still water, ∂u/∂t = … − σ(x) u, with σ = rate·s² growing from 0
// at the zone's inner edge to `rate` at the domain end (Israeli & Orszag 1981; the quadratic ramp
// of numerical wave tanks), so radiated waves are absorbed instead of reflected.
#pragma once
#include "solver/comm.hpp"
#include "geometry/vec.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/grid.hpp"

#include <algorithm>
#include <array>

namespace sl {

// Damping zones at the domain ends: lengths (m) per axis and side (0 = none), rate at the outer
// edge (1/s). Zones on a periodic axis are ignored (a periodic axis has no end).
struct SpongeZones {
  std::array<std::array<double, 2>, 3> length{};  // [axis][0: low end, 1: high end]
  double rate = 0.0;
  bool active() const {
    if (!(rate > 0.0)) return false;
    for (const auto& a : length)
      if (a[0] > 0.0 || a[1] > 0.0) return true;
    return false;
  }
};

namespace flow {

// Depth s ∈ [0, 1] of coordinate x into the zones of one (non-periodic) axis: 0 at and beyond a
// zone's inner edge, 1 at the domain end (and beyond it, in the ghosts); the larger of the two ends.
// lo, hi: the domain's ends along the axis (a slab's x axis is part of the whole one).
inline double sponge_depth(double lo, double hi, const std::array<double, 2>& length, double x) {
  double s = 0.0;
  if (length[0] > 0.0) s = std::max(s, std::min(1.0, (lo + length[0] - x) / length[0]));
  if (length[1] > 0.0) s = std::max(s, std::min(1.0, (x - (hi - length[1])) / length[1]));
  return s;
}
inline double sponge_depth(const Axis& a, const std::array<double, 2>& length, double x) {
  return sponge_depth(a.lo(), a.hi(), length, x);
}

// σ from the largest depth over the axes (max_zones rate·s² = rate·(max s)², s >= 0).
inline double sponge_rate(double rate, double s_max) { return rate * s_max * s_max; }

}  // namespace flow

// σ(x) = rate · s², s ∈ [0,1] the depth into the zone (0 at its inner edge, 1 at the domain end),
// max over zones (1/s).
double sponge_sigma(const Grid& g, const SpongeZones& z, const Vec3& x);

// ũ ← (ũ − uⁿ) + uⁿ / (1 + δt σ) on every face of the predicted velocity: the old velocity is
// damped implicitly (unconditionally stable), the step's increment δt (Rⁿ + g) is kept — damping
// the gravity increment too would leave the projection a weakened gravity in the zone, a
// non-hydrostatic pressure and spurious waves (still water must stay still). Called between the
// predictor and the projection, so the corrected velocity stays divergence-free and the water
// volume is untouched. σ of a face from its position (face coordinate along its own axis, cell
// centres along the others); faces with σ = 0 are not touched. Ghost faces included: periodic
// images get their image's factor (zones ignore periodic axes), wall ghosts are rewritten by
// apply_velocity_bc anyway. Nothing is done when !z.active().
// On x slabs the x zones are measured from the whole domain's ends (comm's whole x axis).
void apply_sponge(const Grid& g, const Comm& comm, const SpongeZones& z, double dt, const FlowState& u_n, FlowState& star);
void apply_sponge(const Grid& g, const SpongeZones& z, double dt, const FlowState& u_n, FlowState& star);

}  // namespace sl
