// The launch: phases 1–3 of thesis chapter 2 ((2.23)–(2.33), N of 2.2 and (2.43)), transitions
// (CoG past the edge; N <= 0 or the sleigh's end past the edge) located by bisection, events, and
// two integrators: explicit Cash–Karp with step doubling on the full state (3.1.1), or the coupled
// step — velocities by (3.7)/Aitken/quasi-simultaneous, positions by Cash–Karp with v(t) (5.4 C).
#include "motion/launch.hpp"
#include "motion/phase1_slide.hpp"
#include "motion/phase3_free.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sl::motion {

const char* event_name(EventKind k) {
  switch (k) {
    case EventKind::slide_to_tilt: return "slide_to_tilt";
    case EventKind::contact_lost: return "contact_lost";
    case EventKind::contact_regained: return "contact_regained";
    case EventKind::quay_contact: return "quay_contact";
    case EventKind::bottom_contact: return "bottom_contact";
    case EventKind::far_contact: return "far_contact";
    case EventKind::heel_extremum: return "heel_extremum";
    case EventKind::capsize: return "capsize";
    case EventKind::water_entry: return "water_entry";
    case EventKind::heel_limit: return "heel_limit";
  }
  return "unknown";
}

bool is_risk(EventKind k) {
  return k == EventKind::quay_contact || k == EventKind::far_contact || k == EventKind::bottom_contact ||
         k == EventKind::capsize || k == EventKind::heel_limit;
}

Launch::Launch(const LaunchParams& p, const geo::Hull& hull, WrenchFn hydro, const geo::Canal* canal)
    : p_(p), hull_(&hull), hydro_(std::move(hydro)), canal_(canal),
      hull_vertices_(canal ? hull.body_vertices() : std::vector<Vec3>{}), dt_next_(p.dt0) {
  if (p_.rk.weights.size() == 0) p_.rk.weights = default_state_weights();
  p_.rk.dt_max = std::min(p_.rk.dt_max, p_.dt_max);
  s_ = initial_state(p_);
  if (p_.start_free) {
    s_ = p_.free_start;
    phase_ = LaunchPhase::free;
  }
  record(0.0, 0, nullptr);
}

TiltGeometry Launch::tilt_geometry() const {
  return {p_.alpha, p_.beta, p_.KG + p_.sleigh.h_s, p_.mu_M};
}

RigidState Launch::initial_state(const LaunchParams& p) {
  const TiltGeometry g{p.alpha, p.beta, p.KG + p.sleigh.h_s, p.mu_M};
  PlanarState ps;
  ps.y = p.y0;
  ps.phi = p.beta;
  ps.z = 0.0;
  ps.z -= tilt_constraint(g, ps);  // on the slope: (2.38) with κ = α
  ps.yd = p.V * std::cos(p.alpha);
  ps.zd = p.V * std::sin(p.alpha);
  return from_thesis(ps, p.edge, p.x0);
}

Wrench Launch::wind_at(LaunchPhase ph, const RigidState& s) const {
  if (p_.wind.speed == 0.0) return {};
  if (ph != LaunchPhase::free && !p_.wind.on_quay) return {};
  return wind_load(*hull_, s, p_.z_water, p_.wind).wrench;
}

Acceleration Launch::accelerate(LaunchPhase ph, const RigidState& s, const Wrench& external,
                                double* N, double* W) const {
  Acceleration a;
  double n = 0.0, w = 0.0;
  const double m = p_.body.mass;
  switch (ph) {
    case LaunchPhase::slide: {
      const SlideSolution sol = solve_slide(p_.alpha, m, p_.gravity, to_thesis(external), p_.mu_slide,
                                            p_.constant_slide_velocity);
      n = sol.N;
      w = sol.W;
      a.v_dot = sol.s_ddot * Vec3(0.0, std::cos(p_.alpha), -std::sin(p_.alpha));
      break;
    }
    case LaunchPhase::tilt: {
      const double I_x = p_.body.inertia_world(s.q)(0, 0);
      const TiltSolution sol = solve_tilt(tilt_geometry(), m, I_x, p_.gravity, to_thesis(s, p_.edge),
                                          to_thesis(external));
      n = sol.N;
      w = sol.W;
      a.v_dot = Vec3(0.0, sol.ydd, -sol.zdd);
      a.omega_dot = Vec3(-sol.phidd, 0.0, 0.0);
      break;
    }
    case LaunchPhase::free:
      a = free_acceleration(p_.body, s, external, Vec3(0.0, 0.0, -p_.gravity));
      if (p_.planar) {  // the yz plane motion of a 2D run: surge, pitch and yaw stay at rest
        a.v_dot.x() = 0.0;
        a.omega_dot.y() = 0.0;
        a.omega_dot.z() = 0.0;
      }
      break;
  }
  if (N) *N = n;
  if (W) *W = w;
  return a;
}

