// One free-surface time step (thesis Figure 3.5): momentum (3.11) on faces next to a pressure
// cell, the Poisson equation (3.18) on cells whose centre lies in the water with the ghost-fluid
// Dirichlet condition p = p0 at the PLIC interface (the symmetric form of (3.14); Gibou et al.
// 2002), correction (3.17), conservative VOF advection (2.52), relabelling, extrapolation.
#include "solver/surface/free_surface_flow.hpp"

#include "solver/flow/momentum_kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace sl {

const char* free_surface_phase_name(FreeSurfacePhase p) {
  static const char* names[] = {"labels", "momentum", "operator", "setup", "solve", "correct", "extrapolate", "advect", "diagnostics"};
  const int i = static_cast<int>(p);
  return i >= 0 && i < static_cast<int>(FreeSurfacePhase::Count) ? names[i] : "?";
}

namespace {

inline int wrap(int i, int n, bool periodic) {
  if (!periodic) return i;
  i %= n;
  return i < 0 ? i + n : i;
}

inline Where where_of(int d) { return d == 0 ? Where::FaceX : (d == 1 ? Where::FaceY : Where::FaceZ); }

}  // namespace

FreeSurfaceFlow::FreeSurfaceFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc,
                                 const FluidProps& fluid, const FreeSurfaceOptions& opt)
    : g_(g), comm_(comm), ap_(ap), bc_(bc), fluid_(fluid), opt_(opt), vof_(g), s_(g), star_(g), mask_(g),
      pcell_(g, Where::Cell, "pressure_cell", 0), op_(g, comm), solver_(make_pressure_solver(opt.pressure_solver)),
      rhs_(g, Where::Cell, "rhs") {
  vof_.opt = opt.vof;
  vof_.lent_scratch = {&star_.u, &star_.v, &star_.w, &star_.p};
  solver_->lend_workspace({&s_.u, &s_.v, &s_.w, &star_.p});
}

void FreeSurfaceFlow::initialise() {
  equivalent_fraction(g_, ap_, vof_);
  reconstruct(g_, ap_, vof_);
  vof_.planes_current = true;
  relabel(g_, ap_, vof_);
  s_.p.fill(opt_.p0);
  apply_bc();
}

double FreeSurfaceFlow::cfl_dt(double cfl) const {
  const double c1 = cfl_number(g_, comm_, s_, 1.0);
  double dt = c1 > 0.0 ? cfl / c1 : 1e300;
  if (opt_.sigma > 0.0) {  // capillary waves (Brackbill, Kothe & Zemach 1992): δt ≤ √(ρ h³/(2πσ))
    double h = std::min(g_.y().min_h(), g_.z().min_h());
    if (!g_.is_2d()) h = std::min(h, g_.x().min_h());
    dt = std::min(dt, std::sqrt(fluid_.rho * h * h * h / (2.0 * M_PI * opt_.sigma)));
  }
  return dt;
}

double FreeSurfaceFlow::max_wet_velocity() const {
  double m = 0.0;
  for (int d = 0; d < 3; ++d) {
    const Field& q = s_.vel(d);
    const LabelField& md = mask_.at(d);
    m = std::max(m, comm_.max_cells([&](int i, int j, int k) { return md(i, j, k) ? std::abs(q(i, j, k)) : 0.0; }));
  }
  return m;
}

