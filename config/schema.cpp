// The case-file schema in one table: every key with its type, unit, default, range and help.
// Vessel/sleigh/canal/initial values and their defaults are Van Hooren's standard case 2a
// (thesis Appendix A, Tables A.1/A.2, Figure A.2); wind (2.53-2.62); CFL (3.20). Each key also
// records the run models it acts in (KeyDecl::models), read off app/model_hydrostatic.cpp,
// app/model_flow.cpp and app/case_setup.cpp.
#include "config/schema.hpp"

#include "config/case.hpp"
#include "config/hull_case.hpp"
#include "geometry/hydrostatics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <sstream>

namespace sl::config {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

Range positive() { return {0.0, kInf, true, false}; }
Range nonneg() { return {0.0, kInf, false, false}; }
Range any() { return {}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
Range open(double lo, double hi) { return {lo, hi, true, true}; }
Range at_least(double lo) { return {lo, kInf, false, false}; }

// A launch lasts seconds; an hour bounds every run so that t_end/interval counts stay sane.
constexpr double kMaxTEnd = 3600.0;
// Sleigh height of Van Hooren's standard case (Appendix A prints 0.32 m; 0.032 m gives the
// printed Z0 = KG + h_s = 0.194 m of 2a and 0.196 m of 2b).
constexpr double kStandardSleighHeight = 0.032;
// The smallest derived heel limit, for a box floating at (or below) its deck.
constexpr double kMinHeelLimit = 1e-3;

// ---- derived defaults ------------------------------------------------------------------------
// Radii of gyration of a homogeneous box (used when the case gives none).
Value derive_iy(const Case& c) {
  const double l = c.f("vessel.l_v"), h = c.f("vessel.h_v");
  return std::sqrt((l * l + h * h) / 12.0);
}
Value derive_design_draft(const Case& c) { return 0.5 * c.f("vessel.h_v"); }
Value derive_iz(const Case& c) {
  const double l = c.f("vessel.l_v"), b = c.f("vessel.b_v");
  return std::sqrt((l * l + b * b) / 12.0);
}
// The slipway angle is the angle of the left slope (Figure A.2): tan(alpha) = h_lk / b_lk.
Value derive_alpha(const Case& c) {
  const double b = c.f("canal.b_lk"), h = c.f("canal.h_lk");
  return b > 0.0 ? std::atan2(h, b) : 0.0;
}
// The vessel rests on the sleigh: G is KG + h_s above the slope (Appendix A: 0.162 + 0.032 = 0.194 m).
Value derive_z0(const Case& c) { return c.f("vessel.KG") + c.f("sleigh.h_s"); }
// The launch model puts the sleigh height under the keel at Z0 - KG (app/case_setup.cpp), so a
// given initial.Z0 decides h_s; the resolved case then states the h_s that is used. Clamped at 0:
// Z0 < KG is refused by a cross-check of its own. (sleigh.h_s precedes initial.Z0 in the
// schema, so this runs first and the Z0 it reads is the given one.)
Value derive_hs(const Case& c) {
  if (c.given("initial.Z0")) return std::max(0.0, c.f("initial.Z0") - c.f("vessel.KG"));
  return kStandardSleighHeight;
}
}  // namespace

double floating_draft(const Case& c) {
  double T = c.f("vessel.m") / (c.f("fluid.rho") * c.f("vessel.l_v") * c.f("vessel.b_v"));
  const std::string& form = c.s("vessel.hull");
  if (form != "box" && form != "offsets" && form != "stl") {
    try {
      const auto hull = hull_from_case(c);
      const Vec3 g(c.f("vessel.IG"), c.f("vessel.JG"), c.f("vessel.KG"));
      if (c.f("vessel.m") < c.f("fluid.rho") * hull->volume())
        T = geo::draft_for_volume(*hull, g, c.f("vessel.m") / c.f("fluid.rho"));
    } catch (const std::exception&) {
      // a form the checks refuse (they report it): keep the box's draft
    }
  }
  return T;
}

namespace {
// Deck-edge immersion angle of the box at its free-floating draft T: the heel at which the deck
// edge reaches the water, atan((h_v - T) / (b_v/2)).
Value derive_heel_limit(const Case& c) {
  const double freeboard = c.f("vessel.h_v") - floating_draft(c);
  if (!(freeboard > 0.0)) return kMinHeelLimit;
  return std::max(kMinHeelLimit, std::atan2(freeboard, 0.5 * c.f("vessel.b_v")));
}
Value derive_forced_y0(const Case& c) { return 0.5 * c.f("canal.b_c"); }
Value derive_free_G(const Case& c) {
  return std::vector<double>{0.5 * c.f("canal.b_c"), c.f("canal.h_w") - c.f("canal.h_lc")};
}
Value derive_x_lo(const Case& c) { return c.i("grid.nx") == 1 ? -0.5 : -0.5 * c.f("canal.l_c"); }
Value derive_x_hi(const Case& c) { return c.i("grid.nx") == 1 ? 0.5 : 0.5 * c.f("canal.l_c"); }
Value derive_y_lo(const Case& c) {
  return std::min(-c.f("canal.b_lk"), c.f("initial.Y0") - c.f("vessel.b_v"));
}
Value derive_y_hi(const Case& c) { return c.f("canal.b_c"); }
Value derive_z_lo(const Case& c) { return -c.f("canal.h_lc"); }
Value derive_z_hi(const Case& c) {
  // Top of the upright hull at its start position plus a quarter of its height.
  const double keel = c.f("canal.h_lk") + c.f("initial.Z0") - c.f("vessel.KG");
  return keel + 1.25 * c.f("vessel.h_v");
}
// The damping rate of the absorbing zones: 1.5 times the frequency scale sqrt(g/h_w) of the
// canal, the rate that reflected least of waves with kh <= 1 from a zone a wavelength long
// (3 %; 0.4 % from two wavelengths; tests/solver/test_sponge.cpp). Without gravity (fluid.g = 0) there are no gravity waves; standard gravity
// keeps the rate positive.
Value derive_absorb_rate(const Case& c) {
  const double g = c.f("fluid.g") > 0.0 ? c.f("fluid.g") : 9.81;
  return 1.5 * std::sqrt(g / c.f("canal.h_w"));
}

std::vector<KeyDecl> build() {
  using T = Type;
  std::vector<KeyDecl> s;
  auto add = [&](std::string_view key, Type type, std::string_view unit, Value dflt, Range range,
                 std::vector<std::string_view> choices, std::string_view help, DeriveFn derive = nullptr,
                 std::string_view derive_text = {}, int width = 0) {
    KeyDecl d;
    d.key = key;
    d.type = type;
    d.unit = unit;
    d.dflt = std::move(dflt);
    d.range = range;
    d.choices = std::move(choices);
    d.help = help;
    d.derive = derive;
    d.derive_text = derive_text;
    d.width = width;
    s.push_back(std::move(d));
  };
  // clang-format off
  // [run]
  add("run.model", T::Enum, "", std::string("hydrostatic"), any(), {"hydrostatic", "fluid", "forced", "coupled"},
       "hydrostatic: launch model with hydrostatic water forces only; fluid: flow solver only (canal water, "
       "hull fixed at its start pose); forced: flow solver with the hull moving on a prescribed path from its start "
       "pose ([forced]); coupled: both, the hull moved by the launch model under the flow's pressure wrench "
       "(2.46)-(2.47)");
  add("run.damping", T::FloatList, "N s/m, N m s", std::vector<double>{0.0, 100.0, 980.0, 8.7, 0.0, 2.0}, nonneg(), {},
       "hydrostatic model only: linear damping of (v_x, v_y, v_z, omega_x, omega_y, omega_z), a stand-in for the water's "
       "radiation and added mass; the default is fitted to the coupled model's 2D free decays of the 2a box (v_z, "
       "omega_x) and its launch drift (v_y) (validation/coupled/damping_fit.md)",
       nullptr, {}, 6);
  add("run.t_end", T::Float, "s", 3.0, open_closed(0.0, kMaxTEnd), {},
       "simulated time at which the run stops (at most an hour: a launch lasts seconds)");
  add("run.heel_limit", T::Float, "rad", 0.0, open_closed(0.0, kPi / 2.0), {},
       "heel beyond which the launch counts as failed (risk event); default: deck-edge immersion angle at the "
       "floating draft",
       derive_heel_limit, "atan((vessel.h_v - T) / (vessel.b_v/2)), T the floating draft at vessel.m (a box, an offsets table or a mesh: vessel.m / (fluid.rho vessel.l_v vessel.b_v))");
  add("run.title", T::String, "", std::string(""), any(), {}, "free text describing the case: the output's "
       "/metadata title and the heading of `sidelaunch plot`");
  // [vessel] (Figure A.1, Table A.1)
  add("vessel.hull", T::Enum, "", std::string("box"), any(), {"box", "wigley", "barge", "ship", "offsets", "stl"},
       "hull shape: box (l_v x b_v x h_v); wigley (y = +-b_v/2 (1 - (2x/l_v)^2)(1 - (zeta/T)^2) below the design "
       "waterline, wall-sided above it); barge (box section with vessel.bilge_radius, raked ends); ship (coaster-like "
       "form from vessel.C_B, C_M, midbody, lcb at the design draft vessel.T); offsets (a table of half-breadths, "
       "vessel.offsets); stl (a closed triangle mesh, vessel.stl). The sectioned forms are cut into convex pieces "
       "between their sections (geometry/section_hull.hpp), a mesh by a BSP tree of its planes (geometry/mesh_hull.hpp)");
  add("vessel.l_v", T::Float, "m", 1.76, positive(), {}, "length of the vessel (along x)");
  add("vessel.b_v", T::Float, "m", 0.47, positive(), {}, "beam (width) of the vessel (along y)");
  add("vessel.h_v", T::Float, "m", 0.228, positive(), {}, "height of the vessel, keel to deck");
  add("vessel.T", T::Float, "m", 0.0, positive(), {},
       "wigley, ship: design draft, to which the form and its coefficients refer (the floating draft follows from "
       "vessel.m); wall-sided above it to the deck", derive_design_draft, "vessel.h_v / 2");
  add("vessel.C_B", T::Float, "1", 0.70, open_closed(0.0, 1.0), {}, "ship: block coefficient at the design draft vessel.T");
  add("vessel.C_M", T::Float, "1", 0.97, open_closed(0.0, 1.0), {},
       "ship: midship-section coefficient (sets the bilge radius sqrt(2 b_v T (1 - C_M)/(4 - pi)))");
  add("vessel.midbody", T::Float, "1", 0.3, {0.0, 1.0, false, true}, {}, "ship: length of the parallel middle body / l_v");
  add("vessel.lcb", T::Float, "1", 0.0, closed(-0.1, 0.1), {},
       "ship: longitudinal centre of buoyancy at the design draft, forward of midship / l_v (shares the fullness "
       "between entrance and run)");
  add("vessel.bilge_radius", T::Float, "m", 0.0, nonneg(), {}, "barge: bilge radius (0: a chined, square bilge)");
  add("vessel.rake_length", T::Float, "m", 0.0, nonneg(), {}, "barge: length of the raked ends (the bottom rises over it)");
  add("vessel.rake_height", T::Float, "m", 0.0, nonneg(), {}, "barge: rise of the bottom at the ends");
  add("vessel.offsets", T::String, "", std::string(""), any(), {},
       "offsets: CSV file of half-breadths (a relative path from the case file's folder): '#' comments, a header "
       "\"x, z_0, z_1, ...\" naming the waterlines (m above the keel), then one line per station: x (m, increasing), "
       "then its half-breadths (m); l_v, b_v and h_v must match the table's length, beam and top waterline");
  add("vessel.stl", T::String, "", std::string(""), any(), {},
       "stl: a closed triangle mesh of the hull, ASCII or binary STL (a relative path from the case file's folder), x "
       "forward, y to starboard, z up; l_v, b_v and h_v must match its extents");
  add("vessel.stl_units", T::Enum, "", std::string("m"), any(), {"m", "mm", "cm", "in", "ft"},
       "stl: the unit of the file's coordinates");
  add("vessel.stl_origin", T::Enum, "", std::string("auto"), any(), {"auto", "file"},
       "stl: where the hull's origin (midship, centreline, keel: IG, JG, KG are measured from it) is: auto = the middle of "
       "the mesh's length and beam at its lowest point; file = the file's own origin");
  add("vessel.refine", T::Int, "1", std::int64_t{4}, closed(1, 16), {},
       "offsets: the table refined this many times in each direction by natural cubic splines");
  add("vessel.stations", T::Int, "1", std::int64_t{41}, closed(3, 121), {},
       "wigley, barge, ship: number of sections along the hull (the resolution of its pieces)");
  add("vessel.section_points", T::Int, "1", std::int64_t{9}, closed(2, 33), {},
       "wigley: waterlines from the keel to vessel.T; barge, ship: points on the bilge arc");
  add("vessel.m", T::Float, "kg", 47.8, positive(), {}, "mass of the vessel");
  add("vessel.KG", T::Float, "m", 0.162, positive(), {}, "height of the centre of gravity G above the keel");
  add("vessel.IG", T::Float, "m", 0.0, any(), {}, "x-offset of G from the middle of the hull");
  add("vessel.JG", T::Float, "m", 0.0, any(), {}, "y-offset of G from the middle of the hull (+ toward the water)");
  add("vessel.i_x", T::Float, "m", 0.170, positive(), {}, "radius of gyration about the x axis through G (I_x = m i_x^2)");
  add("vessel.i_y", T::Float, "m", 0.0, positive(), {}, "radius of gyration about the y axis through G",
       derive_iy, "homogeneous box: sqrt((l_v^2 + h_v^2)/12)");
  add("vessel.i_z", T::Float, "m", 0.0, positive(), {}, "radius of gyration about the z axis through G",
       derive_iz, "homogeneous box: sqrt((l_v^2 + b_v^2)/12)");
  // [sleigh]
  add("sleigh.b_s", T::Float, "m", 0.47, positive(), {}, "width of the sleigh (across the slope)");
  add("sleigh.h_s", T::Float, "m", kStandardSleighHeight, nonneg(), {},
       "height of the sleigh between slope and keel (initial.Z0 = vessel.KG + h_s)", derive_hs,
       "0.032 (Appendix A); initial.Z0 - vessel.KG if initial.Z0 is given");
  add("sleigh.alpha", T::Float, "rad", 0.0, closed(0.0, kPi / 3.0), {}, "slipway slope angle",
       derive_alpha, "atan(canal.h_lk / canal.b_lk)");
  add("sleigh.V", T::Float, "m/s", 0.6, nonneg(), {}, "speed of the sleigh along the slope (initial speed if force-driven)");
  add("sleigh.mode", T::Enum, "", std::string("constant-speed"), any(), {"constant-speed", "force-driven"},
       "constant-speed: V imposed until tilting (thesis); force-driven: slide under gravity and friction");
  add("sleigh.mu_M", T::Float, "1", 0.0, closed(0.0, 1.0), {}, "friction coefficient W = mu_M N (Van Hooren's best fit: 0.07)");
  // [canal] (Figure A.2, Table A.2)
  add("canal.l_c", T::Float, "m", 8.5, positive(), {}, "length of the canal (along x): in 3D the domain's x extent "
       "unless grid.x_lo/x_hi are given; 2D runs (grid.nx = 1) are a slice and do not use it");
  add("canal.b_c", T::Float, "m", 1.5, positive(), {}, "width of the canal between the quay edges");
  add("canal.h_lc", T::Float, "m", 0.246, positive(), {}, "height of the left (launching) quay above the canal bottom");
  add("canal.h_rc", T::Float, "m", 0.246, positive(), {}, "height of the right quay above the canal bottom");
  add("canal.b_lwt", T::Float, "m", 0.0, nonneg(), {}, "width of the left underwater talus");
  add("canal.h_lwt", T::Float, "m", 0.0, nonneg(), {}, "height of the left underwater talus");
  add("canal.b_rwt", T::Float, "m", 0.0, nonneg(), {}, "width of the right underwater talus");
  add("canal.h_rwt", T::Float, "m", 0.0, nonneg(), {}, "height of the right underwater talus");
  add("canal.h_w", T::Float, "m", 0.24, positive(), {}, "depth of the still water");
  add("canal.b_lk", T::Float, "m", 0.3, nonneg(), {}, "width of the left slope (slipway)");
  add("canal.h_lk", T::Float, "m", 0.021, nonneg(), {}, "height of the left slope (slipway)");
  add("canal.b_rk", T::Float, "m", 0.0, nonneg(), {}, "width of the right slope");
  add("canal.h_rk", T::Float, "m", 0.0, nonneg(), {}, "height of the right slope");
  add("canal.b_rkt", T::Float, "m", 0.0, nonneg(), {}, "width of the talus of the right slope");
  add("canal.h_rkt", T::Float, "m", 0.0, nonneg(), {}, "height of the talus of the right slope");
  add("canal.walls", T::Enum, "", std::string("no_slip"), any(), {"no_slip", "free_slip"},
       "condition on the canal walls, quays and the domain sides (thesis 2.49): no_slip (u = 0) or free_slip "
       "(no flow through, no shear)");
  // [initial]
  add("initial.Y0", T::Float, "m", 0.0, any(), {}, "initial y of G from the left quay edge (+ toward the water)");
  add("initial.Z0", T::Float, "m", 0.0, positive(), {}, "initial height of G above the slope",
       derive_z0, "vessel.KG + sleigh.h_s");
  add("initial.beta", T::Float, "rad", 0.0, open(-kPi / 2.0, kPi / 2.0), {}, "initial heel angle of the vessel on the sleigh");
  add("initial.start", T::Enum, "", std::string("slipway"), any(), {"slipway", "free"},
       "slipway: the launch from the sleigh (initial.Y0, Z0, beta); free: released at rest at initial.G with heel "
       "initial.beta, in phase 3 from t = 0 (the draft test, thesis 4.1; free decays)");
  add("initial.G", T::FloatList, "m", std::vector<double>{0.0, 0.0}, any(), {},
       "initial.start = \"free\": y and z of G (internal frame: from the left quay edge toward the water, up from the "
       "quay top)",
       derive_free_G, "[canal.b_c / 2, canal.h_w - canal.h_lc] (G at the still-water level, mid-canal)", 2);
  // [forced] (run.model = "forced"; motion/forced_motion.hpp): displacements d(t) from the start pose
  add("forced.start", T::Enum, "", std::string("floating"), any(), {"floating", "slipway"},
       "start pose: floating = G at forced.y0 (x = 0), upright, at the Archimedes draft of vessel.m in still water "
       "(the forced-oscillation test); slipway = the launch's start pose on the sleigh (initial.*)");
  add("forced.y0", T::Float, "m", 0.0, any(), {}, "forced.start = \"floating\": y of G (internal frame, from the left quay edge toward the water)",
       derive_forced_y0, "canal.b_c / 2");
  add("forced.kind", T::Enum, "", std::string("harmonic"), any(), {"harmonic", "constant", "table"},
       "harmonic: a_i sin(2 pi t/T_i + phi_i) per degree of freedom (forced.amplitude, period, phase); constant: "
       "constant velocity and angular velocity (forced.velocity, omega); table: interpolated from a CSV file (forced.table)");
  add("forced.velocity", T::FloatList, "m/s", std::vector<double>{0.0, 0.0, 0.0}, any(), {},
       "kind = \"constant\": velocity of G (x, y, z), internal frame", nullptr, {}, 3);
  add("forced.omega", T::FloatList, "rad/s", std::vector<double>{0.0, 0.0, 0.0}, any(), {},
       "kind = \"constant\": angular velocity (about x, y, z through G), internal frame: a rotation about a fixed axis",
       nullptr, {}, 3);
  add("forced.amplitude", T::FloatList, "m, rad", std::vector<double>(6, 0.0), any(), {},
       "kind = \"harmonic\": amplitudes a_i of (x, y, z, roll, pitch, yaw); the angles about the internal x, y, z "
       "axes through G, rotation Rz(yaw) Ry(pitch) Rx(roll) applied to the start pose",
       nullptr, {}, 6);
  add("forced.period", T::FloatList, "s", std::vector<double>(6, 1.0), positive(), {},
       "kind = \"harmonic\": periods T_i of (x, y, z, roll, pitch, yaw)", nullptr, {}, 6);
  add("forced.phase", T::FloatList, "rad", std::vector<double>(6, 0.0), any(), {},
       "kind = \"harmonic\": phases phi_i of (x, y, z, roll, pitch, yaw)", nullptr, {}, 6);
  add("forced.table", T::String, "", std::string(""), any(), {},
       "kind = \"table\": CSV file (a relative path from the case file's folder) with a header line and the columns "
       "t, x, y, z, roll, pitch, yaw (s, m, rad): displacements from the start pose, t from 0 strictly increasing; "
       "a C2 spline between the rows, the last row held after the table ends");
  add("forced.ramp", T::Float, "s", 0.0, nonneg(), {},
       "smooth start: the displacement is multiplied by r = s^3 (10 - 15 s + 6 s^2), s = t/ramp, up to t = ramp "
       "(0: none)");
  add("forced.fit_skip", T::Float, "1", 2.0, nonneg(), {},
       "kind = \"harmonic\": whole periods skipped (the transient) before the added-mass and damping fit over the "
       "whole periods that follow");
  // [wind] (2.53-2.62)
  add("wind.speed", T::Float, "m/s", 0.0, nonneg(), {}, "wind speed V_B (0 = no wind)");
  add("wind.gamma_a", T::Float, "rad", -kPi / 2.0, closed(-kPi, kPi), {},
       "wind angle in the xy-plane with the vessel's length axis (-pi/2: headwind, toward the quay)");
  add("wind.gamma_b", T::Float, "rad", 0.0, closed(-kPi / 2.0, kPi / 2.0), {}, "wind angle with the horizontal plane");
  add("wind.c_D", T::Float, "1", 1.0, nonneg(), {}, "drag coefficient of the dry hull");
  add("wind.rho_air", T::Float, "kg/m^3", 1.225, positive(), {}, "density of air");
  add("wind.on_slope", T::Bool, "", false, any(), {}, "let the wind act during phases 1-2 too (the thesis: phase 3 only)");
  // [fluid]
  add("fluid.rho", T::Float, "kg/m^3", 999.63, positive(), {}, "density of the water (thesis: 999.63)");
  add("fluid.nu", T::Float, "m^2/s", 1.0e-6, closed(0.0, 1.0e-2), {},
       "kinematic viscosity of the water (water 1e-6; at most 1e-2: the explicit viscous term limits the time step "
       "to h^2/(6 nu), a million steps per second of a 1 cm grid at the bound)");
  add("fluid.g", T::Float, "m/s^2", 9.81, nonneg(), {}, "gravitational acceleration (along -z)");
  add("fluid.p0", T::Float, "Pa", 0.0, nonneg(), {}, "atmospheric pressure at the free surface (0: gauge pressures)");
  add("fluid.sigma", T::Float, "N/m", 0.0, nonneg(), {}, "surface tension (0: none; water-air 0.0728)");
  // [grid]
  add("grid.nx", T::Int, "1", std::int64_t{1}, closed(1, 4096), {}, "cells along x (1: a 2D run; its domain spans grid.x_lo..x_hi, 1 m by default; the flow sees the hull's "
       "cross-section, the launch model the whole vessel)");
  add("grid.ny", T::Int, "1", std::int64_t{160}, closed(4, 4096), {}, "cells along y (across the canal)");
  add("grid.nz", T::Int, "1", std::int64_t{60}, closed(4, 4096), {}, "cells along z (vertical)");
  add("grid.x_lo", T::Float, "m", 0.0, any(), {}, "domain start along x", derive_x_lo, "2D: -0.5; 3D: -canal.l_c/2");
  add("grid.x_hi", T::Float, "m", 0.0, any(), {}, "domain end along x", derive_x_hi, "2D: 0.5; 3D: canal.l_c/2");
  add("grid.y_lo", T::Float, "m", 0.0, any(), {}, "domain start along y (on the left quay)", derive_y_lo,
       "min(-canal.b_lk, initial.Y0 - vessel.b_v)");
  add("grid.y_hi", T::Float, "m", 0.0, any(), {}, "domain end along y", derive_y_hi, "canal.b_c");
  add("grid.z_lo", T::Float, "m", 0.0, any(), {}, "domain bottom (z = 0 at the top of the left quay edge)", derive_z_lo,
       "-canal.h_lc (the canal bottom)");
  add("grid.z_hi", T::Float, "m", 0.0, any(), {}, "domain top", derive_z_hi,
       "canal.h_lk + initial.Z0 - vessel.KG + 1.25 vessel.h_v (hull top at the start + h_v/4)");
  add("grid.stretch_x", T::Float, "1", 1.0, closed(0.5, 2.0), {}, "cell growth ratio from x_lo to x_hi (1: uniform)");
  add("grid.stretch_y", T::Float, "1", 1.0, closed(0.5, 2.0), {}, "cell growth ratio from y_lo to y_hi (1: uniform)");
  add("grid.stretch_z", T::Float, "1", 1.0, closed(0.5, 2.0), {}, "cell growth ratio from z_lo to z_hi (1: uniform)");
  // [absorb] (damping zones at the domain's ends toward still water at the still level, issue 11)
  add("absorb.x", T::FloatList, "m", std::vector<double>{0.0, 0.0}, nonneg(), {},
       "lengths of the absorbing (damping) zones at the low and high x ends of the domain (3D only; 0: none)", nullptr,
       {}, 2);
  add("absorb.y", T::FloatList, "m", std::vector<double>{0.0, 0.0}, nonneg(), {},
       "lengths of the absorbing (damping) zones at the low and high y ends of the domain (0: none)", nullptr, {}, 2);
  add("absorb.rate", T::Float, "1/s", 0.0, positive(), {}, "damping rate at the outer edge of an absorbing zone",
       derive_absorb_rate, "1.5 sqrt(fluid.g / canal.h_w) (standard gravity if fluid.g = 0)");
  // [water]
  add("water.fill_canal", T::Bool, "", true, any(), {}, "fill the canal with still water of depth canal.h_w");
  add("water.boxes", T::VecList, "m", std::vector<std::vector<double>>{}, any(), {},
       "extra water boxes [x0, x1, y0, y1, z0, z1]", nullptr, {}, 6);
  // [probes]
  add("probes.points", T::VecList, "m", std::vector<std::vector<double>>{}, any(), {},
       "points [x, y, z] whose pressure is recorded as a time series", nullptr, {}, 3);
  // [numerics]
  add("numerics.cfl", T::Float, "1", 0.5, open_closed(0.0, 1.0), {}, "maximum CFL number (3.20) for the time step");
  // Lower bounds: a smaller first step only costs a few steps to grow out of; a smaller largest
  // step would make the step count explode (3600 s / 1e-7 s is already 3.6e10 steps).
  add("numerics.dt_initial", T::Float, "s", 1.0e-4, at_least(1.0e-9), {}, "first time step");
  add("numerics.dt_max", T::Float, "s", 1.0e-2, at_least(1.0e-7), {}, "largest time step (the coupled model: at most 5 ms; the "
       "hydrostatic model's Cash-Karp steps: at most 2 ms)");
  add("numerics.convection", T::Enum, "", std::string("upwind"), any(), {"upwind", "central", "blend"},
       "convection discretisation (upwind: first order, as the thesis)");
  add("numerics.blend", T::Float, "1", 0.5, closed(0.0, 1.0), {}, "upwind weight beta of the blend beta*upwind + (1-beta)*central");
  add("numerics.pressure_solver", T::Enum, "", std::string("mgpcg"), any(), {"sor", "mgpcg", "cholmod", "pcg-jacobi"},
       "pressure Poisson solver (3.18)");
  add("numerics.pressure_tol", T::Float, "1", 1.0e-10, open(0.0, 1.0), {},
       "relative residual tolerance of the pressure solver (1e-10 keeps F_s within [0, F_b] to 1e-12)");
  add("numerics.pressure_max_iter", T::Int, "1", std::int64_t{2000}, closed(1, 1e9), {}, "iteration limit of the pressure solver");
  add("numerics.pressure_filter", T::Bool, "", false, any(), {},
       "median of p^{n-1}, p^n, p^{n+1} on the hull pressure (thesis 3.2.3); the raw and the filtered wrench are both "
       "recorded");
  add("numerics.coupling", T::Enum, "", std::string("quasi-simultaneous"), any(),
       {"quasi-simultaneous", "aitken", "relaxed"},
       "velocity coupling of hull and water (coupled model): quasi-simultaneous = the fluid's own added-mass "
       "estimate on the left-hand side, Aitken on the rest; aitken = (3.7) with Aitken relaxation; relaxed = (3.7) "
       "with omega halving (the thesis)");
  add("numerics.omega", T::Float, "1", 1.0, open_closed(0.0, 1.0), {},
       "relaxation factor of the coupling iteration (3.7): the first of aitken and relaxed (relaxed: halved while "
       "the change grows); quasi-simultaneous uses it only while the hull is dry on the slipway (afterwards the "
       "fluid's added-mass estimate and Broyden's update set the steps)");
  add("numerics.coupling_tol", T::Float, "1", 1.0e-4, open(0.0, 1.0), {},
       "the coupling iteration stops when |V_k+1 - V_k| <= coupling_tol (|V_k+1| + 1e-3 m/s)");
  add("numerics.coupling_max_iter", T::Int, "1", std::int64_t{30}, closed(1, 1e6), {},
       "iteration limit of the coupling; a step that does not converge in it stops the run (numerical failure)");
  add("numerics.rk_tol", T::Float, "1", 1.0e-8, Range{1e-12, 1.0, false, true}, {},
       "error tolerance of the Cash-Karp step doubling (3.1.1); from 1e-12 (round-off of the state makes smaller ones "
       "unreachable). The coupled model integrates with it only the pose over a step, whose velocity is linear in "
       "time: there any tolerance from 1e-3 down is met at round-off");
  // [output]
  add("output.interval", T::Float, "s", 0.05, positive(), {}, "simulated time between field outputs");
  add("output.fields", T::EnumList, "", std::vector<std::string>{"p", "u", "v", "w", "F_s", "F_b", "labels"}, any(),
       {"p", "u", "v", "w", "F_s", "F_b", "labels"},
       "cell-centred fields written at every output (the hydrostatic model has only F_b and labels)");
  add("output.timeseries_interval", T::Float, "s", 0.0, nonneg(), {}, "simulated time between time-series samples (0: every step)");
  add("output.checkpoint_interval", T::Float, "s", 0.0, nonneg(), {},
       "simulated time between checkpoints (<case>.checkpoint.h5 beside the output, replaced atomically; also written "
       "when the run is interrupted by a signal); `sidelaunch restart DIR` continues the run from it. 0: none");
  // clang-format on

  // The models each key acts in; every key not listed acts in all of them. Read off the code:
  // app/model_hydrostatic.cpp and make_launch_params/make_hydrostatic_params (the launch model:
  // body mass and inertia, sleigh, wind, damping, Cash-Karp tolerance, the geometry on the grid
  // for its F_b/labels output); app/model_flow.cpp, make_fluid, make_free_surface_options and
  // make_flow_boundary (the flow: it holds the hull at the start pose of Launch::initial_state,
  // which reads vessel.KG, sleigh.alpha, initial.beta/Y0 and Z0 - KG only, not the mass, the
  // inertia, sleigh.b_s, V, mode or mu_M). The forced model is the flow with the hull moved from
  // its start pose (make_forced_spec): every key of the flow, [forced], the hull pressure filter
  // and vessel.m (the floating start's Archimedes draft); its slipway start reads the launch's
  // start (initial.start, initial.G). The coupled model uses them all but [forced] and
  // run.damping (the flow is its water: app/model_coupled.cpp zeroes the hydrostatic damping). A
  // later entry overrides an earlier.
  constexpr std::uint8_t H = kHydrostatic | kCoupled, F = kFluid | kForced | kCoupled;
  const std::pair<std::string_view, std::uint8_t> only[] = {
      {"run.damping", kHydrostatic}, {"run.heel_limit", H}, {"vessel.m", H | kForced},
      {"vessel.i_x", H},        {"vessel.i_y", H},         {"vessel.i_z", H},
      {"sleigh.b_s", H},        {"sleigh.V", H},           {"sleigh.mode", H},
      {"sleigh.mu_M", H},       {"wind.", H},              {"numerics.rk_tol", H},
      {"fluid.nu", F},          {"fluid.p0", F},           {"fluid.sigma", F},
      {"water.", F},            {"probes.", F},            {"numerics.cfl", F},
      {"numerics.convection", F}, {"numerics.blend", F},   {"numerics.pressure_", F},
      {"canal.walls", F},       {"absorb.", F},            {"forced.", kForced},
      {"numerics.pressure_filter", kForced | kCoupled},
      {"initial.start", H | kFluid | kForced}, {"initial.G", H | kFluid | kForced},
      {"numerics.coupling", kCoupled}, {"numerics.omega", kCoupled},
      {"numerics.coupling_tol", kCoupled}, {"numerics.coupling_max_iter", kCoupled},
  };
  for (auto& d : s)
    for (const auto& [k, m] : only)
      if ((k.back() == '.' || k.back() == '_') ? d.key.substr(0, k.size()) == k : d.key == k) d.models = m;  // prefix or key
  return s;
}

}  // namespace

std::string Range::describe() const {
  if (std::isinf(lo) && std::isinf(hi)) return "any";
  char b[96];
  auto num = [](double v) {
    char t[40];
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::snprintf(t, sizeof t, "%.6g", v);
    return std::string(t);
  };
  std::snprintf(b, sizeof b, "%s%s, %s%s", lo_open || std::isinf(lo) ? "(" : "[", num(lo).c_str(), num(hi).c_str(),
                hi_open || std::isinf(hi) ? ")" : "]");
  return b;
}

const std::vector<KeyDecl>& schema() {
  static const std::vector<KeyDecl> s = build();
  return s;
}

const std::vector<std::pair<std::string_view, std::string_view>>& key_aliases() {
  // Words a user may write for a key (in its section), used only for did-you-mean hints.
  static const std::vector<std::pair<std::string_view, std::string_view>> a = {
      {"vessel.length", "vessel.l_v"},   {"vessel.beam", "vessel.b_v"},        {"vessel.width", "vessel.b_v"},
      {"vessel.height", "vessel.h_v"},   {"vessel.depth", "vessel.h_v"},       {"vessel.mass", "vessel.m"},
      {"vessel.shape", "vessel.hull"},   {"vessel.type", "vessel.hull"},       {"vessel.kg", "vessel.KG"},
      {"vessel.ix", "vessel.i_x"},       {"vessel.iy", "vessel.i_y"},          {"vessel.iz", "vessel.i_z"},
      {"sleigh.width", "sleigh.b_s"},    {"sleigh.height", "sleigh.h_s"},      {"sleigh.speed", "sleigh.V"},
      {"sleigh.velocity", "sleigh.V"},   {"sleigh.angle", "sleigh.alpha"},     {"sleigh.slope", "sleigh.alpha"},
      {"sleigh.friction", "sleigh.mu_M"}, {"sleigh.mu", "sleigh.mu_M"},
      {"canal.length", "canal.l_c"},     {"canal.width", "canal.b_c"},         {"canal.depth", "canal.h_w"},
      {"canal.water_depth", "canal.h_w"}, {"canal.hw", "canal.h_w"},           {"canal.quay_height", "canal.h_lc"},
      {"canal.hlc", "canal.h_lc"},       {"canal.hrc", "canal.h_rc"},          {"canal.blk", "canal.b_lk"},
      {"canal.hlk", "canal.h_lk"},       {"initial.y", "initial.Y0"},          {"initial.z", "initial.Z0"},
      {"initial.angle", "initial.beta"}, {"initial.heel", "initial.beta"},     {"wind.velocity", "wind.speed"},
      {"wind.cd", "wind.c_D"},           {"wind.density", "wind.rho_air"},     {"fluid.density", "fluid.rho"},
      {"fluid.viscosity", "fluid.nu"},   {"fluid.gravity", "fluid.g"},         {"fluid.surface_tension", "fluid.sigma"},
      {"run.end", "run.t_end"},          {"run.time", "run.t_end"},            {"run.tend", "run.t_end"},
      {"numerics.solver", "numerics.pressure_solver"}, {"numerics.tol", "numerics.pressure_tol"},
      {"numerics.dt", "numerics.dt_initial"}, {"output.dt", "output.interval"},
  };
  return a;
}

std::uint8_t model_bit(std::string_view model) {
  if (model == "hydrostatic") return kHydrostatic;
  if (model == "fluid") return kFluid;
  if (model == "forced") return kForced;
  if (model == "coupled") return kCoupled;
  return 0;
}

const KeyDecl* find_decl(std::string_view key) {
  for (const auto& d : schema())
    if (d.key == key) return &d;
  return nullptr;
}

std::vector<std::string_view> sections() {
  std::vector<std::string_view> out;
  for (const auto& d : schema())
    if (std::find(out.begin(), out.end(), d.section()) == out.end()) out.push_back(d.section());
  return out;
}

std::string_view type_name(Type t) {
  switch (t) {
    case Type::Float: return "float";
    case Type::Int: return "integer";
    case Type::Bool: return "boolean";
    case Type::String: return "string";
    case Type::Enum: return "string (one of the choices)";
    case Type::FloatList: return "array of floats";
    case Type::VecList: return "array of arrays of floats";
    case Type::EnumList: return "array of strings";
  }
  return "?";
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      // Case differences cost nothing: "kg" is a typo of "KG", not another key.
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string closest(std::string_view word, const std::vector<std::string_view>& candidates) {
  // A hint is useful if it changes at most a third of the longer word (at least 2 edits allowed).
  auto limit_for = [&](std::size_t n) { return std::max<int>(2, static_cast<int>(std::max(word.size(), n)) / 3); };
  std::string best;
  int best_d = 1 << 30;
  for (auto c : candidates) {
    // The edit distance is at least the length difference: skip candidates that cannot be a
    // hint without computing it (a 100 kB unknown key would otherwise cost seconds per key).
    const int len_diff = static_cast<int>(word.size() > c.size() ? word.size() - c.size() : c.size() - word.size());
    if (len_diff > limit_for(c.size()) || len_diff >= best_d) continue;
    const int dist = edit_distance(word, c);
    if (dist < best_d) {
      best_d = dist;
      best = std::string(c);
    }
  }
  return !best.empty() && best_d <= limit_for(best.size()) ? best : std::string();
}

std::string schema_reference() {
  std::ostringstream o;
  std::string_view sec;
  for (const auto& d : schema()) {
    if (d.section() != sec) {
      sec = d.section();
      o << "\n[" << sec << "]\n";
    }
    o << "  " << d.name() << "  (" << type_name(d.type);
    if (!d.unit.empty()) o << ", " << d.unit;
    o << ")";
    if (d.derive)
      o << "  default: " << d.derive_text;
    else
      o << "  default: " << to_toml(d.dflt);
    if (d.type == Type::Float || d.type == Type::Int) {
      if (!(std::isinf(d.range.lo) && std::isinf(d.range.hi))) o << "  range: " << d.range.describe();
    }
    if (!d.choices.empty()) {
      o << "  choices:";
      for (auto c : d.choices) o << " " << c;
    }
    if ((d.models & kRunnableModels) != kRunnableModels) {  // the models this version runs
      o << "  only with run.model =";
      if (d.models & kHydrostatic) o << " \"hydrostatic\"";
      if (d.models & kFluid) o << " \"fluid\"";
      if (d.models & kForced) o << " \"forced\"";
      if (d.models & kCoupled) o << " \"coupled\"";
    }
    o << "\n      " << d.help << "\n";
  }
  return o.str();
}

}  // namespace sl::config
