// The fluid's side of the coupled step (DESIGN.md "The coupled step"): the body is placed once per
// step at a predicted pose; the coupling loop then asks for the wrench of the body at states whose
// pose is offset from it by δ = (δx, δθ) (translation of G and rotation vector), which depends on
// the velocity being iterated. The geometry is not re-clipped for δ: the continuity of each cut
// pressure cell, V_c (F_bⁿ⁺¹ − F_bⁿ)/δt + Σ_f A_f S_f u_f = 0, takes the open volume at the offset
// pose to first order, V_c F_bⁿ⁺¹(δ) = V_c F_bⁿ⁺¹ − G_c·δ, with G_c = ∫_{S_c} (n, (x − x_G) × n) dA
// over the hull surface S_c in the cell (n out of the hull; a rigid displacement δx + δθ × (x − x_G)
// of the surface sweeps that volume out of the cell). The right-hand side gains ρ/δt² G_c·δ, the
// operator stays, and each evaluation is one warm-started solve with the solver's setup kept. The
// pressure, and so the wrench, is affine in δ, which makes the fluid's own added-mass estimate an
// exact finite difference (wrench_sensitivity).
//
// The velocity of the step is corrected with the pressure of the last solve (offset δ_k). The next
// step places the body at a pose predicted from the state the coupling converged to, while its
// F_bⁿ is that of this step's placed pose: the volume G_c·δ_k this step's continuity already gave
// the hull is carried to the next step's right-hand side with the opposite sign, so the swept
// volumes over the steps add up to the geometric ones exactly (conservation of the water does not
// depend on it — the VOF fluxes are conservative — but the local continuity does).
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <cmath>