// θ ∈ [θ_min, 1]: the fraction of the centre distance across face (d; i,j,k) that lies in the
// water, seen from the water-side cell W (the low cell if low_is_water). From the PLIC plane of W
// and/or of the other cell N, whichever is an interface cell (the mean if both are); the face
// itself if neither is (a full cell next to an empty one).
double FreeSurfaceFlow::theta(int d, int i, int j, int k, bool low_is_water) const {
  const std::size_t ds = static_cast<std::size_t>(d);
  std::array<int, 3> L{i, j, k}, R{i, j, k};
  R[ds] += 1;
  const std::array<int, 3> W = low_is_water ? L : R, N = low_is_water ? R : L;  // unwrapped indices
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  auto data = [&](std::array<int, 3> q) {
    for (std::size_t e = 0; e < 3; ++e) q[e] = wrap(q[e], n[e], per[e]);
    return q;
  };
  auto centre = [&](const std::array<int, 3>& q) {
    return Vec3(g_.x().centre(q[0]), g_.y().centre(q[1]), g_.z().centre(q[2]));
  };
  // plane of cell q (unwrapped q gives its geometry) evaluated at point x
  auto plane_at = [&](const std::array<int, 3>& q, const Vec3& x) {
    const auto qd = data(q);
    const vof::PlicPlane p = vof_.plane(qd[0], qd[1], qd[2]);
    double s = -p.alpha;
    for (int e = 0; e < 3; ++e) {
      const Axis& ax = g_.axis(e);
      const int qe = q[static_cast<std::size_t>(e)];
      s += p.n[static_cast<std::size_t>(e)] * (x[e] - ax.face(qe)) / ax.h(qe);
    }
    return s;
  };
  const double tol = vof_.opt.plane_tol;
  auto mixed = [&](const std::array<int, 3>& q) {
    const auto qd = data(q);
    const double c = vof_.c(qd[0], qd[1], qd[2]);
    return c > tol && c < 1.0 - tol;
  };
  const Vec3 xw = centre(W), xn = centre(N);
  double sum = 0.0;
  int cnt = 0;
  for (const auto& q : {W, N}) {
    if (!mixed(q)) continue;
    const double gw = plane_at(q, xw), gn = plane_at(q, xn);
    if (gw < 0.0 && gn > 0.0) {
      sum += gw / (gw - gn);
      ++cnt;
    } else if (gw < 0.0 && gn <= 0.0) {
      sum += 1.0;  // this plane puts both centres in the water: the interface is at the far centre
      ++cnt;
    }
  }
  double th;
  if (cnt > 0) {
    th = sum / cnt;
  } else {
    const Axis& ax = g_.axis(d);
    th = 0.5 * ax.h(W[ds]) / ax.dc(L[ds]);  // interface on the face
  }
  return std::clamp(th, opt_.theta_min, 1.0);
}

double FreeSurfaceFlow::dirichlet_theta(int d, int i, int j, int k) const {
  const std::size_t ds = static_cast<std::size_t>(d);
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  std::array<int, 3> L{i, j, k};
  for (std::size_t e = 0; e < 3; ++e) L[e] = wrap(L[e], n[e], per[e]);
  if (!mask_.at(d)(L[0], L[1], L[2])) return 0.0;
  std::array<int, 3> R = L;
  R[ds] = wrap(R[ds] + 1, n[ds], per[ds]);
  const bool wl = pcell_(L[0], L[1], L[2]) != 0, wr = pcell_(R[0], R[1], R[2]) != 0;
  return wl != wr ? theta(d, L[0], L[1], L[2], wl) : 0.0;
}

void FreeSurfaceFlow::classify() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const double tol = vof_.opt.plane_tol, minFb = vof_.opt.min_Fb;
  // pressure cells: open cells whose centre is in the water (φ < 0, i.e. c > 1/2 for a plane)
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::uint8_t wet = 0;
        const double c = vof_.c(i, j, k);
        if (ap_.Fb(i, j, k) >= minFb && vof_.Fs(i, j, k) > 0.0) {
          if (c >= 1.0 - tol) {
            wet = 1;
          } else if (c > tol) {
            const vof::PlicPlane p = vof_.plane(i, j, k);
            wet = (0.5 * (p.n[0] + p.n[1] + p.n[2]) - p.alpha) < 0.0 ? 1 : 0;
          }
        }
        pcell_(i, j, k) = wet;
      }
  comm_.exchange_periodic(pcell_);
  // momentum mask: every open face next to a pressure cell
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  for (int d = 0; d < 3; ++d) {
    LabelField& md = mask_.at(d);
    md.fill(0);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(g_, d);
    const std::size_t ds = static_cast<std::size_t>(d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          if (!((*A[d])(i, j, k) > 0.0)) continue;
          std::array<int, 3> R{i, j, k};
          R[ds] = wrap(R[ds] + 1, n[ds], per[ds]);
          if (ap_.Fb(i, j, k) < minFb || ap_.Fb(R[0], R[1], R[2]) < minFb) continue;
          const bool wl = pcell_(i, j, k) != 0, wr = pcell_(R[0], R[1], R[2]) != 0;
          if (wl || wr) md(i, j, k) = 1;
        }
    comm_.exchange_periodic(md);
  }
}

