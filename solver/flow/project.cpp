// Pressure operator assembly, right-hand side and velocity correction of the projection step
// (thesis (3.16)–(3.18) with edge apertures, (3.17)); loops here, per-cell flux formula in
// momentum_kernels.hpp (net_outflow).
#include "solver/flow/project.hpp"

#include "solver/flow/momentum_kernels.hpp"

#include <cmath>

namespace sl {

void assemble_pressure_operator(const Grid& g, const Comm& comm, const Apertures& ap, PoissonOperator& A) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  // F_b with its periodic images for the neighbour test: a copy only when an axis wraps (this
  // runs every step; copying F_b then cost an allocation and page faults per step)
  Field Fb_wrapped;
  const Field* Fbp = &ap.Fb;
  if (g.x().periodic() || g.y().periodic() || g.z().periodic()) {
    Fb_wrapped = ap.Fb;
    comm.exchange_periodic(Fb_wrapped);
    Fbp = &Fb_wrapped;
  }
  const Field& Fb = *Fbp;
  Field* C[3] = {&A.cx, &A.cy, &A.cz};
  const Field* Ap[3] = {&ap.Ax, &ap.Ay, &ap.Az};
  for (int d = 0; d < 3; ++d) {
    C[d]->fill(0.0);
    Field& Cd = *C[d];
    const Field& Ad = *Ap[d];
    const Axis& axd = g.axis(d);
    const std::size_t sd = g.stride(d);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(g, d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const std::size_t f = g.idx(i, j, k);
          if (!(Ad[f] > 0.0 && Fb[f] > 0.0 && Fb[f + sd] > 0.0)) continue;
          const int id[3] = {i, j, k};
          const double S = g.axis((d + 1) % 3).h(id[(d + 1) % 3]) * g.axis((d + 2) % 3).h(id[(d + 2) % 3]);
          Cd[f] = Ad[f] * S / axd.dc(id[d]);
        }
    comm.exchange_periodic(Cd);
  }
  A.dirichlet.fill(0.0);
  A.active.fill(0);
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double sum = A.cx(i - 1, j, k) + A.cx(i, j, k) + A.cy(i, j - 1, k) + A.cy(i, j, k) + A.cz(i, j, k - 1) +
                           A.cz(i, j, k);
        A.active(i, j, k) = (ap.Fb(i, j, k) > 0.0 && sum > 0.0) ? 1 : 0;
      }
  A.finalize();
}

void build_pressure_rhs(const PoissonOperator& A, const Apertures& ap, const FlowState& star, double dt, double rho,
                        Field& b, const Field* source) {
  const Grid& g = *A.grid;
  const double* q[3] = {star.u.data(), star.v.data(), star.w.data()};
  const double* Af[3] = {ap.Ax.data(), ap.Ay.data(), ap.Az.data()};
  const std::ptrdiff_t s[3] = {1, static_cast<std::ptrdiff_t>(g.stride(1)), static_cast<std::ptrdiff_t>(g.stride(2))};
  const double scale = -rho / dt;
  b.fill(0.0);
#pragma omp parallel for collapse(2)
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c = g.idx(i, j, k);
        if (!A.active[c]) continue;
        const double hx = g.x().h(i), hy = g.y().h(j), hz = g.z().h(k);
        double v = scale * flow::net_outflow(q, Af, s, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
        if (source) v += (*source)[c];
        b[c] = v;
      }
}

void correct_velocity(const PoissonOperator& A, const FaceMask& mask, Field& p, double dt, double rho,
                      const FlowState& star, FlowState& s) {
  const Grid& g = *A.grid;
  A.comm->exchange_periodic(p);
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
    hi[d] = last_face(g, d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const std::size_t f = g.idx(i, j, k);
          if (!md[f] || Cd[f] == 0.0) continue;
          const int id[3] = {i, j, k};
          q[f] = qs[f] - k_dt * (p[f + sd] - p[f]) / axd.dc(id[d]);
        }
    A.comm->exchange_periodic(q);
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
