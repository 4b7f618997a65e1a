// The free-surface flow driver (thesis Figure 3.5): the constructors, the order of the phases
// in a step, the projection's solve and correction, the advection and the diagnostics. The phase
// kernels live in classify.cpp, assemble.cpp, extrapolate.cpp, place_body.cpp, hull_wrench.cpp.
#include "solver/surface/free_surface_flow.hpp"

#include "solver/flow/momentum_kernels.hpp"
#include "solver/plane_shares.hpp"
#include "solver/surface/free_surface_detail.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sl {

const char* free_surface_phase_name(FreeSurfacePhase p) {
  static const char* names[] = {"place", "labels", "momentum", "operator", "setup", "solve", "correct", "extrapolate", "advect", "wrench", "diagnostics"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<std::size_t>(FreeSurfacePhase::Count));
  const int i = static_cast<int>(p);
  return i >= 0 && i < static_cast<int>(FreeSurfacePhase::Count) ? names[i] : "?";
}

FreeSurfaceFlow::FreeSurfaceFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc,
                                 const FluidProps& fluid, const FreeSurfaceOptions& opt)
    : g_(g), comm_(comm), ap_(ap), bc_(bc), fluid_(fluid), opt_(opt), vof_(g), s_(g), star_(g), mask_(g),
      pcell_(g, Where::Cell, "pressure_cell", 0), op_(g, comm), solver_(make_pressure_solver(opt.pressure_solver)),
      rhs_(g, Where::Cell, "rhs") {
  vof_.opt = opt.vof;
  lend_work_storage();
}

// The loans of the memory note at star_ in the header; star_.p is released: the predictor
// leaves it alone and nothing reads it.
void FreeSurfaceFlow::lend_work_storage() {
  star_.p = Field();
  vof_.lent_scratch = {&star_.u, &star_.v, &star_.w};
  solver_->lend_workspace({&s_.u, &s_.v, &s_.w});
}

namespace {
std::unique_ptr<Apertures> apertures_of(const Grid& g, const Comm& comm, const std::vector<geo::ConvexPiece>& pieces) {
  auto ap = std::make_unique<Apertures>(g);
  compute_apertures(g, comm, pieces, *ap);
  return ap;
}
}  // namespace

FreeSurfaceFlow::FreeSurfaceFlow(const Grid& g, const Comm& comm, std::vector<geo::ConvexPiece> solid_pieces,
                                 const FlowBoundary& bc, const FluidProps& fluid, const FreeSurfaceOptions& opt)
    : g_(g), comm_(comm), fixed_ap_(apertures_of(g, comm, solid_pieces)), ap_(*fixed_ap_),
      pieces_now_(std::move(solid_pieces)), bc_(bc), fluid_(fluid), opt_(opt), vof_(g), s_(g), star_(g), mask_(g),
      pcell_(g, Where::Cell, "pressure_cell", 0), op_(g, comm), solver_(make_pressure_solver(opt.pressure_solver)),
      rhs_(g, Where::Cell, "rhs") {
  vof_.opt = opt.vof;
  lend_work_storage();
  vof_.pieces = &pieces_now_;
}

FreeSurfaceFlow::FreeSurfaceFlow(const Grid& g, const Comm& comm, std::vector<geo::ConvexPiece> static_pieces,
                                 MovingBody body, const RigidState& start, const FlowBoundary& bc,
                                 const FluidProps& fluid, const FreeSurfaceOptions& opt)
    : g_(g), comm_(comm), builder_(std::make_unique<ApertureBuilder>(g, comm, std::move(static_pieces))),
      ap_(builder_->apertures()), body_geom_(std::move(body)), bc_(bc),
      fluid_(fluid), opt_(opt), vof_(g), s_(g), star_(g), mask_(g), pcell_(g, Where::Cell, "pressure_cell", 0),
      op_(g, comm), solver_(make_pressure_solver(opt.pressure_solver)), rhs_(g, Where::Cell, "rhs") {
  if (comm.size() > 1)
    throw std::invalid_argument("the free-surface flow: a moving hull is not decomposed over x slabs yet; run it on one rank");
  vof_.opt = opt.vof;
  lend_work_storage();
  vof_.opt.full_tol = std::max(vof_.opt.full_tol, 1e-6);  // see VofOptions::full_tol
  place_body(start);
  moved_ = false;  // the start pose is the initial geometry, not a motion
  save_fb_start();  // F_bⁿ = F_b: nothing moved yet
  vof_.pieces = &pieces_now_;
}