void FreeSurfaceFlow::extrapolate() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  // 2D with x walls: u is 0 on both x faces of every cell (no wet x face to extrapolate from)
  const bool skip_x = g_.is_2d() && !g_.x().periodic();
  for (int d = 0; d < 3; ++d) {
    Field& q = s_.vel(d);
    const LabelField& md = mask_.at(d);
    if (d == 0 && skip_x) {
#pragma omp parallel for collapse(2)
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i <= last_face(g_, 0); ++i) q(i, j, k) = 0.0;
      continue;
    }
    if (known_.size() != g_.size()) known_ = LabelField(g_, where_of(d), "known", 0);
    // known: 1 wet or extrapolated in an earlier layer, 2 reached in this layer (its value in
    // next until the layer ends: each layer sees only the earlier ones), 0 not reached
    std::uint8_t* known = known_.data();
    double* next = star_.p.data();  // dead after the correction
    {
      const std::uint8_t* m = md.data();
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(known_.size());
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t c = 0; c < n; ++c) known[c] = m[c];
    }
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(g_, d);
    const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
    const Field& Ad = *A[d];
    // per layer a scan and an apply pass; the last apply pass also clears (with no layer, one
    // pass only clears)
    const int layers = opt_.extrapolation_layers, passes = std::max(layers, 1);
    for (int layer = 0; layer < passes; ++layer) {
      if (layer < layers) {
#pragma omp parallel for collapse(2)
        for (int k = 0; k <= hi[2]; ++k)
          for (int j = 0; j <= hi[1]; ++j)
            for (int i = 0; i <= hi[0]; ++i) {
              const std::size_t f = g_.idx(i, j, k);
              std::uint8_t kf;
#pragma omp atomic read
              kf = known[f];
              if (kf) continue;
              const int id[3] = {i, j, k};
              double s = 0.0;
              int m = 0;
              for (int e = 0; e < 3; ++e)
                for (int o = -1; o <= 1; o += 2) {
                  const int je = id[e] + o;
                  if (je < 0 || je > hi[e]) continue;
                  const std::size_t nb = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(f) + o * st[e]);
                  std::uint8_t kn;  // another thread may be marking nb 2 (not known either way)
#pragma omp atomic read
                  kn = known[nb];
                  if (kn == 1) {
                    s += q[nb];
                    ++m;
                  }
                }
              if (m > 0) {
                next[f] = s / m;
#pragma omp atomic write
                known[f] = std::uint8_t{2};
              }
            }
      }
      // end of the layer: the reached faces take their values; after the last one, faces
      // neither wet nor reached, or closed, get no velocity
      const bool last = layer + 1 == passes;
#pragma omp parallel for collapse(2)
      for (int k = 0; k <= hi[2]; ++k)
        for (int j = 0; j <= hi[1]; ++j)
          for (int i = 0; i <= hi[0]; ++i) {
            const std::size_t f = g_.idx(i, j, k);
            if (known[f] == 2) {
              q[f] = next[f];
              known[f] = 1;
            }
            if (last && (!known[f] || !(Ad[f] > 0.0))) q[f] = 0.0;
          }
    }
  }
}