void Launch::enforce_phase(LaunchPhase ph, RigidState& s) const {
  if (ph == LaunchPhase::free) return;
  PlanarState ps = to_thesis(s, p_.edge);
  if (ph == LaunchPhase::slide) {
    ps.phi = p_.beta;
    ps.phid = 0.0;
    project_tilt(tilt_geometry(), ps);  // on the slope plane through the edge
  } else if (p_.project_constraint) {
    project_tilt(tilt_geometry(), ps);
  }
  s = from_thesis(ps, p_.edge, p_.x0);
}

OdeVec Launch::rhs(LaunchPhase ph, const OdeVec& y) const {
  const RigidState s = unpack_state(y);
  const Wrench ext = hydro_(s) + wind_at(ph, s);
  return state_derivative(s, accelerate(ph, s, ext, nullptr, nullptr));
}

double Launch::transition_function(LaunchPhase ph, const RigidState& s, double* which) const {
  if (which) *which = 0.0;
  if (ph == LaunchPhase::slide) return to_thesis(s, p_.edge).y;  // CoG past the edge
  if (ph == LaunchPhase::tilt) {
    double N = 0.0;
    accelerate(ph, s, hydro_(s) + wind_at(ph, s), &N, nullptr);
    const PlanarState ps = to_thesis(s, p_.edge);
    const double g_end = tilt_chi(tilt_geometry(), ps) - sleigh_back_length();  // sleigh's end past the edge
    const double g_N = -N / (p_.body.mass * p_.gravity);          // N <= 0
    if (which) *which = g_N >= g_end ? 1.0 : 2.0;
    return std::max(g_N, g_end);
  }
  return -1.0;
}

// Phase 3 → 2 (LaunchParams::regain_contact): the state is put back on the edge, z and ż from
// (2.38) with y, φ and their rates kept (the sleigh's velocity into the edge is lost: an
// inelastic contact), as the tilt's own projection does after every step.
double Launch::sleigh_back_length() const {
  return (0.5 * p_.sleigh.b_s + p_.JG - p_.sleigh.offset_y) / std::cos(p_.alpha - p_.beta);
}

bool Launch::regain_contact() {
  if (!p_.regain_contact || phase_ != LaunchPhase::free || p_.start_free) return false;
  const TiltGeometry tg = tilt_geometry();
  PlanarState ps = to_thesis(s_, p_.edge);
  const double depth = tilt_constraint(tg, ps);  // > 0: the edge above the sleigh bottom (thesis z down)
  if (!(depth > 0.0) || !(tilt_chi(tg, ps) - sleigh_back_length() < 0.0)) return false;
  project_tilt(tg, ps);
  s_ = from_thesis(ps, p_.edge, p_.x0);
  enter_phase(LaunchPhase::tilt, t_, "sleigh back on the quay edge", depth);
  g_last_ = 1.0;  // no bracket from the phase left
  return true;
}

void Launch::enter_phase(LaunchPhase ph, double t, const std::string& why, double value) {
  LaunchEvent e;
  e.t = t;
  e.kind = ph == LaunchPhase::tilt ? (phase_ == LaunchPhase::free ? EventKind::contact_regained : EventKind::slide_to_tilt)
                                    : EventKind::contact_lost;
  // the description states what the value is (the output's events/value refers to it)
  char buf[96];
  if (e.kind == EventKind::contact_lost)
    std::snprintf(buf, sizeof buf, " (value: N = %.4g N at the last sample in contact)", value);
  else if (e.kind == EventKind::contact_regained)
    std::snprintf(buf, sizeof buf, " (value: the edge %.4g m above the sleigh bottom)", value);
  else
    buf[0] = '\0';
  e.description = why + buf;
  e.value = value;
  events_.push_back(e);
  phase_ = ph;
}

void Launch::leave_phase(LaunchPhase from, double which, double n_last) {
  if (from == LaunchPhase::slide) enter_phase(LaunchPhase::tilt, t_, "CoG past the quay edge", 0.0);
  else enter_phase(LaunchPhase::free, t_, which == 1.0 ? "N <= 0" : "sleigh's end past the edge", n_last);
}

