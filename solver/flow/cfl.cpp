// CFL number (3.20) and the time-step rule of thesis 3.2.3 (halve / double after ten small steps).
#include "solver/flow/cfl.hpp"

#include <algorithm>
#include <cmath>

namespace sl {

double cfl_number(const Grid& g, const Comm& comm, const FlowState& s, double dt) {
  return comm.max_cells([&](int i, int j, int k) {
    const double cu = std::max(std::abs(s.u(i - 1, j, k)), std::abs(s.u(i, j, k))) / g.x().h(i);
    const double cv = std::max(std::abs(s.v(i, j - 1, k)), std::abs(s.v(i, j, k))) / g.y().h(j);
    const double cw = std::max(std::abs(s.w(i, j, k - 1)), std::abs(s.w(i, j, k))) / g.z().h(k);
    const double c = (cu + cv + cw) * dt;
    return std::isfinite(c) ? c : 1e300;  // non-finite velocities: "too large", never 0
  });
}

double cfl_number_flux(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const Field& Fs,
                       double min_Fs, double dt) {
  return comm.max_cells([&](int i, int j, int k) {
    if (!(Fs(i, j, k) > min_Fs)) return 0.0;
    const double cu = std::max(std::abs(ap.Ax(i - 1, j, k) * s.u(i - 1, j, k)), std::abs(ap.Ax(i, j, k) * s.u(i, j, k))) / g.x().h(i);
    const double cv = std::max(std::abs(ap.Ay(i, j - 1, k) * s.v(i, j - 1, k)), std::abs(ap.Ay(i, j, k) * s.v(i, j, k))) / g.y().h(j);
    const double cw = std::max(std::abs(ap.Az(i, j, k - 1) * s.w(i, j, k - 1)), std::abs(ap.Az(i, j, k) * s.w(i, j, k))) / g.z().h(k);
    const double c = (cu + cv + cw) * dt;
    return std::isfinite(c) ? c : 1e300;
  });
}

double diffusive_dt_limit(const Grid& g, double nu) {
  if (!(nu > 0.0)) return 1e300;
  double s = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double h = g.axis(d).min_h();
    s += 2.0 / (h * h);
  }
  return 1.0 / (nu * s);
}

double TimeStepControl::next(double dt, double cfl, double dt_limit) {
  double dtn = dt;
  if (cfl > cfl_max) {
    while (cfl * dtn / dt > cfl_max) dtn *= 0.5;  // halve (repeatedly if needed)
    small_steps = 0;
  } else if (cfl < cfl_small) {
    if (++small_steps >= 10) {
      dtn *= 2.0;
      small_steps = 0;
    }
  } else {
    small_steps = 0;
  }
  dtn = std::min({dtn, dt_max, dt_limit});
  return std::max(dtn, dt_min);
}

}  // namespace sl
