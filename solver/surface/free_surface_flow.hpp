// The free-surface flow step (thesis Figure 3.5 with 3.2.1–3.2.3) as a driver of phases, one
// public method each: place the solid (a moving hull: apertures at its pose, swept volume) →
// classify (pressure cells, wet faces) → predict the momentum on the wet faces (3.11) → project:
// pressure Poisson (3.18) over the cells whose centre is in the water, p = p0 at the interface by
// the ghost-fluid Dirichlet form of (3.14) (free-surface condition (2.50) without viscous and
// surface-tension terms, (2.51) implied), the swept-volume source of a moving solid, correction
// (3.17), extrapolation into dry faces → hull wrench (2.46)–(2.47) → VOF advection of F_s (2.52).
// A fixed solid's step(dt) and a moving one's step(dt, body) call them in that order.
#pragma once
#include "geometry/archive.hpp"
#include "geometry/rigid.hpp"
#include "solver/apertures_builder.hpp"
#include "solver/flow/sponge.hpp"
#include "solver/flow/cfl.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/flow/predict.hpp"
#include "solver/flow/project.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "solver/surface/curvature.hpp"
#include "solver/surface/vof.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace sl {

struct FreeSurfaceOptions {
  MomentumOptions momentum{Convection::Upwind, 0.5, true, true};
  std::string pressure_solver = "mgpcg";
  SolverOptions pressure{1e-10, 2000};
  double p0 = 0.0;            // atmospheric pressure at the interface (Pa)
  // Surface tension σ (N/m): the interface pressure is p0 + σκ with the height-function
  // curvature κ (curvature.hpp), and δt obeys the capillary limit √(ρ h³/(2πσ)). 0: off.
  double sigma = 0.0;
  double theta_min = 1e-3;    // lower clamp of the ghost-fluid fraction θ (coefficients <= c_f/θ_min)
  int extrapolation_layers = 2;  // dry faces next to wet ones receive extrapolated velocities
  // Sliver faces of a moving hull (aperture below this, 0 < A < a_min): the continuity of a cut
  // cell the hull is uncovering or covering drives its swept volume through them at any speed.
  // Their velocity is bounded by the largest of the open faces around the hull and the hull's
  // own speed after the projection (the volume they carry, A q, stays small; the VOF is
  // conservative face by face and its bound repair absorbs the difference), so that it neither
  // spreads onto open faces by the extrapolation nor, as uⁿ, carries a false volume when the
  // hull opens the face in the next step. Known slivers are extrapolated from only when no other
  // neighbour is known (extrapolate.cpp). 0: off (static solids).
  double extrapolation_min_aperture = 0.0;
  // Convection in advective form, u·∇u: the flow core's conservative form ∇·(uu) minus u(∇·u).
  // The extrapolated velocities around the water are not divergence-free, and in conservative
  // form that divergence acts as a spurious momentum source at the surface (a runaway surge tip).
  bool advective_form = true;
  VofOptions vof;
  // Damping zones at the domain ends (solver/flow/sponge.hpp): radiated waves leave.
  SpongeZones sponge;
  // Median of p^{n−1}, p^n, p^{n+1} in the cells the hull touches (thesis 3.2.3) for the hull
  // wrench; the raw wrench is recorded beside the filtered one either way.
  bool pressure_filter = false;
  // The hull wrench's pressure model does not use the pressure of cut cells with F_b below this
  // (0: off). A sliver the hull sweeps through in a step must pass its swept volume through faces
  // in proportion to what is left open, and its pressure grows like (ΔF_b/F_b)²: one such cell
  // next to the hull, at MPa while its neighbours are at kPa, kicked the 2D 2a hull by 10–30 kN
  // for one step. Its neighbours' fits leave it out, and the hull surface in it takes the model of
  // its best-connected face-neighbour, as a merged cell does (hull_wrench.cpp).
  double wrench_min_Fb = 0.0;
  // The coupled step's later hull wrenches integrate the wet polygons its first one clipped
  // (hull_wrench.cpp); false clips every wet cell for every wrench (the same results: a check).
  bool reuse_wrench_polygons = true;
  // Relative tolerance of the coupled step's solves inside its coupling loop (the placed pose,
  // each offset, the added-mass estimate's modes), when looser than pressure.rel_tol: the loop
  // needs the wrench to far less than numerics.coupling_tol, and the pressure the velocity is
  // corrected with is finished to pressure.rel_tol (finish_projection). 0: pressure.rel_tol.
  double coupling_rel_tol = 0.0;
  // Cut cells of a moving solid with F_b below this are not pressure unknowns but merged into
  // their best-connected neighbour (assemble.cpp). Off by default: with convex pieces the open
  // part of a cut cell touches its open faces in proportion to its volume, so its swept-volume
  // source over its coupling stays bounded without merging, while merging leaves the merged
  // cell's faces uncorrected and its water to the bound repair.
  double small_cell = 0.0;
};