void Launch::record(double dt, int iterations, const Wrench* hydro) {
  LaunchSample smp;
  smp.t = t_;
  smp.phase = phase_;
  smp.state = s_;
  const PlanarState ps = to_thesis(s_, p_.edge);
  smp.y_G = ps.y;
  smp.z_G = ps.z;
  smp.phi_G = ps.phi;
  smp.hydro = hydro ? *hydro : hydro_(s_);
  smp.wind = wind_at(phase_, s_);
  accelerate(phase_, s_, smp.hydro + smp.wind, &smp.N, &smp.W);
  smp.iterations = iterations;
  smp.dt = dt;
  const Mat3 R = s_.q.toRotationMatrix();
  smp.left_chine = s_.x + R * hull_->left_chine();
  smp.right_chine = s_.x + R * hull_->right_chine();
  if (canal_) {
    // the keel's clearance over the canal's bed: the vertices above a part of the profile under
    // the still water (bottom and taluses); a vertex over a quay is the chine clearance's business
    for (const Vec3& k : hull_vertices_) {
      const Vec3 w = s_.x + R * k;
      const double zb = canal_->bottom_z(w.y());
      if (zb < canal_->water_level()) smp.keel_clearance = std::min(smp.keel_clearance, w.z() - zb);
    }
    smp.chine_clearance = canal_->signed_distance(smp.left_chine);
  }
  extremes_.add(smp, p_.edge);
  samples_.push_back(smp);
}

void SampleExtremes::add(const LaunchSample& x, const QuayEdge& edge) {
  if (x.phi_G > max_heel) {
    max_heel = x.phi_G;
    t_max_heel = x.t;
    phase_max_heel = static_cast<int>(x.phase);
  }
  if (x.phi_G < min_heel) {
    min_heel = x.phi_G;
    t_min_heel = x.t;
    phase_min_heel = static_cast<int>(x.phase);
  }
  max_y_G = std::max(max_y_G, x.y_G);
  if (x.phase != LaunchPhase::free) return;
  min_left_chine_y = std::min(min_left_chine_y, to_thesis(x.left_chine, edge)[0]);
  if (x.keel_clearance < min_keel_clearance) {
    min_keel_clearance = x.keel_clearance;
    t_min_keel_clearance = x.t;
  }
  if (x.chine_clearance < min_chine_clearance) {
    min_chine_clearance = x.chine_clearance;
    t_min_chine_clearance = x.t;
  }
}

void Launch::release_samples() {
  if (samples_.size() < 2) return;
  released_ += samples_.size() - 1;
  samples_.front() = samples_.back();
  samples_.resize(1);
}

// A turning point of the heel: the pending extremum if there is none; of the pending one's kind,
// it replaces it when beyond it (the higher of two maxima with a wiggle between); of the other
// kind, it is a wiggle unless the heel swung kExtremumSwing back from the pending one, which the
// sample test in check_events has then usually confirmed already.
void Launch::turning_point(double t, double phi, int kind) {
  if (ext_kind_ != 0 && kind != ext_kind_) {
    if (ext_kind_ * (ext_phi_ - phi) < kExtremumSwing) return;  // a wiggle
    confirm_extremum();
  }
  if (ext_kind_ == 0 || kind * (phi - ext_phi_) > 0.0) ext_t_ = t, ext_phi_ = phi, ext_kind_ = kind;
}

void Launch::confirm_extremum() {
  char buf[96];
  std::snprintf(buf, sizeof buf, "heel %s %.4f rad", ext_kind_ > 0 ? "maximum" : "minimum", ext_phi_);
  push_event({ext_t_, EventKind::heel_extremum, buf, ext_phi_});
  ext_kind_ = 0;
}

void Launch::push_event(LaunchEvent e) {
  const auto at = std::upper_bound(events_.begin(), events_.end(), e.t,
                                   [](double t, const LaunchEvent& x) { return t < x.t; });
  events_.insert(at, std::move(e));
}