void FreeSurfaceFlow::initialise() {
  // (the same decision on every rank: no rank is left waiting)
  if (comm_.size() > 1 && opt_.sigma > 0.0)
    throw std::invalid_argument("the free-surface flow: surface tension (sigma > 0) is not decomposed over x slabs yet; "
                                "run it on one rank");
  equivalent_fraction(g_, ap_, vof_);
  reconstruct(g_, ap_, vof_, &comm_);
  vof_.planes_current = true;
  relabel(g_, ap_, vof_, &comm_);
  s_.p.fill(opt_.p0);
  apply_bc();
}

double FreeSurfaceFlow::cfl_dt(double cfl) const {
  const double c1 = cfl_number(g_, comm_, s_, 1.0);
  double dt = c1 > 0.0 ? cfl / c1 : 1e300;
  if (opt_.sigma > 0.0) {  // capillary waves (Brackbill, Kothe & Zemach 1992): δt ≤ √(ρ h³/(2πσ))
    const double h = min_cell_width();
    dt = std::min(dt, std::sqrt(fluid_.rho * h * h * h / (2.0 * M_PI * opt_.sigma)));
  }
  return dt;
}

// The narrowest cell of the whole grid: y and z, and x (over every slab) unless the grid is 2D.
double FreeSurfaceFlow::min_cell_width() const {
  double h = std::min(g_.y().min_h(), g_.z().min_h());
  if (comm_.nx_global() > 1) h = std::min(h, comm_.min(g_.x().min_h()));
  return h;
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

void FreeSurfaceFlow::phase(FreeSurfacePhase next) {
  const double now = omp_get_wtime();
  if (cur_phase_ >= 0) st_.phase_seconds[static_cast<std::size_t>(cur_phase_)] += now - t_mark_;
  cur_phase_ = static_cast<int>(next);
  t_mark_ = now;
}

void FreeSurfaceFlow::begin_step(double dt) {
  keep_wrench_polys_ = false;  // a step left without finish_projection keeps no polygons
  st_ = FreeSurfaceStats{};
  st_.dt = dt;
  cur_phase_ = -1;
  t_mark_ = omp_get_wtime();
}

FreeSurfaceStats FreeSurfaceFlow::step(double dt) {
  begin_step(dt);
  moved_ = false;
  classify();
  predict(dt);
  project(dt);
  advect_surface(dt);
  phase(FreeSurfacePhase::Count);
  return st_;
}

FreeSurfaceStats FreeSurfaceFlow::step(double dt, const RigidState& body) {
  begin_step(dt);
  place_body(body);
  classify();
  predict(dt);
  project(dt);
  hull_wrench(body.x);
  advect_surface(dt);
  moved_ = false;
  phase(FreeSurfacePhase::Count);
  return st_;
}

// 1. pressure cells, wet faces (FF, FS, SS and the ghost-fluid SE faces), θ; the interface
// pressure p0 + σκ
void FreeSurfaceFlow::classify() {
  phase(FreeSurfacePhase::Labels);
  classify_cells();
  if (opt_.sigma > 0.0) {
    if (kappa_.size() != g_.size()) {
      kappa_ = Field(g_, Where::Cell, "curvature");
      kappa_scratch_ = Field(g_, Where::Cell, "curvature_hf");
    }
    st_.curvature = interface_curvature(g_, ap_, vof_, kappa_, kappa_scratch_);
  }
}

// 2. momentum: ũ = uⁿ + δt Rⁿ on the wet faces (3.11), in advective form; damping zones
void FreeSurfaceFlow::predict(double dt) {
  phase(FreeSurfacePhase::Momentum);
  apply_bc();
  predict_velocity(g_, comm_, ap_, s_, fluid_, opt_.momentum, mask_, dt, star_);
  if (opt_.advective_form && opt_.momentum.convect) to_advective_form(dt);
  if (opt_.sponge.active()) apply_sponge(g_, comm_, opt_.sponge, dt, s_, star_);
}

// 3.–5. the pressure system (assemble.cpp), its solve, the correction (3.17) and the velocities
// of the dry faces next to the water
void FreeSurfaceFlow::project(double dt) {
  solve_pressure_system(dt, opt_.pressure);
  correct_and_extrapolate(dt);
}

// 3. D_h^F G_h p = D_h ũ/δt with p = p0 at the interface: c_f/θ on the diagonal, c_f/θ·p0 in b
void FreeSurfaceFlow::solve_pressure_system(double dt, const SolverOptions& so) {
  phase(FreeSurfacePhase::Operator);
  std::size_t nd = 0;
  const std::size_t unknowns = assemble_system(dt, nd);
  phase(FreeSurfacePhase::Setup);
  solver_->setup(op_);
  phase(FreeSurfacePhase::Solve);
  st_.pressure = solver_->solve(op_, rhs_, s_.p, so);
  st_.unknowns = static_cast<std::size_t>(comm_.sum_count(static_cast<long>(unknowns)));
  st_.dirichlet_faces = static_cast<std::size_t>(comm_.sum_count(static_cast<long>(nd)));
}

// 4.–5. the correction, the pressure outside the water and the dry faces' velocities
void FreeSurfaceFlow::correct_and_extrapolate(double dt) {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const double rho = fluid_.rho, p0 = opt_.p0;
  FreeSurfaceStats& st = st_;
  // 4. uⁿ⁺¹ = ũ − (δt/ρ) G p (3.17); across a Dirichlet face p_ghost − p_W = (p0 − p_W)/θ
  phase(FreeSurfacePhase::Correct);
  correct_velocity(op_, mask_, s_.p, dt, rho, star_, s_);
  for (int d = 0; d < 3; ++d) {
    Field& q = s_.vel(d);
    const Field& qs = star_.vel(d);
    const Axis& axd = g_.axis(d);
    const std::size_t sd = g_.stride(d);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(comm_, d);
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
    comm_.exchange_ghosts(q);
  }
  s_.t = star_.t;
  st.max_divergence = moved_ ? max_divergence_moving(dt) : max_divergence(op_, ap_, s_);
  for (std::size_t a = 0; a < merged_.size(); ++a) s_.p[merged_[a]] = s_.p[merged_into_[a]];
  // p = p0 outside the water (output, probes, warm start of cells that become wet)
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!op_.active(i, j, k)) s_.p(i, j, k) = p0;
  comm_.exchange_ghosts(s_.p);  // the images and slab ends as their cells (probes and wrench read across a slab end)
  // 5. velocities of the dry faces next to the water
  phase(FreeSurfacePhase::Extrapolate);
  limit_sliver_velocities();
  extrapolate();
  set_body_face_velocities();
  apply_bc();
}