FreeSurfaceStats FreeSurfaceFlow::step(double dt) {
  FreeSurfaceStats st;
  st.dt = dt;
  // wall time per phase (FreeSurfaceStats::phase_seconds)
  int cur = -1;
  double t_mark = omp_get_wtime();
  auto phase = [&](FreeSurfacePhase next) {
    const double now = omp_get_wtime();
    if (cur >= 0) st.phase_seconds[static_cast<std::size_t>(cur)] += now - t_mark;
    cur = static_cast<int>(next);
    t_mark = now;
  };
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const double rho = fluid_.rho, p0 = opt_.p0;
  // 1. pressure cells, wet faces (FF, FS, SS and the ghost-fluid SE faces), θ; the interface
  // pressure p0 + σκ
  phase(FreeSurfacePhase::Labels);
  classify();
  const bool tension = opt_.sigma > 0.0;
  if (tension) {
    if (kappa_.size() != g_.size()) {
      kappa_ = Field(g_, Where::Cell, "curvature");
      kappa_scratch_ = Field(g_, Where::Cell, "curvature_hf");
    }
    st.curvature = interface_curvature(g_, ap_, vof_, kappa_, kappa_scratch_);
  }
  // 2. momentum: ũ = uⁿ + δt Rⁿ on the wet faces (3.11)
  phase(FreeSurfacePhase::Momentum);
  apply_bc();
  predict_velocity(g_, comm_, ap_, s_, fluid_, opt_.momentum, mask_, dt, star_);
  if (opt_.advective_form && opt_.momentum.convect) to_advective_form(dt);
  // 3. D_h^F G_h p = D_h ũ/δt with p = p0 at the interface: c_f/θ on the diagonal, c_f/θ·p0 in b
  phase(FreeSurfacePhase::Operator);
  std::size_t nd = 0;
  const std::size_t unknowns = assemble_system(dt, nd);
  phase(FreeSurfacePhase::Setup);
  solver_->setup(op_);
  phase(FreeSurfacePhase::Solve);
  st.pressure = solver_->solve(op_, rhs_, s_.p, opt_.pressure);
  st.unknowns = unknowns;
  st.dirichlet_faces = nd;
  // 4. uⁿ⁺¹ = ũ − (δt/ρ) G p (3.17); across a Dirichlet face p_ghost − p_W = (p0 − p_W)/θ
  phase(FreeSurfacePhase::Correct);
  correct_velocity(op_, mask_, s_.p, dt, rho, star_, s_);
  for (int d = 0; d < 3; ++d) {
    Field& q = s_.vel(d);
    const Field& qs = star_.vel(d);
    const Axis& axd = g_.axis(d);
    const std::size_t sd = g_.stride(d);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(g_, d);
    const bool per = axd.periodic();
    const int nd_ = g_.n(d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const double th = dirichlet_theta(d, i, j, k);
          if (!(th > 0.0)) continue;
          const std::size_t f = g_.idx(i, j, k);
          const int id[3] = {i, j, k};
          std::size_t r = f + sd;
          if (per && id[d] == nd_ - 1) r = f + sd - static_cast<std::size_t>(nd_) * sd;
          const bool wl = pcell_[f] != 0;
          const double dp = wl ? (interface_pressure(f) - s_.p[f]) / th : (s_.p[r] - interface_pressure(r)) / th;  // p_R − p_L
          q[f] = qs[f] - dt / rho * dp / axd.dc(id[d]);
        }
    comm_.exchange_periodic(q);
  }
  s_.t = star_.t;
  st.max_divergence = max_divergence(op_, ap_, s_);
  // p = p0 outside the water (output, probes, warm start of cells that become wet)
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!op_.active(i, j, k)) s_.p(i, j, k) = p0;
  // 5. velocities of the dry faces next to the water
  phase(FreeSurfacePhase::Extrapolate);
  extrapolate();
  apply_bc();
  // 6. F_s by conservative geometric advection with uⁿ⁺¹, then labels
  phase(FreeSurfacePhase::Advect);
  advect(g_, comm_, ap_, s_.u, s_.v, s_.w, dt, vof_);
  relabel(g_, ap_, vof_);
  st.vof = vof_.stats;
  phase(FreeSurfacePhase::Diagnostics);
  st.volume = water_volume(g_, comm_, vof_);
  st.min_Fs = min_fraction(g_, comm_, vof_);
  st.max_excess = max_excess(g_, comm_, ap_, vof_);
  record_probes();
  phase(FreeSurfacePhase::Count);
  return st;
}

double FreeSurfaceFlow::interface_pressure(std::size_t c) const {
  return opt_.sigma > 0.0 ? opt_.p0 + opt_.sigma * kappa_[c] : opt_.p0;
}