void Launch::check_events(const LaunchSample& prev) {
  const LaunchSample& cur = samples_.back();
  const Mat3 R = cur.state.q.toRotationMatrix();
  if (!wet_) {
    double zmin = 1e300;
    for (const auto& v : hull_->body_vertices()) zmin = std::min(zmin, (cur.state.x + R * v).z());
    if (zmin < p_.z_water) {
      wet_ = true;
      char buf[96];
      std::snprintf(buf, sizeof buf, "hull touches the water (value: its lowest point at z = %.4g m, internal frame)", zmin);
      events_.push_back({cur.t, EventKind::water_entry, buf, zmin});
    }
  }
  // Heel extrema wherever the heel can change: tilting over the edge (phase 2, where the first
  // and often largest heel occurs) and free motion (phase 3).
  if (cur.phase != LaunchPhase::slide && prev.phase != LaunchPhase::slide) {
    const double pd0 = -prev.state.omega.x(), pd1 = -cur.state.omega.x();
    if ((pd0 > 0.0 && pd1 <= 0.0) || (pd0 < 0.0 && pd1 >= 0.0)) {
      const double tau = pd0 / (pd0 - pd1) * (cur.t - prev.t);
      turning_point(prev.t + tau, prev.phi_G + 0.5 * pd0 * tau, pd0 > 0.0 ? 1 : -1);
    }
    if (ext_kind_ != 0 && ext_kind_ * (ext_phi_ - cur.phi_G) >= kExtremumSwing) confirm_extremum();
  }
  if (!heel_limit_ && std::abs(cur.phi_G) > p_.heel_limit) {
    heel_limit_ = true;
    char buf[128];
    std::snprintf(buf, sizeof buf, "heel %.4f rad beyond the limit %.4f rad", cur.phi_G, p_.heel_limit);
    events_.push_back({cur.t, EventKind::heel_limit, buf, cur.phi_G});
  }
  if (std::abs(cur.phi_G) > p_.capsize_angle) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "capsize: heel %.4f rad beyond the capsize angle", cur.phi_G);
    events_.push_back({cur.t, EventKind::capsize, buf, cur.phi_G});
    finished_ = true;
  }
  if (canal_ && !(quay_contact_ && bottom_contact_ && far_contact_)) {
    // Exact overlap of every hull piece with every canal piece, classified by the overlap's
    // centroid: in the lower half of the water depth = bottom (keel); above it, a wall — the
    // launching quay if on its side of the edge (y <= edge), the opposite side otherwise.
    std::vector<geo::ConvexPiece> hp;
    hull_->pieces_at(cur.state.x, cur.state.q, hp);
    double z_bottom = 1e300;
    for (const auto& pp : canal_->profile()) z_bottom = std::min(z_bottom, pp.z);
    for (const geo::Overlap& o : geo::overlaps(hp, canal_->convex_pieces(), 1e-9 * hull_->volume())) {
      const Vec3& c = o.centroid;
      EventKind k = EventKind::bottom_contact;
      if (c.z() > 0.5 * (z_bottom + p_.z_water))
        k = c.y() <= p_.edge.y ? EventKind::quay_contact : EventKind::far_contact;
      bool& flag = k == EventKind::quay_contact ? quay_contact_
                   : k == EventKind::bottom_contact ? bottom_contact_ : far_contact_;
      if (flag) continue;
      // while on the sleigh (phases 1-2) the hull may legitimately be near the quay: only count
      // the launching quay in phase 3
      if (k == EventKind::quay_contact && cur.phase != LaunchPhase::free) continue;
      flag = true;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s at (%.3f, %.3f, %.3f), overlap %.3g m3",
                    k == EventKind::quay_contact ? "hull touches the launching quay again: failed launch"
                    : k == EventKind::bottom_contact ? "hull touches the canal bottom"
                                                     : "hull touches the opposite side of the canal",
                    c.x(), c.y(), c.z(), o.volume);
      events_.push_back({cur.t, k, buf, o.volume});
      if (p_.stop_on_contact) finished_ = true;
    }
  }
}

bool Launch::step() {
  if (finished_) return false;
  // Transitions that hold already (e.g. the CoG starts at the edge, Appendix A: Y0 = 0).
  for (double which = 0.0; transition_function(phase_, s_, &which) >= 0.0;) {
    leave_phase(phase_, which, samples_.empty() ? 0.0 : samples_.back().N);
  }
  const LaunchPhase ph = phase_;
  const OdeRhs f = [this, ph](double, const OdeVec& y) { return rhs(ph, y); };
  const OdeFixup fix = [](OdeVec& y) { normalise_quaternion(y); };
  const OdeVec y0 = pack_state(s_);
  OdeVec y = y0;
  double t = t_;
  const AdaptiveReport rep = adaptive_step(f, t, y, std::min(dt_next_, p_.dt_max), p_.rk, fix);
  dt_next_ = rep.dt_next;
  if (!(rep.err_norm <= 1.0) || !y.allFinite()) {
    // The step was accepted only because it could not shrink further: the tolerance cannot be
    // met (e.g. numerics.rk_tol below round-off) or the state is not finite. Stop, do not creep.
    char b[200];
    std::snprintf(b, sizeof b,
                  "the Cash-Karp step (3.1.1) failed at t = %.6g s: δt = %.3g s, error %.3g times the tolerance "
                  "(numerics.rk_tol = %.3g)", t_, rep.dt_taken, rep.err_norm, p_.rk.tol_rel);
    failure_ = b;
    finished_ = true;
    return false;
  }
  RigidState s_new = unpack_state(y);
  enforce_phase(ph, s_new);
  const LaunchSample prev = samples_.back();
  double which = 0.0;
  if (ph != LaunchPhase::free && transition_function(ph, s_new, &which) >= 0.0) {
    // locate the transition: bisection on the length of a single Cash–Karp step
    double lo = 0.0, hi = rep.dt_taken;
    RigidState s_hi = s_new;
    while (hi - lo > p_.event_time_tol) {
      const double mid = 0.5 * (lo + hi);
      OdeVec ym = cash_karp_step(f, t_, y0, mid).y5;
      normalise_quaternion(ym);
      RigidState sm = unpack_state(ym);
      enforce_phase(ph, sm);
      double w2 = 0.0;
      if (transition_function(ph, sm, &w2) >= 0.0) {
        hi = mid;
        s_hi = sm;
        which = w2;
      } else {
        lo = mid;
      }
    }
    s_ = s_hi;
    t_ += hi;
    record(hi, rep.evaluations, nullptr);
    leave_phase(ph, which, prev.N);
  } else {
    s_ = s_new;
    t_ = t;
    regain_contact();  // phase 3 only
    record(rep.dt_taken, rep.evaluations, nullptr);
  }
  check_events(prev);
  return !finished_;
}