// A rigid body that moves through the grid: its convex pieces in body coordinates (origin at
// the CoG) with the corners of each (geo::Hull::body_pieces, body_piece_vertices).
struct MovingBody {
  std::vector<geo::ConvexPiece> pieces;
  std::vector<std::vector<Vec3>> vertices;
};

// Pressure force and torque on the wetted hull (thesis (2.46)–(2.47)), internal frame, torque
// about the point given to hull_wrench; `filtered` from the median-filtered pressure (equal to
// `raw` without numerics.pressure_filter).
struct HullWrench {
  Wrench raw, filtered;
  double wetted_area = 0.0;  // m², hull surface in the water
};

// A pressure probe: name and position (m); its pressure is sampled every step (the run's time
// series records it).
struct Probe {
  std::string name;
  Vec3 x = Vec3::Zero();
};

// A probe's pressure over the steps so far (Pa): the last sample and running extrema, sum and
// count (a run keeps these, not the series, so its memory does not grow with its steps).
struct ProbeStats {
  double last = 0.0, min = 0.0, max = 0.0, sum = 0.0;
  long count = 0;
  void add(double p) {
    min = count == 0 ? p : std::min(min, p);
    max = count == 0 ? p : std::max(max, p);
    sum += p;
    last = p;
    ++count;
  }
};

// The phases of a step, in order (Figure 3.5), for the timing breakdown.
enum class FreeSurfacePhase : int {
  Place,        // apertures of the moving solid at its pose
  Labels,       // pressure cells, wet faces, θ, curvature
  Momentum,     // boundary values, predictor ũ (3.11), advective form
  Operator,     // pressure operator with the free-surface Dirichlet terms, right-hand side
  Setup,        // pressure solver setup (multigrid hierarchy, factorisation)
  Solve,        // pressure solve (3.18)
  Correct,      // velocity correction (3.17), divergence check
  Extrapolate,  // velocities of dry faces next to the water, boundary values
  Advect,       // VOF advection and labels
  Wrench,       // hull pressure force and torque
  Diagnostics,  // volume, bounds, probes
  Count
};
const char* free_surface_phase_name(FreeSurfacePhase p);

struct FreeSurfaceStats {
  std::array<double, static_cast<std::size_t>(FreeSurfacePhase::Count)> phase_seconds{};  // wall time per phase
  SolveStats pressure;
  double dt = 0.0;
  double volume = 0.0;         // Σ F_s V after the step (m³)
  double min_Fs = 0.0;         // min F_s after the step
  double max_excess = 0.0;     // max F_s − F_b after the step
  double max_divergence = 0.0; // max |D_h uⁿ⁺¹| over the pressure cells (1/s)
  std::size_t unknowns = 0;    // pressure cells
  std::size_t dirichlet_faces = 0;
  // Moving solid: Σ_c V_c (F_bⁿ⁺¹ − F_bⁿ) (m³, zero for a rigid motion to round-off), cells it
  // uncovered (fresh) and covered (dead) this step, cells re-clipped, pressure pockets (components
  // of the pressure cells without a free-surface face), small cells merged into a neighbour.
  double swept_volume = 0.0;
  double swept_volume_abs = 0.0;  // Σ_c V_c |F_bⁿ⁺¹ − F_bⁿ| (m³): the scale of swept_volume
  int fresh_cells = 0, dead_cells = 0, pockets = 0, merged_cells = 0;
  std::size_t reclipped_cells = 0;
  HullWrench wrench;  // when a body moves (step(dt, body)), about its CoG
  VofStats vof;
  CurvatureStats curvature;  // when σ > 0
};

