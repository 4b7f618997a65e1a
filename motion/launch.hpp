// The launch model (thesis chapter 2 and 3.1): a rigid vessel on a sleigh slides down the slipway
// (phase 1), tilts over the quay edge (phase 2, (2.25)–(2.27) with N from (2.43)) and moves freely
// (phase 3, 6-DOF), under gravity, the quay's normal force and friction, wind (2.53)–(2.62) and a
// hydrodynamic wrench supplied from outside; transitions and safety events are recorded.
#pragma once
#include "geometry/archive.hpp"
#include "geometry/canal.hpp"
#include "geometry/hull.hpp"
#include "geometry/rigid.hpp"
#include "motion/body.hpp"
#include "motion/cash_karp.hpp"
#include "motion/coupling.hpp"
#include "motion/phase2_tilt.hpp"
#include "motion/thesis_frame.hpp"
#include "motion/wind.hpp"
#include <functional>
#include <string>
#include <vector>

namespace sl::motion {

using WrenchFn = std::function<Wrench(const RigidState&)>;

enum class LaunchPhase { slide = 1, tilt = 2, free = 3 };

// Position update of the coupled step (thesis 5.4 C): the thesis moves the body with the old
// velocity over the step; `linear` integrates ẋ = v(t), q̇ = ½ω(t)q with v, ω linear from the old to
// the new velocity (Cash–Karp, step doubling), i.e. it uses the new velocity as well.
// `new_velocity` integrates them with the new velocity over the whole step (semi-implicit Euler in
// x, Cash–Karp on q): the hull then sweeps the water with the velocity it ends the step with, so
// the fluid's boundary velocity and the body's agree at tⁿ⁺¹. With `linear` the fluid sees the mean
// of the old and the new velocity, which leaves a mode V ∝ λⁿ, λ = −m_a/(2m + m_a), that a light
// body (m_a ≫ m) barely damps; with `new_velocity` λ = 0 and the scheme stays symplectic (bounded
// energy error, period error O((ω δt)²)). The coupled model uses it.
enum class PositionUpdate { old_velocity, linear, new_velocity };

struct SleighParams {
  double b_s = 0.47;       // m, width of the sleigh (across the canal)
  double h_s = 0.032;      // m, h_s⁰: sleigh height under G (Appendix A gives Z0 = KG + h_s)
  double offset_y = 0.0;   // m, sleigh centre relative to the hull's centreline (+ toward water)
};

struct LaunchParams {
  BodyProperties body;            // mass and inertia about G
  double KG = 0.162;              // m, h_cg: G above the keel (sleigh contact along the body axis)
  double JG = 0.0;                // m, G's offset from the hull centreline (+ toward the water)
  SleighParams sleigh;
  double alpha = 0.0699;          // rad, slipway slope (Appendix A: atan(h_lk / b_lk))
  QuayEdge edge;                  // the edge tilted over (internal frame; canal: y = 0, z = 0)
  double beta = 0.0;              // rad, initial heel (thesis: φ_G(0) = β; ω = α − β)
  double x0 = 0.0;                // m, initial x_G
  double y0 = 0.0;                // m, initial y_G in the thesis frame (relative to the edge)
  double V = 0.6;                 // m/s, sleigh velocity along the slope at t = 0
  bool constant_slide_velocity = true;  // thesis: V constant in phase 1; false: from the forces
  double mu_slide = 0.0;          // friction on the slipway (phase 1, forces option)
  double mu_M = 0.0;              // friction while tilting (phase 2), thesis 4.6: 0 … 0.14
  WindParams wind;
  double z_water = -0.006;        // m, still water level (case 2a: h_w − h_lc)
  double gravity = 9.81;          // m/s²
  double capsize_angle = 1.5707963267948966;  // rad, |φ_G| beyond this = capsize (terminal)
  double heel_limit = 1.5707963267948966;     // rad, |φ_G| beyond this = a risk event (not terminal)
  bool stop_on_contact = true;    // quay re-contact / keel on bottom end the run
  bool project_constraint = true; // phase 2: project onto (2.38) after every step
  // The contact of the sleigh with the quay edge is unilateral: N <= 0 (2.43) ends the tilt, and
  // a free motion that carries the sleigh back into the edge (the edge above the sleigh bottom,
  // (2.38) violated toward the hull, while the sleigh's end is not yet past the edge) puts it back
  // on the edge and resumes the tilt. Off: the thesis' phases, 3 never returns to 2.
  bool regain_contact = true;
  // Plane motion (a 2D run: the flow is a slab of the hull's section): the free phase keeps the
  // body in the yz plane, with x, v_x, ω_y and ω_z at their initial values (zero), as the slide
  // and the tilt do. The slab's loads along x and about y and z are round-off, but nothing
  // restores those degrees of freedom: in the 2D draft test they grew from 1e-16 to a surge of
  // 0.3 m and a pitch of 0.16 rad between t = 12 and 14 s until the hull hit the tank's bottom.
  bool planar = false;
  // Start in phase 3 from `free_start` instead of on the slipway (e.g. the thesis' draft test 4.1).
  bool start_free = false;
  RigidState free_start;
  // integration (explicit mode: full state by Cash–Karp with step doubling)
  AdaptiveOptions rk;             // tolerances (state units) for the explicit mode
  double dt0 = 1e-3;              // s, first step
  double dt_max = 2e-3;           // s, largest step (event resolution)
  double event_time_tol = 1e-9;   // s, bisection tolerance of phase transitions
  // coupled mode (fluid): velocity iteration (3.7)/Aitken/quasi-simultaneous + CK positions
  CouplingOptions coupling;
  PositionUpdate position_update = PositionUpdate::linear;
};

struct LaunchSample {
  double t = 0.0;                 // s
  LaunchPhase phase = LaunchPhase::slide;
  RigidState state;               // internal frame
  double y_G = 0.0, z_G = 0.0, phi_G = 0.0;  // thesis frame (z down, φ toward water)
  double N = 0.0, W = 0.0;        // normal force and friction on the sleigh, N
  Wrench hydro, wind;             // about G, internal frame
  int iterations = 0;             // coupling iterations (coupled mode) or RK evaluations
  double dt = 0.0;                // s, step that led here
  Vec3 left_chine = Vec3::Zero(), right_chine = Vec3::Zero();  // internal frame
  // With a canal (m; 1e300 without): the keel's height above the canal bottom under it (the
  // least over the hull's vertices above the canal's bed, where the profile is under the still
  // water, of z − bottom_z(y): its lowest point, heeled or not; 1e300 while no vertex is over the
  // water), and
  // the quay-side chine's distance to the canal's profile (Canal::signed_distance: < 0 once it
  // is inside the quay).
  double keel_clearance = 1e300, chine_clearance = 1e300;
};

// The extrema of a launch's samples so far, the sample part of its end-of-run summary
// (LaunchSummary), kept up to date as the samples are recorded: a run that releases its samples
// once written (Launch::release_samples) still summarises all of them.
struct SampleExtremes {
  double max_heel = 0.0, min_heel = 0.0;       // rad, thesis sign, every phase (from 0)
  double t_max_heel = 0.0, t_min_heel = 0.0;   // s
  int phase_max_heel = 1, phase_min_heel = 1;  // the phase they occur in
  double max_y_G = 0.0;                        // m
  // Phase 3 only: the quay-side chine's least y (thesis frame), the least keel and chine
  // clearances (LaunchSample) and when; 1e300 / -1 until phase 3 (or without a canal).
  double min_left_chine_y = 1e300;
  double min_keel_clearance = 1e300, t_min_keel_clearance = -1.0;
  double min_chine_clearance = 1e300, t_min_chine_clearance = -1.0;
  void add(const LaunchSample& x, const QuayEdge& edge);
};

enum class EventKind {
  slide_to_tilt,   // CoG past the quay edge: phase 1 → 2
  contact_lost,    // N <= 0 or the sleigh's end past the edge: phase 2 → 3
  quay_contact,    // hull touches the launching quay again (failed launch)
  bottom_contact,  // hull (keel) touches the canal bottom (or an underwater talus)
  far_contact,     // hull touches the opposite quay / another wall of the canal
  heel_extremum,   // dφ_G/dt changes sign (phases 2 and 3) and φ_G then swings kExtremumSwing back
  capsize,         // |φ_G| > capsize_angle
  water_entry,     // hull first touches the water
  heel_limit,      // |φ_G| first exceeds heel_limit (a risk; the run goes on)
  contact_regained // the sleigh back on the quay edge: phase 3 → 2 (LaunchParams::regain_contact)
};
const char* event_name(EventKind k);
// The swing back a heel turning point needs to be an extremum (rad, 0.06°): far below any heel
// the launch cares about, far above the wiggles of a flat crest (1e-6-3e-4 rad on 2a coupled).
inline constexpr double kExtremumSwing = 1e-3;
// The events that make a launch fail: quay re-contact, far-side or bottom contact, capsize,
// heel beyond the limit.
bool is_risk(EventKind k);

struct LaunchEvent {
  double t = 0.0;
  EventKind kind = EventKind::slide_to_tilt;
  std::string description;
  // water_entry: z of the hull's lowest point (m, internal frame); contact_lost: N of the last
  // sample in contact (N); contact_regained: how far the edge rose above the sleigh bottom (m);
  // heel_extremum, heel_limit, capsize: the heel (rad); contacts: the overlap volume (m³);
  // slide_to_tilt: 0. The description says which.
  double value = 0.0;
};

class Launch {
 public:
  // hydro: the hydrodynamic wrench (e.g. HydrostaticWrench) evaluated at any state (explicit mode).
  // canal (optional): used for the quay/bottom contact events. hull and canal must outlive this.
  Launch(const LaunchParams& p, const geo::Hull& hull, WrenchFn hydro,
         const geo::Canal* canal = nullptr);