void Launch::run(double t_end, const std::function<bool()>& stop) {
  while (!finished_ && t_ < t_end - 1e-12) {
    dt_next_ = std::min(dt_next_, t_end - t_);
    step();
    if (stop && stop()) return;
  }
}

RigidState Launch::advance_pose(const RigidState& sn, const Vec6& Vn, const Vec6& V, double dt) const {
  RigidState s = sn;
  if (p_.position_update == PositionUpdate::old_velocity) {
    s.x = sn.x + dt * Vn.head<3>();
    const Vec3 w = Vn.tail<3>();
    const double a = w.norm() * dt;
    if (a > 0.0) s.q = (Quat(Eigen::AngleAxisd(a, w.normalized())) * sn.q).normalized();
    return s;
  }
  // ẋ = v(τ), q̇ = ½ ω(τ) q with v, ω linear in τ from Vⁿ to V: Cash–Karp with step doubling.
  const OdeRhs f = [&](double tau, const OdeVec& y) {
    const double th = p_.position_update == PositionUpdate::new_velocity ? 1.0 : tau / dt;
    const Vec6 Vt = (1.0 - th) * Vn + th * V;
    OdeVec d(7);
    d.head<3>() = Vt.head<3>();
    const Quat q(y[3], y[4], y[5], y[6]);
    const Quat qd = quaternion_rate(q, Vt.tail<3>());
    d[3] = qd.w();
    d[4] = qd.x();
    d[5] = qd.y();
    d[6] = qd.z();
    return d;
  };
  OdeVec y(7);
  y.head<3>() = sn.x;
  y[3] = sn.q.w();
  y[4] = sn.q.x();
  y[5] = sn.q.y();
  y[6] = sn.q.z();
  AdaptiveOptions o = p_.rk;
  o.weights = OdeVec();
  o.dt_max = dt;
  integrate_adaptive(f, 0.0, dt, y, dt, o, [](OdeVec& v) {
    const double n = v.segment<4>(3).norm();
    v.segment<4>(3) /= n;
  });
  s.x = y.head<3>();
  s.q = Quat(y[3], y[4], y[5], y[6]).normalized();
  return s;
}

void Launch::enter_pending_phases() {
  double which = 0.0, g = transition_function(phase_, s_, &which);
  for (; g >= 0.0; g = transition_function(phase_, s_, &which)) {
    // Dated where the transition function, evaluated at the step starts with the wrench of
    // each, crosses zero between the last start and this one (not quantised to the step).
    const bool bracket = g_last_ < 0.0 && t_g_last_ < t_ && phase_ != LaunchPhase::free;
    const double t_cross = bracket ? t_g_last_ + (t_ - t_g_last_) * (-g_last_) / (g - g_last_) : t_;
    leave_phase(phase_, which, samples_.empty() ? 0.0 : samples_.back().N);
    events_.back().t = t_cross;
    g_last_ = 1.0;  // no bracket into the next phase
  }
  if (phase_ != LaunchPhase::free) {  // g: the function of the phase entered last, < 0
    g_last_ = g;
    t_g_last_ = t_;
  }
}