class FreeSurfaceFlow {
 public:
  // A fixed solid given by its apertures.
  FreeSurfaceFlow(const Grid& g, const Comm& comm, const Apertures& ap, const FlowBoundary& bc, const FluidProps& fluid,
                  const FreeSurfaceOptions& opt);
  // A fixed solid given by its convex pieces: the flow computes and owns their apertures and
  // keeps the pieces (solid_pieces()) for the solid-aware VOF of cut interface cells.
  FreeSurfaceFlow(const Grid& g, const Comm& comm, std::vector<geo::ConvexPiece> solid_pieces, const FlowBoundary& bc,
                  const FluidProps& fluid, const FreeSurfaceOptions& opt);
  // A static solid (canal) and a body moving through it, placed at `start`: the flow owns the
  // aperture builder (the static apertures are cached, only the cells near the body re-clipped).
  FreeSurfaceFlow(const Grid& g, const Comm& comm, std::vector<geo::ConvexPiece> static_pieces, MovingBody body,
                  const RigidState& start, const FlowBoundary& bc, const FluidProps& fluid,
                  const FreeSurfaceOptions& opt);
  // Work storage is lent between members (see the constructor): not copyable.
  FreeSurfaceFlow(const FreeSurfaceFlow&) = delete;
  FreeSurfaceFlow& operator=(const FreeSurfaceFlow&) = delete;

  // After setting vof().Fs (fill_water_*) and optionally the velocity: reconstruct, label, and
  // set the pressure to p0 + hydrostatic below the interface as a warm start.
  void initialise();
  // One step of a fixed solid: classify, predict, project, advect.
  FreeSurfaceStats step(double dt);
  // One step with the body moving to `body` (its state at tⁿ⁺¹): place, classify, predict,
  // project, hull wrench about the CoG, advect. Requires the moving-body constructor.
  FreeSurfaceStats step(double dt, const RigidState& body);

  // The phases, in the order a step calls them (each adds to stats().phase_seconds).
  void place_body(const RigidState& body);  // apertures at the pose, F_bⁿ kept, swept volume
  void classify();                          // pressure cells (fresh cells included), wet faces
  void predict(double dt);                  // ũ on the wet faces (3.11), damping zones
  void project(double dt);                  // (3.18) with the body source, (3.17), extrapolation
  // (2.46)–(2.47) from the new pressure; `commit` advances the pressure filter's history (a
  // coupling iteration's wrench does not)
  HullWrench hull_wrench(const Vec3& about, bool commit = true);
  void advect_surface(double dt);           // F_s (2.52) and labels
  void begin_step(double dt);               // resets the step's stats (called by step)

  // The coupled step (DESIGN.md "The coupled step"; coupled_step.cpp): the body is placed at a
  // predicted pose once per step (place_body, classify, predict as above), then
  //   solve_pressure(dt)         assembles (3.18) at the placed pose and solves it;
  //   pressure_wrench(s)         re-solves for the body at state s: the geometry stays at the
  //                              placed pose, the swept volume of each cut cell is linearised in
  //                              the offset of s's pose from it (V_c ΔF_b − G_c·δ, G_c the hull's
  //                              ∫(n, r × n) dA in the cell); returns the wrench about s.x;
  //   wrench_sensitivity()       ∂W/∂δ of that wrench (6×6, exact: the response is linear in δ),
  //                              from one solve per rigid-body mode the hull can move in;
  //   finish_projection(dt, s)   corrects the velocity with the pressure of the last solve, and
  //                              carries its offset volume G_c·δ into the next step's continuity
  //                              (the next placement starts from the placed, not the offset pose).
  // The extra solves reuse the operator and its solver setup, warm-started.
  void solve_pressure(double dt);
  HullWrench pressure_wrench(const RigidState& s);
  Mat6 wrench_sensitivity();
  void finish_projection(double dt, const RigidState& s);
  // δ = (δx, δθ) of s's pose from the placed pose (translation of G, rotation vector)
  Vec6 offset_of(const RigidState& s) const;
  // Pressure solves and their iterations in the coupled step so far (solve_pressure counts one).
  int coupled_solves() const { return coupled_solves_; }
  long coupled_solve_iterations() const { return coupled_iterations_; }
  const FreeSurfaceStats& stats() const { return st_; }