// 6. F_s by conservative geometric advection with uⁿ⁺¹ (a moving solid: fluxes through A_fⁿ⁺¹,
// the sweeps against F_bⁿ), then labels; volume, bounds, probes
void FreeSurfaceFlow::advect_surface(double dt) {
  phase(FreeSurfacePhase::Advect);
  if (moved_) {
    fill_fb_start(rhs_);  // b is dead after the solve
    MovingSolidStep ms{&rhs_, &pieces_old_};
    advect(g_, comm_, ap_, s_.u, s_.v, s_.w, dt, vof_, ms);
  } else {
    advect(g_, comm_, ap_, s_.u, s_.v, s_.w, dt, vof_);
  }
  relabel(g_, ap_, vof_, &comm_);
  st_.vof = vof_.stats;
  phase(FreeSurfacePhase::Diagnostics);
  st_.volume = water_volume(g_, comm_, vof_);
  st_.min_Fs = min_fraction(g_, comm_, vof_);
  st_.max_excess = max_excess(g_, comm_, ap_, vof_);
  record_probes();
}

// Largest |D_h u + (F_bⁿ⁺¹ − F_bⁿ)/δt| over the unknowns: the discrete continuity with the swept
// volume (1/s, relative to the open volume).
double FreeSurfaceFlow::max_divergence_moving(double dt) const {
  const double* q[3] = {s_.u.data(), s_.v.data(), s_.w.data()};
  const double* Af[3] = {ap_.Ax.data(), ap_.Ay.data(), ap_.Az.data()};
  const std::ptrdiff_t s[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
  return comm_.max_cells([&](int i, int j, int k) {
    const std::size_t c = g_.idx(i, j, k);
    if (!op_.active[c]) return 0.0;
    const double hx = g_.x().h(i), hy = g_.y().h(j), hz = g_.z().h(k), V = hx * hy * hz;
    const double out = flow::net_outflow(q, Af, s, static_cast<std::ptrdiff_t>(c), hy * hz, hx * hz, hx * hy);
    double swept = V * (ap_.Fb[c] - fb_start(i, j, k));
    if (!extra_map_.empty() && c >= fb_start_lin_[0] && c <= fb_start_lin_[1]) {
      const auto it = extra_map_.find(c);  // the coupled step's offset volumes (coupled_step.cpp)
      if (it != extra_map_.end()) swept += it->second;
    }
    const double div = std::abs(out + swept / dt) / (ap_.Fb[c] * V);
    return std::isfinite(div) ? div : 1e300;
  });
}

double FreeSurfaceFlow::body_dt(const RigidState& body, double cells) const {
  if (!builder_) return 1e300;
  double vmax = 0.0;
  for (std::size_t p = 0; p < body_geom_.vertices.size(); ++p)
    for (const Vec3& xb : body_geom_.vertices[p]) {
      const Vec3 x = body.x + body.q * xb;
      vmax = std::max(vmax, body.point_velocity(x).norm());
    }
  return vmax > 0.0 ? cells * min_cell_width() / vmax : 1e300;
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
  comm_.exchange_ghosts(div);
  for (int d = 0; d < 3; ++d) {
    Field& qs = star_.vel(d);
    const Field& qn = s_.vel(d);
    const LabelField& md = mask_.at(d);
    const Axis& axd = g_.axis(d);
    const std::size_t sd = g_.stride(d);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(comm_, d);
    const std::vector<double> cum = flagged_work(g_, md.data(), hi);  // the planes shared by their wet faces, as the predictor's
#pragma omp parallel
    for_plane_share(cum, [&](int k) {
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          const std::size_t f = g_.idx(i, j, k);
          if (!md[f]) continue;
          const int id[3] = {i, j, k};
          const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
          const double S = g_.axis(e1).h(id[e1]) * g_.axis(e2).h(id[e2]);
          double V = 0.5 * (ap_.Fb[f] * axd.h(id[d]) + ap_.Fb[f + sd] * axd.h(id[d] + 1)) * S;
          if (!(V > 1e-12 * axd.h(id[d]) * S)) continue;
          // the same floor as the momentum rate's (MomentumOptions::min_cv_fraction)
          V = std::max(V, opt_.momentum.min_cv_fraction * 0.5 * (axd.h(id[d]) + axd.h(id[d] + 1)) * S);
          qs[f] += dt * qn[f] * 0.5 * (div[f] + div[f + sd]) / V;
        }
    });
    comm_.exchange_ghosts(qs);
  }
}