// The predictor of the coupled step: explicit Euler with the last fluid wrench.
Vec6 Launch::predicted_velocity(double dt) const {
  const RigidState& sn = s_;
  Vec6 V = velocity6(sn);
  const Acceleration a0 = accelerate(phase_, sn, samples_.back().hydro + wind_at(phase_, sn), nullptr, nullptr);
  V.head<3>() += dt * a0.v_dot;
  V.tail<3>() += dt * a0.omega_dot;
  return V;
}

RigidState Launch::predict_coupled(double dt) {
  if (!finished_) enter_pending_phases();
  const Vec6 V = predicted_velocity(dt);
  RigidState st = advance_pose(s_, velocity6(s_), V, dt);
  set_velocity6(st, V);
  enforce_phase(phase_, st);
  return st;
}

bool Launch::step_coupled(double dt, const WrenchFn& fluid, const Mat6* dW, const std::function<Mat6()>& refresh_dW) {
  if (finished_) return false;
  enter_pending_phases();
  const LaunchPhase ph = phase_;
  const RigidState sn = s_;
  const Vec6 Vn = velocity6(sn);
  auto state_of = [&](const Vec6& V) {
    RigidState st = advance_pose(sn, Vn, V, dt);
    set_velocity6(st, V);
    enforce_phase(ph, st);
    return st;
  };
  const LaunchSample prev = samples_.back();
  // The transition function at tⁿ (phases 1-2; enter_pending_phases just evaluated it at sn): a
  // transition the step crosses is entered at tⁿ⁺¹, but its event is dated where the function
  // crosses zero, linearly within the step, so that the reported time is not quantised to the
  // step (O(δt²) instead of O(δt)).
  const double g_start = ph != LaunchPhase::free ? g_last_ : 0.0;
  Vec6 V = predicted_velocity(dt);
  Wrench last_fluid = prev.hydro;
  CouplingReport rep;
  auto G = [&](const Vec6& v) -> Vec6 {
    RigidState st = state_of(v);
    last_fluid = fluid(st);
    const Acceleration a = accelerate(ph, st, last_fluid + wind_at(ph, st), nullptr, nullptr);
    Vec6 g6;
    g6 << a.v_dot, a.omega_dot;
    return Vn + dt * g6;
  };
  if (dW && p_.coupling.method == CouplingMethod::quasi_simultaneous) {
    // J = δt ∂a/∂W · dW · ∂δ/∂V at the predicted state. ∂a/∂W: the phase's accelerations are
    // linear in the external wrench (friction's sign aside), differenced with m g and m g L.
    // ∂δ/∂V: δt with the new velocity, δt/2 with the velocity linear over the step, 0 with the old.
    const RigidState sp = state_of(V);
    const Wrench Wp = prev.hydro + wind_at(ph, sp);
    const Acceleration a0 = accelerate(ph, sp, Wp, nullptr, nullptr);
    const double L = std::max(1e-3, hull_->body_bounds().hi.norm());
    Mat6 dA = Mat6::Zero();
    for (int m = 0; m < 6; ++m) {
      const double eps = p_.body.mass * p_.gravity * (m < 3 ? 1.0 : L);
      Wrench w = Wp;
      if (m < 3) w.force[m] += eps; else w.torque[m - 3] += eps;
      const Acceleration a1 = accelerate(ph, sp, w, nullptr, nullptr);
      dA.col(m).head<3>() = (a1.v_dot - a0.v_dot) / eps;
      dA.col(m).tail<3>() = (a1.omega_dot - a0.omega_dot) / eps;
    }
    const double dpose = p_.position_update == PositionUpdate::linear         ? 0.5 * dt
                         : p_.position_update == PositionUpdate::new_velocity ? dt
                                                                              : 0.0;
    std::function<Mat6()> refresh;
    if (refresh_dW) refresh = [&] { return Mat6(dt * dA * refresh_dW() * dpose); };
    rep = iterate_preconditioned(G, V, dt * dA * (*dW) * dpose, p_.coupling, refresh);
  } else if (ph == LaunchPhase::free && p_.coupling.method == CouplingMethod::quasi_simultaneous) {
    const Mat6 M = p_.body.generalised_mass(sn.q);
    auto Wf = [&](const Vec6& v) {
      last_fluid = fluid(state_of(v));
      return wrench6(last_fluid);
    };
    auto Wb = [&](const Vec6& v) {
      const RigidState st = state_of(v);
      Wrench w = wind_at(ph, st);
      w.force.z() -= p_.body.mass * p_.gravity;
      w.torque -= st.omega.cross(p_.body.inertia_world(st.q) * st.omega);
      return wrench6(w);
    };
    CouplingOptions o = p_.coupling;
    o.initial_scale = qs_scale_;
    rep = couple_velocity(M, Vn, dt, Wf, Wb, V, o);
    if (rep.converged) qs_scale_ = rep.scale;
  } else {
    CouplingOptions o = p_.coupling;
    if (o.method == CouplingMethod::quasi_simultaneous) o.method = CouplingMethod::aitken;
    rep = iterate_fixed_point(G, V, o);
  }
  last_coupling_ = rep;
  s_ = state_of(V);
  t_ += dt;
  regain_contact();  // phase 3 only
  record(dt, rep.iterations, &last_fluid);
  double which = 0.0;
  const double g_end = ph != LaunchPhase::free ? transition_function(ph, s_, &which) : -1.0;
  if (g_end >= 0.0) {
    const double t_cross = g_start < 0.0 ? t_ - dt + dt * (-g_start) / (g_end - g_start) : t_;
    leave_phase(ph, which, prev.N);
    events_.back().t = t_cross;
  }
  check_events(prev);
  return !finished_;
}

}  // namespace sl::motion