  // One adaptive explicit step (Cash–Karp, step doubling; hydro at every stage). Returns false
  // once the run has ended (terminal event).
  bool step();
  // One coupled step of size dt with `fluid` re-evaluated inside the velocity iteration (the app's
  // time loop with the Navier–Stokes solver). Returns false once the run has ended.
  //
  // With the flow (app/model_coupled.cpp) the step is split in two: predict_coupled(dt) makes the
  // phase transitions that hold at tⁿ and returns the state the body reaches over dt with the last
  // fluid wrench (explicit Euler velocity, positions by advance_pose) — where the fluid places the
  // hull for the step; step_coupled(dt, fluid, dW) then iterates the velocity from that same
  // predictor. dW (optional): ∂W/∂δ, the fluid wrench's response to an offset δ = (δx, δθ) of the
  // pose from the predicted one (6×6, internal frame). With it and numerics.coupling =
  // "quasi-simultaneous" the iteration is Newton-like on (3.7) in every phase: the fixed-point map
  // G(V) = Vⁿ + δt a(W(V)) is preconditioned by (I − J)⁻¹, J = δt ∂a/∂W · dW · ∂δ/∂V the
  // estimated ∂G/∂V (the added mass moved to the left-hand side), and Aitken relaxes the rest.
  // refresh_dW (optional): re-estimates dW at the current iterate when the iteration is slow.
  bool step_coupled(double dt, const WrenchFn& fluid, const Mat6* dW = nullptr,
                    const std::function<Mat6()>& refresh_dW = {});
  RigidState predict_coupled(double dt);
  // The last coupled step's iteration report.
  const CouplingReport& coupling_report() const { return last_coupling_; }
  // Explicit steps until t_end, a terminal event, or `stop` returning true (polled every step,
  // e.g. for a signal).
  void run(double t_end, const std::function<bool()>& stop = {});

