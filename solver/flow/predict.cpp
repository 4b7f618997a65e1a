// Momentum predictor (thesis (3.11), (3.13)): loops over the faces of each family, the per-face
// formula is flow::momentum_rhs (momentum_kernels.hpp); forward Euler ũ = uⁿ + δt Rⁿ.
#include "solver/flow/predict.hpp"

#include "solver/flow/momentum_kernels.hpp"
#include "solver/plane_shares.hpp"

#include <algorithm>
#include <type_traits>
#include <vector>

namespace sl {

namespace {

flow::MomentumView view_of(const Grid& g, const Apertures& ap, const FlowState& s, double min_cv_fraction) {
  flow::MomentumView m{};
  m.min_cv = std::max(1e-12, min_cv_fraction);
  m.q[0] = s.u.data();
  m.q[1] = s.v.data();
  m.q[2] = s.w.data();
  m.A[0] = ap.Ax.data();
  m.A[1] = ap.Ay.data();
  m.A[2] = ap.Az.data();
  m.Fb = ap.Fb.data();
  for (int d = 0; d < 3; ++d) m.s[d] = static_cast<std::ptrdiff_t>(g.stride(d));
  return m;
}

flow::SolidShear solid_shear(const MomentumOptions& opt) {
  if (opt.free_slip_solids) return flow::SolidShear::FreeSlip;
  return opt.no_slip_cut_walls ? flow::SolidShear::NoSlip : flow::SolidShear::ClosedFree;
}

// Call fn(std::integral_constant<int, d>) so that loops over a face family are compiled per family.
template <class Fn>
void with_family(int d, Fn&& fn) {
  if (d == 0) fn(std::integral_constant<int, 0>{});
  else if (d == 1) fn(std::integral_constant<int, 1>{});
  else fn(std::integral_constant<int, 2>{});
}

// Visit the masked faces of family d: fn(flat index, view, control-volume geometry).
template <int d, class Fn>
void for_masked_faces(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const FaceMask& mask,
                      double min_cv, Fn&& fn) {
  const flow::MomentumView m = view_of(g, ap, s, min_cv);
  const LabelField& md = mask.at(d);
  int hi[3] = {g.nx() - 1, g.ny() - 1, g.nz() - 1};
  hi[d] = last_face(comm, d);
  const Axis* ax[3] = {&g.x(), &g.y(), &g.z()};
  bool wall_lo[3], wall_hi[3];  // the local sides that are domain walls (not wraps, not slab ends)
  int n[3];
  for (int e = 0; e < 3; ++e) {
    wall_lo[e] = comm.domain_edge(e, 0);
    wall_hi[e] = comm.domain_edge(e, 1);
    n[e] = ax[e]->n();
  }
  const std::vector<double> cum = flagged_work(g, md.data(), hi);  // the planes shared by their wet faces
#pragma omp parallel
  for_plane_share(cum, [&](int k) {
    for (int j = 0; j <= hi[1]; ++j)
      for (int i = 0; i <= hi[0]; ++i) {
        const std::size_t f = g.idx(i, j, k);
        if (!md[f]) continue;
        const int id[3] = {i, j, k};
        flow::FaceGeom G{};
        G.h0 = ax[d]->h(id[d]);
        G.h1 = ax[d]->h(id[d] + 1);
        G.end_m = wall_lo[d] && id[d] == 0;
        G.end_p = wall_hi[d] && id[d] == n[d] - 2;
        for (int e = 0; e < 3; ++e) {
          if (e == d) continue;
          G.h[e] = ax[e]->h(id[e]);
          G.dm[e] = ax[e]->dc(id[e] - 1);
          G.dp[e] = ax[e]->dc(id[e]);
          G.wall_m[e] = wall_lo[e] && id[e] == 0;
          G.wall_p[e] = wall_hi[e] && id[e] == n[e] - 1;
        }
        fn(f, m, G);
      }
  });
}

}  // namespace

void momentum_rhs(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const FluidProps& fluid,
                  const MomentumOptions& opt, const FaceMask& mask, Field& Ru, Field& Rv, Field& Rw) {
  Field* R[3] = {&Ru, &Rv, &Rw};
  for (int d = 0; d < 3; ++d) {
    R[d]->fill(0.0);
    const double gd = opt.gravity ? fluid.g[d] : 0.0;
    Field& Rd = *R[d];
    const double beta = opt.upwind_weight(), nu = fluid.nu;
    const flow::SolidShear solid = solid_shear(opt);
    with_family(d, [&](auto D) {
      constexpr int dd = decltype(D)::value;
      for_masked_faces<dd>(g, comm, ap, s, mask, opt.min_cv_fraction, [&](std::size_t f, const flow::MomentumView& m, const flow::FaceGeom& G) {
        const std::ptrdiff_t fi = static_cast<std::ptrdiff_t>(f);
        Rd[f] = flow::momentum_rhs_d<dd>(m, fi, G, nu, beta, opt.convect, solid) + gd;
      });
    });
    comm.exchange_ghosts(Rd);
  }
}

void predict_velocity(const Grid& g, const Comm& comm, const Apertures& ap, const FlowState& s, const FluidProps& fluid,
                      const MomentumOptions& opt, const FaceMask& mask, double dt, FlowState& star) {
  for (int d = 0; d < 3; ++d) {
    Field& qs = star.vel(d);
    const Field& qn = s.vel(d);
    if (qs.size() == qn.size())
      qs.copy_values(qn);  // held faces and ghosts
    else
      qs = qn;
    const double gd = opt.gravity ? fluid.g[d] : 0.0;
    const double beta = opt.upwind_weight(), nu = fluid.nu;
    const flow::SolidShear solid = solid_shear(opt);
    with_family(d, [&](auto D) {
      constexpr int dd = decltype(D)::value;
      for_masked_faces<dd>(g, comm, ap, s, mask, opt.min_cv_fraction, [&](std::size_t f, const flow::MomentumView& m, const flow::FaceGeom& G) {
        const std::ptrdiff_t fi = static_cast<std::ptrdiff_t>(f);
        qs[f] = qn[f] + dt * (flow::momentum_rhs_d<dd>(m, fi, G, nu, beta, opt.convect, solid) + gd);
      });
    });
    comm.exchange_ghosts(qs);
  }
  star.t = s.t + dt;
}

double momentum_diffusive_dt_limit(const Grid& g, const Comm& comm, const Apertures& ap, const FluidProps& fluid,
                                   const MomentumOptions& opt, const FaceMask& mask) {
  if (!(fluid.nu > 0.0)) return 1e300;
  const FlowState s(g);  // the rate does not depend on the velocity
  double rmax = 0.0;
  const flow::SolidShear solid = solid_shear(opt);
  for (int d = 0; d < 3; ++d) {
    Field rate(g, mask.at(d).where(), "rate");
    with_family(d, [&](auto D) {
      constexpr int dd = decltype(D)::value;
      for_masked_faces<dd>(g, comm, ap, s, mask, opt.min_cv_fraction, [&](std::size_t f, const flow::MomentumView& m, const flow::FaceGeom& G) {
        rate[f] = flow::diffusion_rate(m, dd, static_cast<std::ptrdiff_t>(f), G, fluid.nu, solid);
      });
    });
    rmax = std::max(rmax, comm.max_cells([&](int i, int j, int k) { return rate(i, j, k); }));
  }
  return rmax > 0.0 ? 1.0 / rmax : 1e300;
}

}  // namespace sl