// Two passes over the cells instead of the filled-flow assembly, two label passes, finalize and
// the right-hand side (about ten passes over the operator's arrays). The coefficient of a face
// is A S/Δc between two active cells, the active cells are the pressure cells with an open face;
// across a Dirichlet face (always open between two open cells) the geometric coefficient over θ
// goes to the diagonal and, times p_interface, to b. Ghost coefficients and flags stay 0 (never
// written) or are periodic images.
std::size_t FreeSurfaceFlow::assemble_system(double dt, std::size_t& n_dirichlet) {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  const std::array<int, 3> hi{last_face(g_, 0), last_face(g_, 1), last_face(g_, 2)};
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  Field* C[3] = {&op_.cx, &op_.cy, &op_.cz};
  const Field& Fb = ap_.Fb;
  // face (d; q) with q in range (q[d] in [-1, n-1]): the open-face test and A S/Δc of the
  // filled operator; faces off the range [0, hi] (walls) are closed
  auto face_in_range = [&](int d, std::array<int, 3>& q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap(q[ds], n[ds], per[ds]);
    return q[ds] >= 0 && q[ds] <= hi[ds];
  };
  auto right_of = [&](int d, std::array<int, 3> q) {
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] = wrap(q[ds] + 1, n[ds], per[ds]);
    return q;
  };
  auto open_face = [&](int d, std::array<int, 3> q) {
    if (!face_in_range(d, q)) return false;
    const auto r = right_of(d, q);
    return (*A[d])(q[0], q[1], q[2]) > 0.0 && Fb(q[0], q[1], q[2]) > 0.0 && Fb(r[0], r[1], r[2]) > 0.0;
  };
  auto coefficient = [&](int d, const std::array<int, 3>& q) {  // q in range, face open
    const std::size_t e1 = static_cast<std::size_t>((d + 1) % 3), e2 = static_cast<std::size_t>((d + 2) % 3);
    const double S = g_.axis(static_cast<int>(e1)).h(q[e1]) * g_.axis(static_cast<int>(e2)).h(q[e2]);
    return (*A[d])(q[0], q[1], q[2]) * S / g_.axis(d).dc(q[static_cast<std::size_t>(d)]);
  };
  // 1. active cells: pressure cells that are open with an open face
  std::size_t unknowns = 0;
#pragma omp parallel for collapse(2) reduction(+ : unknowns)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        bool a = pcell_(i, j, k) && Fb(i, j, k) > 0.0;
        bool any = false;
        for (int d = 0; d < 3 && a && !any; ++d) {
          std::array<int, 3> lo{i, j, k};
          lo[static_cast<std::size_t>(d)] -= 1;
          any = open_face(d, lo) || open_face(d, {i, j, k});
        }
        a = a && any;
        op_.active(i, j, k) = a ? 1 : 0;
        unknowns += a ? 1 : 0;
      }
  comm_.exchange_periodic(op_.active);
  // 2. coefficients of every cell's high faces, Dirichlet coefficient and right-hand side
  const double scale = -fluid_.rho / dt;
  const double* q[3] = {star_.u.data(), star_.v.data(), star_.w.data()};
  const double* Af[3] = {ap_.Ax.data(), ap_.Ay.data(), ap_.Az.data()};
  const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
  std::size_t nd = 0;
#pragma omp parallel for collapse(2) reduction(+ : nd)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g_.idx(i, j, k);
        const bool a = op_.active[c] != 0;
        double dsum = 0.0;
        for (int d = 0; d < 3; ++d) {
          std::array<int, 3> f{i, j, k};
          if (f[static_cast<std::size_t>(d)] <= hi[static_cast<std::size_t>(d)]) {
            const auto r = right_of(d, f);
            (*C[d])[c] = a && op_.active(r[0], r[1], r[2]) && open_face(d, f) ? coefficient(d, f) : 0.0;
          }
          if (!pcell_[c]) continue;
          std::array<int, 3> lo{i, j, k};
          lo[static_cast<std::size_t>(d)] -= 1;
          const double tl = dirichlet_theta(d, lo[0], lo[1], lo[2]), th = dirichlet_theta(d, i, j, k);
          // a Dirichlet face is a wet face, hence open between two open cells (the mask's
          // F_b >= min_Fb > 0); the test keeps that explicit
          if (tl > 0.0) {
            face_in_range(d, lo);  // the periodic image of a face −1
            dsum += open_face(d, lo) ? coefficient(d, lo) / tl : 0.0;
            ++nd;
          }
          if (th > 0.0) {
            dsum += open_face(d, f) ? coefficient(d, f) / th : 0.0;
            ++nd;
          }
        }
        op_.dirichlet[c] = a ? dsum : 0.0;
        double b = 0.0;
        if (a) {
          const double hx = g_.x().h(i), hy = g_.y().h(j), hz = g_.z().h(k);
          b = scale * flow::net_outflow(q, Af, st, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
          b += dsum * interface_pressure(c);
        }
        rhs_[c] = b;
      }
  comm_.exchange_periodic(op_.cx);
  comm_.exchange_periodic(op_.cy);
  comm_.exchange_periodic(op_.cz);
  if (per[0] || per[1] || per[2]) {  // rhs_ held the net outflow with its periodic images
    const int ng = Grid::ng;
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int j = -ng; j < ny + ng; ++j)
        for (int i = -ng; i < nx + ng; ++i)
          if (i < 0 || i >= nx || j < 0 || j >= ny || k < 0 || k >= nz) rhs_(i, j, k) = 0.0;
  }
  n_dirichlet = nd;
  return unknowns;
}