namespace sl::motion {

namespace {
constexpr std::size_t kStateDoubles = 13;       // x(3), q(w,x,y,z), v(3), ω(3)
constexpr std::size_t kSampleDoubles = 2 + kStateDoubles + 5 + 12 + 2 + 6 + 2;

void put_state(std::vector<double>& o, const RigidState& s) {
  o.insert(o.end(), {s.x.x(), s.x.y(), s.x.z(), s.q.w(), s.q.x(), s.q.y(), s.q.z(), s.v.x(), s.v.y(), s.v.z(),
                     s.omega.x(), s.omega.y(), s.omega.z()});
}
RigidState get_state(const double* d) {
  RigidState s;
  s.x = Vec3(d[0], d[1], d[2]);
  s.q = Quat(d[3], d[4], d[5], d[6]);
  s.v = Vec3(d[7], d[8], d[9]);
  s.omega = Vec3(d[10], d[11], d[12]);
  return s;
}
}  // namespace

void Launch::save(Archive& a, const std::string& prefix) const {
  std::vector<double> st;
  put_state(st, s_);
  a.num[prefix + "state"] = st;
  a.num[prefix + "scalars"] = {t_, dt_next_, qs_scale_, last_coupling_.omega, last_coupling_.scale, g_last_, t_g_last_,
                               ext_t_, ext_phi_};
  a.ints[prefix + "flags"] = {static_cast<std::int64_t>(phase_), finished_, wet_, quay_contact_, bottom_contact_,
                              far_contact_, heel_limit_, last_coupling_.iterations, last_coupling_.converged,
                              last_coupling_.halvings, ext_kind_};
  a.num[prefix + "coupling_changes"] = last_coupling_.changes;
  a.text[prefix + "failure"] = failure_;
  std::vector<double> smp;
  smp.reserve(samples_.size() * kSampleDoubles);
  for (const LaunchSample& x : samples_) {
    smp.insert(smp.end(), {x.t, static_cast<double>(x.phase)});
    put_state(smp, x.state);
    smp.insert(smp.end(), {x.y_G, x.z_G, x.phi_G, x.N, x.W});
    for (const Wrench* w : {&x.hydro, &x.wind})
      for (int i = 0; i < 3; ++i) smp.push_back(w->force[i]);
    for (const Wrench* w : {&x.hydro, &x.wind})
      for (int i = 0; i < 3; ++i) smp.push_back(w->torque[i]);
    smp.insert(smp.end(), {static_cast<double>(x.iterations), x.dt});
    for (int i = 0; i < 3; ++i) smp.push_back(x.left_chine[i]);
    for (int i = 0; i < 3; ++i) smp.push_back(x.right_chine[i]);
    smp.insert(smp.end(), {x.keel_clearance, x.chine_clearance});
  }
  a.num[prefix + "samples"] = std::move(smp);
  const SampleExtremes& x = extremes_;
  a.num[prefix + "extremes"] = {x.max_heel, x.min_heel, x.t_max_heel, x.t_min_heel, x.max_y_G, x.min_left_chine_y,
                                x.min_keel_clearance, x.t_min_keel_clearance, x.min_chine_clearance,
                                x.t_min_chine_clearance};
  a.ints[prefix + "sample_counts"] = {static_cast<std::int64_t>(released_), x.phase_max_heel, x.phase_min_heel};
  std::vector<double> ev;
  std::string desc;
  for (const LaunchEvent& e : events_) {
    ev.insert(ev.end(), {e.t, static_cast<double>(e.kind), e.value});
    desc += e.description;
    desc += '\n';
  }
  a.num[prefix + "events"] = ev;
  a.text[prefix + "event_descriptions"] = desc;
}

void Launch::load(const Archive& a, const std::string& prefix) {
  const std::vector<double>& st = a.get_num(prefix + "state");
  if (st.size() != kStateDoubles) throw std::runtime_error("checkpoint: launch state of the wrong size");
  s_ = get_state(st.data());
  const std::vector<double>& sc = a.get_num(prefix + "scalars");
  const std::vector<std::int64_t>& fl = a.get_ints(prefix + "flags");
  if (sc.size() != 9 || fl.size() != 11) throw std::runtime_error("checkpoint: launch scalars of the wrong size");
  t_ = sc[0], dt_next_ = sc[1], qs_scale_ = sc[2], last_coupling_.omega = sc[3], last_coupling_.scale = sc[4];
  g_last_ = sc[5], t_g_last_ = sc[6], ext_t_ = sc[7], ext_phi_ = sc[8];
  ext_kind_ = static_cast<int>(fl[10]);
  phase_ = static_cast<LaunchPhase>(fl[0]);
  finished_ = fl[1] != 0, wet_ = fl[2] != 0, quay_contact_ = fl[3] != 0, bottom_contact_ = fl[4] != 0;
  far_contact_ = fl[5] != 0, heel_limit_ = fl[6] != 0;
  last_coupling_.iterations = static_cast<int>(fl[7]);
  last_coupling_.converged = fl[8] != 0;
  last_coupling_.halvings = static_cast<int>(fl[9]);
  last_coupling_.changes = a.get_num(prefix + "coupling_changes");
  failure_ = a.get_text(prefix + "failure");
  const std::vector<double>& smp = a.get_num(prefix + "samples");
  if (smp.size() % kSampleDoubles != 0) throw std::runtime_error("checkpoint: launch samples of the wrong size");
  samples_.clear();
  for (std::size_t o = 0; o < smp.size(); o += kSampleDoubles) {
    const double* d = smp.data() + o;
    LaunchSample x;
    x.t = d[0];
    x.phase = static_cast<LaunchPhase>(static_cast<int>(d[1]));
    x.state = get_state(d + 2);
    d += 2 + kStateDoubles;
    x.y_G = d[0], x.z_G = d[1], x.phi_G = d[2], x.N = d[3], x.W = d[4];
    d += 5;
    for (int i = 0; i < 3; ++i) x.hydro.force[i] = d[i], x.wind.force[i] = d[3 + i];
    d += 6;
    for (int i = 0; i < 3; ++i) x.hydro.torque[i] = d[i], x.wind.torque[i] = d[3 + i];
    d += 6;
    x.iterations = static_cast<int>(d[0]);
    x.dt = d[1];
    d += 2;
    for (int i = 0; i < 3; ++i) x.left_chine[i] = d[i], x.right_chine[i] = d[3 + i];
    d += 6;
    x.keel_clearance = d[0], x.chine_clearance = d[1];
    samples_.push_back(x);
  }
  const std::vector<double>& xe = a.get_num(prefix + "extremes");
  const std::vector<std::int64_t>& sn = a.get_ints(prefix + "sample_counts");
  if (xe.size() != 10 || sn.size() != 3) throw std::runtime_error("checkpoint: launch extrema of the wrong size");
  SampleExtremes& x = extremes_;
  x.max_heel = xe[0], x.min_heel = xe[1], x.t_max_heel = xe[2], x.t_min_heel = xe[3], x.max_y_G = xe[4];
  x.min_left_chine_y = xe[5], x.min_keel_clearance = xe[6], x.t_min_keel_clearance = xe[7];
  x.min_chine_clearance = xe[8], x.t_min_chine_clearance = xe[9];
  released_ = static_cast<std::size_t>(sn[0]);
  x.phase_max_heel = static_cast<int>(sn[1]), x.phase_min_heel = static_cast<int>(sn[2]);
  const std::vector<double>& ev = a.get_num(prefix + "events");
  const std::string& desc = a.get_text(prefix + "event_descriptions");
  events_.clear();
  std::size_t pos = 0;
  for (std::size_t o = 0; o + 3 <= ev.size(); o += 3) {
    const std::size_t nl = desc.find('\n', pos);
    if (nl == std::string::npos) throw std::runtime_error("checkpoint: launch events without their descriptions");
    events_.push_back({ev[o], static_cast<EventKind>(static_cast<int>(ev[o + 1])), desc.substr(pos, nl - pos), ev[o + 2]});
    pos = nl + 1;
  }
}

}  // namespace sl::motion