  double time() const { return t_; }
  LaunchPhase phase() const { return phase_; }
  const RigidState& state() const { return s_; }
  bool finished() const { return finished_; }
  // Non-empty when the integrator failed (a step that could not meet the tolerance at the
  // smallest δt, or non-finite values): the run has ended and this says why.
  const std::string& failure() const { return failure_; }
  // The samples recorded and not yet released: the start and one per accepted step, of which
  // samples()[i] is sample number first_sample() + i. Never empty once constructed.
  const std::vector<LaunchSample>& samples() const { return samples_; }
  std::size_t first_sample() const { return released_; }
  std::size_t sample_count() const { return released_ + samples_.size(); }
  // Drops every sample but the last (which the next step's events compare against): a run that
  // has written them out keeps its memory and checkpoints from growing with its steps. The
  // extrema go on covering every sample.
  void release_samples();
  const SampleExtremes& extremes() const { return extremes_; }
  const std::vector<LaunchEvent>& events() const { return events_; }
  const LaunchParams& params() const { return p_; }
  TiltGeometry tilt_geometry() const;
  // The sleigh's quay-side end behind G' along the sleigh bottom (m): the tilt ends when χ (2.36)
  // reaches it (the sleigh's end past the edge), and only before that can the sleigh regain the edge.
  double sleigh_back_length() const;
  // Initial state on the slipway from the parameters.
  static RigidState initial_state(const LaunchParams& p);