  // Largest δt with CFL number (3.20) <= cfl for the current velocity (1e300 at rest).
  double cfl_dt(double cfl) const;
  // Largest δt over which a body moving with `body`'s velocities moves no corner by more than
  // `cells` of the smallest cell size (1e300 at rest or without a body).
  double body_dt(const RigidState& body, double cells = 0.5) const;

  bool has_body() const { return builder_ != nullptr; }
  const RigidState& body() const { return body_; }
  const Apertures& apertures() const { return ap_; }
  // The solid of the current apertures: static pieces and the body's pieces at its pose, or the
  // fixed solid's pieces (empty for a fixed solid given by its apertures).
  const std::vector<geo::ConvexPiece>& solid_pieces() const { return pieces_now_; }
  // The body's pieces at its current pose.
  std::vector<geo::ConvexPiece> body_pieces() const;

  void add_probe(const Probe& p) { probes_.push_back(p); probe_stats_.emplace_back(); }
  const std::vector<Probe>& probes() const { return probes_; }
  const ProbeStats& probe_stats(std::size_t i) const { return probe_stats_[i]; }
  // Pressure at a point: trilinear in the cell-centred p (p0 in cells outside the water). On x
  // slabs the rank that holds the point's lower x centre interpolates and every rank gets its
  // value: collective.
  double pressure_at(const Vec3& x) const;

  Vof& vof() { return vof_; }
  const Vof& vof() const { return vof_; }
  FlowState& state() { return s_; }
  const FlowState& state() const { return s_; }
  const LabelField& pressure_cells() const { return pcell_; }
  // Curvature of the last step (empty unless σ > 0).
  const Field& curvature() const { return kappa_; }
  const FaceMask& wet_faces() const { return mask_; }
  const PoissonOperator& pressure_operator() const { return op_; }
  double time() const { return s_.t; }
  // Sets the clock, e.g. exactly onto an output time a step was shortened to reach (t + (t_out − t)
  // may differ from t_out by an ulp).
  void set_time(double t) { s_.t = t; }
  void apply_bc() { apply_velocity_bc(g_, comm_, bc_, s_); }
  // Largest |u|, |v|, |w| over wet faces (m/s).
  double max_wet_velocity() const;

  // Checkpoints (flow_checkpoint.cpp): what the next step reads of this one — velocity and
  // pressure (ghosts included), the VOF (F_s, c, PLIC planes, labels, sweep parity), the wet
  // faces and pressure cells the CFL rule and the next predictor read, the curvature, the body's
  // pose (its apertures are re-clipped there on load), the pressure filter's history, the
  // carried offset volumes and the probes' series — under `prefix`; load() into a flow
  // constructed from the same case takes it back bitwise.
  void save(Archive& a, const std::string& prefix) const;
  void load(const Archive& a, const std::string& prefix);