double FreeSurfaceFlow::interface_pressure(std::size_t c) const {
  return opt_.sigma > 0.0 ? opt_.p0 + opt_.sigma * kappa_[c] : opt_.p0;
}

double FreeSurfaceFlow::pressure_at(const Vec3& x) const {
  // trilinear over the 8 surrounding cell centres (clamped to the domain); along x the whole
  // axis' centres, base[0] a global index until it is made local below
  const bool slab = comm_.size() > 1;
  const Axis& whole_x = comm_.whole_x_axis();
  int base[3];
  double w[3];
  for (int d = 0; d < 3; ++d) {
    const Axis& ax = slab && d == 0 ? whole_x : g_.axis(d);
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
  if (slab) {
    base[0] -= comm_.x_offset();
    // the owner of the lower centre (its upper neighbour is at most the ghost plane)
    if (base[0] < 0 || base[0] >= g_.nx()) return comm_.max(-HUGE_VAL);
  }
  double p = 0.0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const double wt = (a ? w[0] : 1.0 - w[0]) * (b ? w[1] : 1.0 - w[1]) * (c ? w[2] : 1.0 - w[2]);
        if (wt == 0.0) continue;
        p += wt * s_.p(base[0] + a, base[1] + b, base[2] + c);
      }
  return slab ? comm_.max(p) : p;
}

void FreeSurfaceFlow::record_probes() {
  for (std::size_t i = 0; i < probes_.size(); ++i) probe_stats_[i].add(pressure_at(probes_[i].x));
}

}  // namespace sl