// ũ_f += δt q_f ½(D_c0 + D_c1)/V_f: the flow core's control-volume fluxes sum to ½(D_c0 + D_c1)
// (momentum_kernels.hpp), so this turns −∇·(uu) into −u·∇u on every wet face.
void FreeSurfaceFlow::to_advective_form(double dt) {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  Field& div = rhs_;  // net outflow of uⁿ per cell (m³/s); the right-hand side is built later
  const double* q[3] = {s_.u.data(), s_.v.data(), s_.w.data()};
  const double* Af[3] = {ap_.Ax.data(), ap_.Ay.data(), ap_.Az.data()};
  const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
  div.fill(0.0);
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g_.idx(i, j, k);
        const double hx = g_.x().h(i), hy = g_.y().h(j), hz = g_.z().h(k);
        div[c] = flow::net_outflow(q, Af, st, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
      }
  comm_.exchange_periodic(div);
  for (int d = 0; d < 3; ++d) {
    Field& qs = star_.vel(d);
    const Field& qn = s_.vel(d);
    const LabelField& md = mask_.at(d);
    const Axis& axd = g_.axis(d);
    const std::size_t sd = g_.stride(d);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(g_, d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const std::size_t f = g_.idx(i, j, k);
          if (!md[f]) continue;
          const int id[3] = {i, j, k};
          const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
          const double S = g_.axis(e1).h(id[e1]) * g_.axis(e2).h(id[e2]);
          const double V = 0.5 * (ap_.Fb[f] * axd.h(id[d]) + ap_.Fb[f + sd] * axd.h(id[d] + 1)) * S;
          if (!(V > 1e-12 * axd.h(id[d]) * S)) continue;
          qs[f] += dt * qn[f] * 0.5 * (div[f] + div[f + sd]) / V;
        }
    comm_.exchange_periodic(qs);
  }
}

double FreeSurfaceFlow::pressure_at(const Vec3& x) const {
  // trilinear over the 8 surrounding cell centres (clamped to the domain)
  int base[3];
  double w[3];
  for (int d = 0; d < 3; ++d) {
    const Axis& ax = g_.axis(d);
    if (ax.n() == 1) {
      base[d] = 0;
      w[d] = 0.0;
      continue;
    }
    int i = ax.locate(x[d]);
    if (x[d] < ax.centre(i)) --i;
    i = std::clamp(i, 0, ax.n() - 2);
    base[d] = i;
    w[d] = std::clamp((x[d] - ax.centre(i)) / ax.dc(i), 0.0, 1.0);
  }
  double p = 0.0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double wt = (a ? w[0] : 1.0 - w[0]) * (b ? w[1] : 1.0 - w[1]) * (c ? w[2] : 1.0 - w[2]);
        if (wt == 0.0) continue;
        p += wt * s_.p(base[0] + a, base[1] + b, base[2] + c);
      }
  return p;
}

void FreeSurfaceFlow::record_probes() {
  if (probes_.empty()) return;
  probe_t_.push_back(s_.t);
  for (std::size_t i = 0; i < probes_.size(); ++i) probe_p_[i].push_back(pressure_at(probes_[i].x));
}

}  // namespace sl
