// The filled domain's pressure operator and right-hand side (the shared assembly of
// pressure_assembly.hpp with every open cell an unknown) and the velocity correction of the
// projection step (thesis (3.16)–(3.18) with edge apertures, (3.17)).
#include "solver/flow/project.hpp"

#include "solver/flow/momentum_kernels.hpp"
#include "solver/flow/pressure_assembly.hpp"

#include <cmath>

namespace sl {

void assemble_pressure_operator(const Grid& g, const Comm& comm, const Apertures& ap, PoissonOperator& A) {
  std::size_t n_dirichlet = 0;
  assemble_pressure_operator(g, comm, ap, FilledCells{}, A, n_dirichlet);
}

void build_pressure_rhs(const PoissonOperator& A, const Apertures& ap, const FlowState& star, double dt, double rho,
                        Field& b, const Field* source) {
  build_pressure_rhs(A, ap, star, dt, rho, FilledCells{source}, b);
}

void correct_velocity(const PoissonOperator& A, const FaceMask& mask, Field& p, double dt, double rho,
                      const FlowState& star, FlowState& s) {
  const Grid& g = *A.grid;
  A.comm->exchange_ghosts(p);
  const Field* C[3] = {&A.cx, &A.cy, &A.cz};
  const double k_dt = dt / rho;
  for (int d = 0; d < 3; ++d) {
    Field& q = s.vel(d);
    const Field& qs = star.vel(d);
    q.copy_values(qs);
    const Field& Cd = *C[d];
    const LabelField& md = mask.at(d);
    const Axis& axd = g.axis(d);
    const std::size_t sd = g.stride(d);
    int hi[3] = {g.nx() - 1, g.ny() - 1, g.nz() - 1};
    hi[d] = last_face(*A.comm, d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const std::size_t f = g.idx(i, j, k);
          if (!md[f] || Cd[f] == 0.0) continue;
          const int id[3] = {i, j, k};
          q[f] = qs[f] - k_dt * (p[f + sd] - p[f]) / axd.dc(id[d]);
        }
    A.comm->exchange_ghosts(q);
  }
  s.t = star.t;
}

double max_divergence(const PoissonOperator& A, const Apertures& ap, const FlowState& st) {
  const Grid& g = *A.grid;
  const double* q[3] = {st.u.data(), st.v.data(), st.w.data()};
  const double* Af[3] = {ap.Ax.data(), ap.Ay.data(), ap.Az.data()};
  const std::ptrdiff_t s[3] = {1, static_cast<std::ptrdiff_t>(g.stride(1)), static_cast<std::ptrdiff_t>(g.stride(2))};
  return A.comm->max_cells([&](int i, int j, int k) {
    const std::size_t c = g.idx(i, j, k);
    if (!A.active[c]) return 0.0;
    const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
    const double out = flow::net_outflow(q, Af, s, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
    const double div = std::abs(out) / (ap.Fb[c] * hx * hy * hz);
    return std::isfinite(div) ? div : 1e300;  // a blow-up shows as 1e300, never as 0
  });
}

void hydrostatic_pressure(const Grid& g, double rho, const Vec3& gvec, const Vec3& x_ref, Field& p) {
  const int ng = Grid::ng;
#pragma omp parallel for collapse(2)
  for (int k = -ng; k < g.nz() + ng; ++k)
    for (int j = -ng; j < g.ny() + ng; ++j)
      for (int i = -ng; i < g.nx() + ng; ++i) {
        const Vec3 x(g.x().centre(i), g.y().centre(j), g.z().centre(k));
        p(i, j, k) = rho * gvec.dot(x - x_ref);
      }
}

}  // namespace sl