 private:
  // Pressure operator (3.18) with the ghost-fluid Dirichlet terms and its right-hand side for
  // the step (op_, rhs_); returns the unknowns, n_dirichlet the Dirichlet faces.
  std::size_t assemble_system(double dt, std::size_t& n_dirichlet);
  double interface_pressure(std::size_t c) const;  // p0 + σκ in cell c
  void solve_pressure_system(double dt, const SolverOptions& so);  // project's first half: assemble, setup, solve
  SolverOptions coupling_solve_options() const;  // the coupling loop's solves (coupling_rel_tol)
  void coupled_solve(const SolverOptions& so);     // one more solve of the coupled step's system
  void correct_and_extrapolate(double dt);  // project's second half: (3.17), extrapolation
  // The coupled step: the hull's generalised normal G_c = ∫_{S_c} (n, (x − x_G) × n) dA of each
  // pressure cell it cuts (collected by hull_wrench), the offset δ the current b is for, and the
  // volumes Σ G_c·δ of the last step carried into this one's continuity.
  struct CellNormal {
    std::size_t cell;
    Vec6 G;
  };
  std::vector<CellNormal> normals_;
  Vec6 offset_ = Vec6::Zero();
  double rhs_norm_ = 0.0;  // |b| of the placed pose's system (the scale of the loop's tolerances)
  SolverOptions response_solve_options(double db_norm) const;  // a solve for a change Δb of b
  std::vector<std::pair<std::size_t, double>> carried_;  // (cell, m³)
  std::unordered_map<std::size_t, double> extra_map_;  // extra_ by cell for the divergence check
  int coupled_solves_ = 0;
  long coupled_iterations_ = 0;
  HullWrench wrench0_;     // the wrench of the placed pose (offset 0), about body_.x
  void set_offset(const Vec6& d, double dt);  // b for offset d; solve
  void add_carried_volume(double dt);
  std::vector<CellNormal>* collect_normals_ = nullptr;  // hull_wrench's output of G_c when set
  // The wet hull polygons of each wet cell (hull_wrench.cpp), kept from the coupled step's first
  // wrench (solve_pressure) to its last (finish_projection): in between only the pressure
  // changes, so the loop's and the estimate's wrenches integrate the same polygons without
  // clipping the cells again. Polygons are ranges of one vertex array.
  struct WrenchPolys {
    std::vector<Vec3> v;                 // vertices, polygon after polygon
    std::vector<std::uint32_t> start{0};  // polygon q: v[start[q] .. start[q + 1])
    void clear() { v.clear(), start.assign(1, 0); }
    std::size_t size() const { return start.size() - 1; }
    void add(const std::vector<Vec3>& poly) {
      v.insert(v.end(), poly.begin(), poly.end());
      start.push_back(static_cast<std::uint32_t>(v.size()));
    }
  };
  struct WrenchCell {
    int i, j, k;
    bool mixed;
    std::uint32_t first, count;  // its polygons in wrench_polys_
  };
  bool keep_wrench_polys_ = false;  // between solve_pressure and finish_projection (or the next begin_step)
  std::vector<WrenchCell> wrench_cells_;
  WrenchPolys wrench_polys_;
  void extrapolate();   // velocities of dry open faces from their wet neighbours
  void limit_sliver_velocities();  // see FreeSurfaceOptions::extrapolation_min_aperture
  void lend_work_storage();  // the scratch loans of the memory note at star_ (constructors)
  void record_probes();
  void to_advective_form(double dt);
  double theta(int d, int i, int j, int k, bool low_is_water) const;
  // θ of face (d; i,j,k) if it carries the ghost-fluid Dirichlet condition (a wet face between a
  // pressure cell and a cell that is not), else 0. Face indices of a periodic axis wrap, so the
  // image of a face gives bitwise its θ.
  // The common cases are tested inline (the assembly and the correction ask for every face of
  // every pressure cell): a face along a direction of one cell (the x faces of a 2D grid: walls,
  // or a periodic face between the cell and itself) and a face between two interior cells of the
  // same kind are no Dirichlet faces.
  double dirichlet_theta(int d, int i, int j, int k) const {
    if (g_.n(d) == 1) return 0.0;
    const int id[3] = {i, j, k};
    if (i >= 0 && j >= 0 && k >= 0 && i < g_.nx() && j < g_.ny() && k < g_.nz() && id[d] + 1 < g_.n(d)) {
      const std::size_t c = g_.idx(i, j, k);
      if ((pcell_[c] != 0) == (pcell_[c + g_.stride(d)] != 0)) return 0.0;
    }
    return dirichlet_theta_general(d, i, j, k);
  }
  double dirichlet_theta_general(int d, int i, int j, int k) const;  // boundary, periodic and mixed faces

  double min_cell_width() const;    // the whole grid's narrowest cell
  void classify_cells();            // pressure cells and momentum mask
  bool submerged(int i, int j, int k) const;  // no open face-neighbour is empty
  double max_divergence_moving(double dt) const;
  void set_body_face_velocities();  // closed faces of the body: v + ω × r
  int merge_small_cells(double dt); // see FreeSurfaceOptions::small_cell
  int solve_pockets();              // pin one cell of each component without Dirichlet faces
  double swept_source(std::size_t c, double dt) const;  // ρ/δt · V (F_bⁿ⁺¹ − F_bⁿ)/δt term of b