  // The state a restart needs (checkpoints): time, pose, phase, step size, event flags, the
  // samples not yet released, their count and extrema, and the events so far, under `prefix`. load() takes it back bitwise into a Launch built
  // from the same parameters, hull and canal.
  void save(Archive& a, const std::string& prefix) const;
  void load(const Archive& a, const std::string& prefix);

  // Accelerations of the current phase at state s with the external (hydro + wind) wrench; N, W out.
  Acceleration accelerate(LaunchPhase ph, const RigidState& s, const Wrench& external, double* N,
                          double* W) const;

 private:
  Wrench wind_at(LaunchPhase ph, const RigidState& s) const;
  OdeVec rhs(LaunchPhase ph, const OdeVec& y) const;
  void enforce_phase(LaunchPhase ph, RigidState& s) const;
  double transition_function(LaunchPhase ph, const RigidState& s, double* which) const;
  void record(double dt, int iterations, const Wrench* hydro);
  void check_events(const LaunchSample& prev);
  void enter_phase(LaunchPhase ph, double t, const std::string& why, double value);
  // Out of `from` once its transition function is >= 0: 1 -> 2 when the CoG passes the edge,
  // 2 -> 3 when N <= 0 (which = 1) or the sleigh's end passes it; n_last, N of the last sample in
  // contact, is the contact_lost event's value.
  void leave_phase(LaunchPhase from, double which, double n_last);
  bool regain_contact();  // phase 3 → 2 if the sleigh is back on the edge (LaunchParams::regain_contact)
  RigidState advance_pose(const RigidState& sn, const Vec6& Vn, const Vec6& V, double dt) const;
  void enter_pending_phases();
  Vec6 predicted_velocity(double dt) const;
  CouplingReport last_coupling_;

  LaunchParams p_;
  const geo::Hull* hull_;
  WrenchFn hydro_;
  const geo::Canal* canal_;
  std::vector<Vec3> hull_vertices_;  // hull_->body_vertices() (body frame), for the keel clearance
  RigidState s_;
  LaunchPhase phase_ = LaunchPhase::slide;
  double t_ = 0.0, dt_next_;
  double qs_scale_ = 1.0;  // last fitted added-mass scale (quasi-simultaneous coupling)
  // The coupled mode's transition function at the last step start (and when), to date a
  // transition between two starts (enter_pending_phases); 1 (no bracket) after a transition.
  double g_last_ = 1.0, t_g_last_ = 0.0;
  // A heel turning point (ω_x through zero) becomes a heel_extremum event once the heel has moved
  // kExtremumSwing away from it: the wiggles of a flat crest (round-off in a coupled run's roll,
  // 1e-6-3e-4 rad) are no extrema. The pending one: its time, heel, +1 maximum / −1 minimum / 0.
  double ext_t_ = 0.0, ext_phi_ = 0.0;
  int ext_kind_ = 0;
  void turning_point(double t, double phi, int kind);
  void confirm_extremum();
  void push_event(LaunchEvent e);  // in time order (a confirmed extremum may be older than the last event)
  bool finished_ = false, wet_ = false;
  bool quay_contact_ = false, bottom_contact_ = false, far_contact_ = false, heel_limit_ = false;
  std::vector<LaunchSample> samples_;
  std::size_t released_ = 0;  // samples dropped by release_samples
  SampleExtremes extremes_;
  std::vector<LaunchEvent> events_;
  std::string failure_;
};

}  // namespace sl::motion