namespace sl {

// δ of s's pose from the placed pose body_: δx = x_s − x_G, δθ the rotation vector of q_s q_Gᵀ.
Vec6 FreeSurfaceFlow::offset_of(const RigidState& s) const {
  Vec6 d;
  d.head<3>() = s.x - body_.x;
  const Eigen::AngleAxisd r(s.q * body_.q.conjugate());
  double a = r.angle();
  Vec3 axis = r.axis();
  if (a > 3.141592653589793) a -= 2.0 * 3.141592653589793;  // the shorter way round
  d.tail<3>() = a * axis;
  if (!(std::abs(a) > 0.0)) d.tail<3>().setZero();
  return d;
}

// A solve of the loop changes b by Δb (the cut cells' ρ/δt² G_c·Δδ) from a pressure that solved
// the previous b: the pressure changes by the response A⁻¹Δb, affine in Δδ, and the solve stops
// when the residual has fallen to kResponseTol |Δb| (the response then accurate to about 0.1 %),
// or to coupling_rel_tol |b| if that is larger. The error of an evaluation so shrinks with the
// iteration's own steps (a fixed 1e-7 |b| would reduce a small change's residual by more orders
// than the iteration can use), and the last one is finished to pressure_tol anyway
// (finish_projection).
namespace {
constexpr double kResponseTol = 1e-3;
}

SolverOptions FreeSurfaceFlow::response_solve_options(double db_norm) const {
  SolverOptions so = coupling_solve_options();
  if (rhs_norm_ > 0.0) so.rel_tol = std::max(so.rel_tol, kResponseTol * db_norm / rhs_norm_);
  return so;
}

// b over the pressure cells for offset d, then the solve warm-started from the last pressure.
void FreeSurfaceFlow::set_offset(const Vec6& d, double dt) {
  const double s = fluid_.rho / (dt * dt);
  const Vec6 change = d - offset_;
  double db2 = 0.0;
  for (const CellNormal& cn : normals_) {
    const double db = s * cn.G.dot(change);
    rhs_[cn.cell] += db;
    if (op_.active[cn.cell]) db2 += db * db;
  }
  offset_ = d;
  coupled_solve(response_solve_options(std::sqrt(db2)));
}

// A warm-started solve of the step's system (operator and setup kept), counted with the step's.
void FreeSurfaceFlow::coupled_solve(const SolverOptions& so) {
  phase(FreeSurfacePhase::Solve);
  const SolveStats ss = solver_->solve(op_, rhs_, s_.p, so);
  ++coupled_solves_;
  coupled_iterations_ += ss.iterations;
  st_.pressure.iterations += ss.iterations;
  st_.pressure.residual = ss.residual;
  st_.pressure.converged = st_.pressure.converged && ss.converged;
}

// The volumes the last step's offset gave the hull in its continuity, taken back from this one's.
void FreeSurfaceFlow::add_carried_volume(double dt) {
  if (carried_.empty()) return;
  const double s = fluid_.rho / (dt * dt);
  for (const auto& [c, vol] : carried_)
    if (op_.active[c]) rhs_[c] -= s * vol;
}

SolverOptions FreeSurfaceFlow::coupling_solve_options() const {
  SolverOptions so = opt_.pressure;
  so.rel_tol = std::max(so.rel_tol, opt_.coupling_rel_tol);
  return so;
}

void FreeSurfaceFlow::solve_pressure(double dt) {
  solve_pressure_system(dt, coupling_solve_options());
  rhs_norm_ = std::sqrt(op_.dot(rhs_, rhs_));
  coupled_solves_ = 1;
  coupled_iterations_ = st_.pressure.iterations;
  offset_.setZero();
  // the wrench at the placed pose and, from the same clip, the generalised normals G_c; its wet
  // polygons serve the step's later wrenches (until finish_projection)
  keep_wrench_polys_ = true;
  collect_normals_ = &normals_;
  wrench0_ = hull_wrench(body_.x, false);
  collect_normals_ = nullptr;
  // Water trapped without a free surface (solve_pockets marked its cells 2 in known_) moves with
  // the hull: its continuity keeps the mean-free b of the placed pose, no offset term (which
  // would make the pocket's system incompatible).
  if (st_.pockets > 0)
    normals_.erase(std::remove_if(normals_.begin(), normals_.end(),
                                  [&](const CellNormal& cn) { return known_[cn.cell] == 2; }),
                   normals_.end());
}

HullWrench FreeSurfaceFlow::pressure_wrench(const RigidState& s) {
  const Vec6 d = offset_of(s);
  if (d == offset_ && d.isZero(0.0)) {
    // the placed pose itself: its wrench, moved to s.x (the same point)
    st_.wrench = wrench0_;
    return wrench0_;
  }
  if (d != offset_) set_offset(d, st_.dt);
  return hull_wrench(s.x, false);
}

namespace {
// The cells a pressure solve can write (PressureSolver: the unknowns; the periodic exchange: the
// ghost layer), in storage order.
template <class F>
void for_each_solved_cell(const Grid& g, const LabelField& active, F&& f) {
  const int ng = Axis::ng;
  for (int k = -ng; k < g.nz() + ng; ++k)
    for (int j = -ng; j < g.ny() + ng; ++j) {
      const bool ghost_row = k < 0 || j < 0 || k >= g.nz() || j >= g.ny();
      for (int i = -ng; i < g.nx() + ng; ++i) {
        const std::size_t c = g.idx(i, j, k);
        if (ghost_row || i < 0 || i >= g.nx() || active[c]) f(c);
      }
    }
}
}  // namespace

// Each column is one solve for the response to a perturbation ε_m of offset component m. The
// pressure is affine in δ, so the column is exact whatever the solve starts from; each starts from
// the pressure p₀ at d0 (its initial residual is the perturbation's Δb_m = ρ/δt² G_{c,m} ε_m plus
// p₀'s own, at most coupling_rel_tol |b|) and stops as the loop's solves do
// (response_solve_options): the column is then accurate to about 0.1 %, ample for the
// quasi-Newton iteration's J (the secant update corrects the rest). After the columns, p₀, the
// offset and the right-hand side of d0 are put back as they were (no solve back to d0). p₀ is
// held only while the columns are solved, and only where a solve writes: the unknowns and the
// ghost layer (the images of a periodic axis), about half of the grid for a canal under air (a
// whole-grid copy was the run's largest temporary, 9 B per cell at the peak).
Mat6 FreeSurfaceFlow::wrench_sensitivity() {
  Mat6 K = Mat6::Zero();
  if (normals_.empty()) return K;
  // The modes the hull surface moves the water in: Σ |G_c,m| > 0 (e.g. in a 2D slice surge, pitch
  // and yaw move none). ε: a tenth of the smallest cell (translation), over the hull's reach
  // (rotation); the response is affine in δ, so ε only sets the round-off.
  double h = 1e300;
  for (int d = 0; d < 3; ++d)
    if (g_.n(d) > 1) for (int i = 0; i < g_.n(d); ++i) h = std::min(h, g_.axis(d).h(i));
  double reach = 0.0;
  for (const auto& v : body_geom_.vertices)
    for (const Vec3& x : v) reach = std::max(reach, x.norm());
  Vec6 mag = Vec6::Zero();
  for (const CellNormal& cn : normals_) mag += cn.G.cwiseAbs();
  const double mref = mag.maxCoeff();
  const Vec6 d0 = offset_;
  const RigidState base = body_;
  auto wrench6 = [](const Wrench& w) {
    Vec6 v;
    v << w.force, w.torque;
    return v;
  };
  auto pose_at = [&](const Vec6& d) {
    RigidState s = base;
    s.x += d.head<3>();
    const Vec3 r = d.tail<3>();
    if (r.norm() > 0.0) s.q = Quat(Eigen::AngleAxisd(r.norm(), r.normalized())) * base.q;
    return s;
  };
  // the wrench at d0 about G at d0: the pressure is that of d0 already (no solve)
  const RigidState s0 = pose_at(d0);
  const HullWrench w0 = pressure_wrench(s0);
  const Wrench& w0w = opt_.pressure_filter ? w0.filtered : w0.raw;
  // what the columns change: p, the cut cells' right-hand side, the offset, the solve's record
  std::vector<double> p0;
  p0.reserve(st_.unknowns + (s_.p.size() - static_cast<std::size_t>(g_.cells())));
  for_each_solved_cell(g_, op_.active, [&](std::size_t c) { p0.push_back(s_.p[c]); });
  auto restore_p0 = [&] {
    std::size_t n = 0;
    for_each_solved_cell(g_, op_.active, [&](std::size_t c) { s_.p[c] = p0[n++]; });
  };
  std::vector<double> rhs0(normals_.size());
  for (std::size_t n = 0; n < normals_.size(); ++n) rhs0[n] = rhs_[normals_[n].cell];
  const double residual0 = st_.pressure.residual;
  const double s = fluid_.rho / (st_.dt * st_.dt);
  for (int m = 0; m < 6; ++m) {
    const double scale = m < 3 ? 1.0 : std::max(reach, h);
    if (!(mag[m] * scale > 1e-12 * mref * std::max(reach, h))) continue;
    const double eps = m < 3 ? 0.1 * h : 0.1 * h / std::max(reach, h);
    Vec6 d = d0;
    d[m] += eps;
    const RigidState sm = pose_at(d);
    // b of d = d0 + ε_m e_m, and |Δb_m| over the unknowns
    double db2 = 0.0;
    for (std::size_t n = 0; n < normals_.size(); ++n) {
      const std::size_t c = normals_[n].cell;
      const double db = s * normals_[n].G[m] * eps;
      rhs_[c] = rhs0[n] + db;
      if (op_.active[c]) db2 += db * db;
    }
    offset_ = d;
    restore_p0();
    coupled_solve(response_solve_options(std::sqrt(db2)));
    const HullWrench wm = hull_wrench(sm.x, false);
    // about the same point for every column: the torque of wm is about sm.x
    Wrench wm0 = opt_.pressure_filter ? wm.filtered : wm.raw;
    wm0.torque += (sm.x - s0.x).cross(wm0.force);
    K.col(m) = (wrench6(wm0) - wrench6(w0w)) / eps;
  }
  // back to d0 as it was, for the caller's iteration
  for (std::size_t n = 0; n < normals_.size(); ++n) rhs_[normals_[n].cell] = rhs0[n];
  restore_p0();
  offset_ = d0;
  st_.pressure.residual = residual0;
  st_.wrench = w0;
  return K;
}

void FreeSurfaceFlow::finish_projection(double dt, const RigidState& s) {
  // the continuity this velocity satisfies has the open volume V_c F_bⁿ⁺¹ − G_c·δ − carried
  extra_map_.clear();
  for (const auto& [c, vol] : carried_) extra_map_[c] += vol;
  for (const CellNormal& cn : normals_) extra_map_[cn.cell] -= cn.G.dot(offset_);
  carried_.clear();
  for (const CellNormal& cn : normals_) carried_.push_back({cn.cell, cn.G.dot(offset_)});
  // the last evaluation's pressure finished to the solver's tolerance (warm-started: a few
  // iterations from the coupling tolerance's residual)
  if (coupling_solve_options().rel_tol > opt_.pressure.rel_tol) coupled_solve(opt_.pressure);
  const RigidState placed = body_;
  body_.v = s.v;  // the closed faces' velocity (set_body_face_velocities), about the placed G
  body_.omega = s.omega;
  correct_and_extrapolate(dt);
  body_ = placed;
  body_.v = s.v;
  body_.omega = s.omega;
  if (opt_.pressure_filter) hull_wrench(s.x, true);  // the filter's history: once per step
  keep_wrench_polys_ = false;
  extra_map_.clear();
}

}  // namespace sl