  const Grid& g_;
  const Comm& comm_;
  std::unique_ptr<ApertureBuilder> builder_;  // a moving body's apertures (null for a fixed solid)
  std::unique_ptr<Apertures> fixed_ap_;       // a fixed solid's apertures when given its pieces
  const Apertures& ap_;
  MovingBody body_geom_;
  RigidState body_;
  std::vector<geo::ConvexPiece> pieces_now_, pieces_old_;  // static + body at tⁿ⁺¹ and tⁿ
  CellRange region_;       // cells the body's old and new pose touch, widened by one
  // F_bⁿ of a moving body over region_ (x fastest): outside it F_bⁿ = F_bⁿ⁺¹, the builder
  // changes F_b only in the cells its old and new pose touch. fb_start_lin_ are the storage
  // indices of region_'s first and last cell (a quick test for the cells beyond it).
  std::vector<double> fb_start_;
  std::array<std::size_t, 2> fb_start_lin_{1, 0};
  double fb_start(int i, int j, int k) const;   // F_bⁿ of an interior cell
  double fb_start(std::size_t c) const;         // the same by storage index
  void save_fb_start();                         // F_bⁿ over region_, before the builder updates
  void fill_fb_start(Field& out) const;         // F_bⁿ of every cell, ghosts included
  bool moved_ = false;     // place_body was called this step
  FreeSurfaceStats st_;
  double t_mark_ = 0.0;
  int cur_phase_ = -1;
  void phase(FreeSurfacePhase p);
  // median filter history of the cells next to the hull: p^{n−1}, p^n
  std::unordered_map<std::size_t, std::array<double, 2>> p_hist_;
  std::vector<std::size_t> merged_;  // small cells merged this step, and their targets
  std::vector<std::size_t> merged_into_;
  FlowBoundary bc_;
  FluidProps fluid_;
  FreeSurfaceOptions opt_;
  Vof vof_;
  // Memory: work arrays are borrowed from fields whose values are dead at the time instead of
  // being held apart (the budget is 250 B per cell): star_'s velocities (dead after the
  // correction; the predictor rewrites every value) are the extrapolation's and the advection's
  // scratch; s_'s velocities (dead from the right-hand side to the correction, which rewrites
  // them) the pressure solver's CG vectors, and before that solve_pockets' search stack (s_.u) and
  // piece labels (s_.v);
  // rhs_ holds the net outflow of uⁿ before it holds the right-hand side, and F_bⁿ of every
  // cell for the advection of a moving solid (dead from the solve to the next step's predictor).
  // star_.p, which nothing reads, is released at construction (lend_work_storage).
  FlowState s_, star_;
  FaceMask mask_;
  LabelField pcell_;
  PoissonOperator op_;
  std::unique_ptr<PressureSolver> solver_;
  Field rhs_;
  LabelField known_;  // extrapolation state (face-located, reused for every family); solve_pockets' visited flags
  std::vector<long> plane_known_;    // extrapolate(): known faces per plane k
  std::vector<char> scan_;           // extrapolate(): the planes a layer scans
  Field kappa_, kappa_scratch_;  // interface curvature (1/m), only when σ > 0
  std::vector<Probe> probes_;
  std::vector<ProbeStats> probe_stats_;
};

inline double FreeSurfaceFlow::fb_start(int i, int j, int k) const {
  const CellRange& r = region_;
  if (i < r.lo[0] || i > r.hi[0] || j < r.lo[1] || j > r.hi[1] || k < r.lo[2] || k > r.hi[2]) return ap_.Fb(i, j, k);
  const std::size_t nx = static_cast<std::size_t>(r.hi[0] - r.lo[0] + 1), ny = static_cast<std::size_t>(r.hi[1] - r.lo[1] + 1);
  return fb_start_[static_cast<std::size_t>(i - r.lo[0]) +
                   nx * (static_cast<std::size_t>(j - r.lo[1]) + ny * static_cast<std::size_t>(k - r.lo[2]))];
}

inline double FreeSurfaceFlow::fb_start(std::size_t c) const {
  if (c < fb_start_lin_[0] || c > fb_start_lin_[1]) return ap_.Fb[c];
  const std::array<int, 3> id = g_.ijk(c);
  return fb_start(id[0], id[1], id[2]);
}

}  // namespace sl
