// Damping zones (sponge.hpp): σ = rate·s² from the depth s into the zone; the old velocity in the
// predicted one is damped implicitly, ũ ← (ũ − uⁿ) + uⁿ/(1 + δt σ), before the projection (which
// keeps D_h uⁿ⁺¹ = 0, so Σ F_s V is untouched). The depths are 1D per axis (O(n) scratch, no
// per-face field).
#include "solver/flow/sponge.hpp"

#include <cstddef>
#include <vector>

namespace sl {

namespace {

// Depth along axis a of its faces (storage index i ↦ face(i + 1)) or of its cell centres
// (i ↦ centre(i)), for every stored index i ∈ [−ng, n + ng − 1]; all 0 on a periodic axis.
// lo, hi, periodic: the domain's axis (the whole x axis for a slab).
std::vector<double> depths(const Axis& a, double lo, double hi, bool periodic, const std::array<double, 2>& length,
                           bool faces) {
  const int ng = Grid::ng, n = a.n();
  std::vector<double> s(static_cast<std::size_t>(n + 2 * ng), 0.0);
  if (periodic || !(length[0] > 0.0 || length[1] > 0.0)) return s;
  for (int i = -ng; i < n + ng; ++i)
    s[static_cast<std::size_t>(i + ng)] = flow::sponge_depth(lo, hi, length, faces ? a.face(i + 1) : a.centre(i));
  return s;
}

}  // namespace

double sponge_sigma(const Grid& g, const SpongeZones& z, const Vec3& x) {
  if (!z.active()) return 0.0;
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    const Axis& a = g.axis(d);
    if (a.periodic()) continue;
    s = std::max(s, flow::sponge_depth(a, z.length[static_cast<std::size_t>(d)], x[d]));
  }
  return flow::sponge_rate(z.rate, s);
}

void apply_sponge(const Grid& g, const SpongeZones& z, double dt, const FlowState& u_n, FlowState& star) {
  apply_sponge(g, Comm(g), z, dt, u_n, star);
}

void apply_sponge(const Grid& g, const Comm& comm, const SpongeZones& z, double dt, const FlowState& u_n, FlowState& star) {
  if (!z.active() || !(dt > 0.0)) return;
  const Axis& whole_x = comm.whole_x_axis();
  const int ng = Grid::ng;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double rate = z.rate;
  for (int q = 0; q < 3; ++q) {
    std::array<std::vector<double>, 3> s;
    for (int d = 0; d < 3; ++d) {
      const Axis& a = g.axis(d);
      const Axis& whole = d == 0 ? whole_x : a;
      s[static_cast<std::size_t>(d)] = depths(a, whole.lo(), whole.hi(), whole.periodic(), z.length[static_cast<std::size_t>(d)], d == q);
    }
    bool x_zone = false;
    for (double v : s[0]) x_zone = x_zone || v > 0.0;
    const double* sx = s[0].data();
    const double* sy = s[1].data();
    const double* sz = s[2].data();
    Field& f = star.vel(q);
    const Field& fn = u_n.vel(q);
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = -ng; k < nz + ng; ++k)
      for (int j = -ng; j < ny + ng; ++j) {
        const double s_row = std::max(sy[j + ng], sz[k + ng]);
        if (!(s_row > 0.0) && !x_zone) continue;  // the row lies outside every zone
        double* row = &f(-ng, j, k);
        const double* row_n = &fn(-ng, j, k);
        for (int i = 0; i < nx + 2 * ng; ++i) {
          const double m = std::max(s_row, sx[i]);
          if (!(m > 0.0)) continue;  // untouched outside the zones
          row[i] = (row[i] - row_n[i]) + row_n[i] / (1.0 + dt * flow::sponge_rate(rate, m));
        }
      }
  }
}

}  // namespace sl
