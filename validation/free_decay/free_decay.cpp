// Free heave decay of a half-submerged circular cylinder in deep water (issue must-show "free heave
// decay"): the body moved by the coupled step (app/coupled_step.hpp, as app/model_coupled.cpp
// drives it) under gravity and the flow's pressure wrench, released at rest with its axis `lift`
// R above the still water level, z = 0, where a body of half the water's density floats.
//
// 2D: one x cell of width Lx = 0.1 m; the hull (geo::PrismHull, a 64-gon of the circle's area
// π R², R = 0.0762 m) spans |x| <= 1 m, so the flow's wrench (per slice) is scaled by L/Lx = 20
// to the hull, whose mass is ρ_b π R² L, ρ_b = 500 kg/m³. The tank is validation/heave's at the
// natural frequency ω_n (λ = 2πg/ω_n²) but wider: half-width 5 λ free (heave: 3 λ) + 2 λ damping
// zone, depth max(λ/2, 6R), h = R/10 near the body growing by 8 % a cell to λ/25; the zones' outer
// rate 1.5 ω_n. The release sends out a long, fast disturbance (the sinking body's net
// displacement) that the zones, tuned to ω_n, partly return: with 3 λ it lifts the body's mean by
// ~0.005 R from t ≈ 1.5 s, as much as the decayed oscillation, and the third period's zero
// crossings are lost (README.md).
// δt: the coupled model's rule (CFL 0.5 on the volume fluxes, halving/doubling, at most half a
// cell of hull motion) capped at T_n/spp.
//
// Reference (linear, one degree of freedom): ω_n from ω² (m + a33(ω)) = ρ g 2R L with Ursell's
// a*(ω*) (a33 = a* ρ π R²/2 L), solved by fixed-point iteration; ζ = b33/(2 (m + a33) ω_n),
// b33 = b* ρ π R²/2 L / √(R/g), Ursell's b* at ω_n; damped period T_d = 2π/(ω_n √(1 − ζ²)); the
// ratio of successive peaks of one sign exp(−ζ ω_n T_d), of successive extrema exp(−ζ ω_n T_d/2).
//
// Output: DIR/free_decay.csv (per step: t, z_G, y_G, heel, coupling iterations, pressure solves,
// pressure iterations, relative volume error, F_z on the hull, δt) and DIR/free_decay_summary.csv
// (key,value: the measured period and decay ratios beside the linear estimates).
//
// Usage: validation_free_decay [--out DIR] [--rh 10] [--t-end 2.5] [--spp 600] [--lift 0.1]
//        [--free 5] [--zone 2] [--cpl 25] [--rate 1.5] [--growth 1.08] [--sides 64] [--cfl 0.5]
//        [--coupling quasi-simultaneous|aitken|relaxed] [--data DIR]
#include "app/coupled_step.hpp"
#include "geometry/prism_hull.hpp"
#include "motion/hydrostatic.hpp"
#include "solver/flow/cfl.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace sl;

constexpr double kR = 0.0762, kG = 9.81, kRho = 1000.0, kRhoBody = 500.0;
constexpr double kLx = 0.1, kHalfLen = 1.0;  // slice width; hull half length

struct Params {
  std::string out = "out/validation/free_decay";
  std::string data = "/work/shared/validation-data";
  double rh = 10.0, t_end = 2.5, spp = 600.0, lift = 0.1;
  double free_lambda = 5.0, zone_lambda = 2.0, cpl = 25.0, rate = 1.5, growth = 1.08, depth_lambda = 0.5;
  double cfl = 0.5;
  int sides = 64;
  std::string coupling = "quasi-simultaneous";
};

// Faces: uniform h0 on [f_lo, f_hi], growing by `ratio` a cell outward to h_far, out to lo, hi.
std::vector<double> graded_faces(double lo, double hi, double f_lo, double f_hi, double h0, double h_far, double ratio) {
  std::vector<double> f;
  double x = f_lo, h = h0;
  while (x > lo + 1e-12) {
    h = std::min(h * ratio, h_far);
    x = x - h < lo + 0.3 * h ? lo : x - h;
    f.push_back(x);
  }
  std::reverse(f.begin(), f.end());
  const int n0 = static_cast<int>(std::lround((f_hi - f_lo) / h0));
  for (int i = 0; i <= n0; ++i) f.push_back(f_lo + i * h0);
  x = f.back();
  h = h0;
  while (x < hi - 1e-12) {
    h = std::min(h * ratio, h_far);
    x = x + h > hi - 0.3 * h ? hi : x + h;
    f.push_back(x);
  }
  return f;
}

// One source's (ω*, value) points of a validation-data CSV, sorted by ω*.
std::vector<std::pair<double, double>> load_curve(const std::string& path, const std::string& source) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(1);
  }
  std::vector<std::pair<double, double>> pts;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(source + ",", 0) != 0) continue;
    std::stringstream ss(line.substr(source.size() + 1));
    double w = 0.0, v = 0.0;
    char comma = 0;
    if (ss >> w >> comma >> v) pts.emplace_back(w, v);
  }
  std::sort(pts.begin(), pts.end());
  return pts;
}

double interp(const std::vector<std::pair<double, double>>& c, double x) {
  if (x <= c.front().first) return c.front().second;
  if (x >= c.back().first) return c.back().second;
  const auto it = std::lower_bound(c.begin(), c.end(), std::make_pair(x, -1e300));
  const auto& [x1, y1] = *it;
  const auto& [x0, y0] = *(it - 1);
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

struct Crossings {
  std::vector<double> t;           // zero crossings of z − z_ref (linear interpolation)
  std::vector<double> ext, t_ext;  // extrema between them (the release first), parabolic refinement
};

Crossings analyse(const std::vector<double>& t, const std::vector<double>& z, double z_ref) {
  Crossings c;
  c.ext.push_back(z.front() - z_ref);
  c.t_ext.push_back(t.front());
  std::size_t seg = 0;  // first sample of the current half cycle
  for (std::size_t i = 1; i < z.size(); ++i) {
    const double a = z[i - 1] - z_ref, b = z[i] - z_ref;
    if ((a > 0.0) != (b > 0.0)) {
      c.t.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
      if (c.t.size() >= 2) {  // the extremum of the half cycle that just ended
        std::size_t k = seg;
        for (std::size_t j = seg; j < i; ++j)
          if (std::abs(z[j] - z_ref) > std::abs(z[k] - z_ref)) k = j;
        double tv = t[k], zv = z[k] - z_ref;
        if (k > 0 && k + 1 < z.size()) {  // parabola through three samples (any spacing)
          const double t0 = t[k - 1] - t[k], t2 = t[k + 1] - t[k];
          const double z0 = z[k - 1] - z_ref, z1 = zv, z2 = z[k + 1] - z_ref;
          const double d0 = (z0 - z1) / t0, d2 = (z2 - z1) / t2;
          const double A = (d2 - d0) / (t2 - t0), B = d0 - A * t0;
          if (A != 0.0) {
            const double s = -B / (2.0 * A);
            if (s > t0 && s < t2) {
              tv = t[k] + s;
              zv = z1 + B * s + A * s * s;
            }
          }
        }
        c.ext.push_back(zv);
        c.t_ext.push_back(tv);
      }
      seg = i;
    }
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  Params P;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "missing value for %s\n", k.c_str());
        std::exit(1);
      }
      return argv[++i];
    };
    auto num = [&]() { return std::atof(val().c_str()); };
    if (k == "--out") P.out = val();
    else if (k == "--data") P.data = val();
    else if (k == "--rh") P.rh = num();
    else if (k == "--t-end") P.t_end = num();
    else if (k == "--spp") P.spp = num();
    else if (k == "--lift") P.lift = num();
    else if (k == "--free") P.free_lambda = num();
    else if (k == "--zone") P.zone_lambda = num();
    else if (k == "--cpl") P.cpl = num();
    else if (k == "--rate") P.rate = num();
    else if (k == "--growth") P.growth = num();
    else if (k == "--depth") P.depth_lambda = num();
    else if (k == "--cfl") P.cfl = num();
    else if (k == "--sides") P.sides = std::atoi(val().c_str());
    else if (k == "--coupling") P.coupling = val();
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 1;
    }
  }
  std::filesystem::create_directories(P.out);

  // --- linear reference from Ursell's coefficients
  const auto ua = load_curve(P.data + "/half_cylinder_heave_added_mass.csv", "ursell");
  const auto ub = load_curve(P.data + "/half_cylinder_heave_damping.csv", "ursell");
  if (ua.size() < 2 || ub.size() < 2) {
    std::fprintf(stderr, "no Ursell points in %s\n", P.data.c_str());
    return 1;
  }
  const double L = 2.0 * kHalfLen, A = 0.5 * M_PI * kR * kR;  // immersed area per unit length
  const double mass = kRhoBody * M_PI * kR * kR * L;           // the polygon's area is π R²
  const double mu = mass / (kRho * A * L);                     // m / (ρ A L) = 1 here
  double ws = 0.9;                                             // ω* = ω √(R/g)
  for (int it = 0; it < 100; ++it) ws = std::sqrt(4.0 / (M_PI * (mu + interp(ua, ws))));
  const double a_star = interp(ua, ws), b_star = interp(ub, ws);
  const double wn = ws * std::sqrt(kG / kR), Tn = 2.0 * M_PI / wn;
  const double zeta = b_star / (2.0 * (mu + a_star) * ws);
  const double Td = Tn / std::sqrt(1.0 - zeta * zeta);
  const double ratio_lin = std::exp(-zeta * wn * Td);
  const double lam = 2.0 * M_PI * kG / (wn * wn);

  // --- grid and tank (validation/heave's at ω_n)
  const double h0 = kR / P.rh, h_far = std::max(h0, lam / P.cpl);
  const double zone = P.zone_lambda * lam, W = P.free_lambda * lam + zone;
  const double depth = std::max(P.depth_lambda * lam, 6.0 * kR);
  const double yf = std::ceil(1.6 * P.rh) * h0;
  const double zf_lo = -(std::ceil(1.4 * P.rh) + 0.5) * h0, zf_hi = (std::ceil(1.5 * P.rh) + 0.5) * h0;
  const Grid g(Axis::uniform(1, -0.5 * kLx, 0.5 * kLx), Axis::from_faces(graded_faces(-W, W, -yf, yf, h0, h_far, P.growth)),
               Axis::from_faces(graded_faces(-depth, zf_hi, zf_lo, zf_hi, h0, h_far, P.growth)));
  const Comm comm(g);
  FluidProps fluid;
  fluid.rho = kRho;
  fluid.g = Vec3(0.0, 0.0, -kG);
  FreeSurfaceOptions opt;
  opt.sponge.length[1] = {zone, zone};
  opt.sponge.rate = P.rate * wn;
  // as the coupled model (app/case_setup.cpp) for a moving hull: the momentum rate of a control
  // volume under 5 % open, and the velocities of faces under 5 % open (extrapolation, limit)
  opt.momentum.min_cv_fraction = 0.05;
  opt.extrapolation_min_aperture = 0.05;

  // --- the hull and its launch (phase 3 from the release, at rest)
  const double Rv = kR * std::sqrt(2.0 * M_PI / (P.sides * std::sin(2.0 * M_PI / P.sides)));  // area π R²
  const geo::PrismHull hull(P.sides, Rv, kHalfLen);
  motion::LaunchParams lp;
  const double ix = kR / std::sqrt(2.0), iyz = std::sqrt(kR * kR / 4.0 + L * L / 12.0);
  lp.body = motion::BodyProperties::from_gyration(mass, ix, iyz, iyz);
  lp.gravity = kG;
  lp.z_water = 0.0;
  lp.stop_on_contact = false;
  lp.start_free = true;
  lp.free_start = RigidState{};
  lp.free_start.x = Vec3(0.0, 0.0, P.lift * kR);
  lp.position_update = motion::PositionUpdate::new_velocity;
  lp.coupling.method = P.coupling == "relaxed"  ? motion::CouplingMethod::relaxed
                       : P.coupling == "aitken" ? motion::CouplingMethod::aitken
                                                : motion::CouplingMethod::quasi_simultaneous;
  lp.coupling.omega0 = 1.0;
  lp.coupling.tol = 1e-6;    // numerics.coupling_tol's default
  lp.coupling.max_iter = 30; // numerics.coupling_max_iter's default
  const double dt_max = Tn / P.spp;
  lp.dt_max = dt_max;
  const RigidState start = lp.free_start;
  motion::HydrostaticParams hp;  // still water before the first step (Archimedes, no damping)
  hp.rho = kRho;
  hp.gravity = kG;
  hp.z_water = 0.0;
  Wrench last_fluid = motion::HydrostaticWrench(hull, hp)(start);
  motion::Launch launch(lp, hull, [&](const RigidState&) { return last_fluid; }, nullptr);

  FreeSurfaceFlow flow(g, comm, {}, MovingBody{hull.body_pieces(), hull.body_piece_vertices()}, start,
                       FlowBoundary::walls(g), fluid, opt);
  fill_water_level(g, flow.apertures(), 0.0, flow.solid_pieces(), flow.vof());
  flow.initialise();
  const double V0 = water_volume(g, comm, flow.vof());
  const double scale = L / kLx;
  CoupledStep step(flow, launch, scale, false);
  // mass conservation's level in the closed tank once the body has settled (a diagnostic)
  const double A_half = hull.cut_at(Vec3::Zero(), Quat::Identity(), 0.0).volume / L;
  const double A_rel = hull.cut_at(start.x, start.q, 0.0).volume / L;
  const double level_rise = (A_half - A_rel) / (2.0 * W);

  std::printf("free heave decay, half-submerged cylinder R = %.4f m, rho_b = %.0f kg/m^3, released %.3f R above "
              "equilibrium; R/h = %.1f, grid %d x %d, tank %.3f m wide (zones %.3f m), depth %.3f m, dt <= T_n/%g, "
              "coupling %s, threads %d\n",
              kR, kRhoBody, P.lift, P.rh, g.ny(), g.nz(), 2.0 * W, zone, depth, P.spp, P.coupling.c_str(),
              omp_get_max_threads());
  std::printf("linear estimate (Ursell): omega* %.4f (a* %.4f, b* %.4f), omega_n %.4f 1/s, T_n %.4f s, zeta %.4f, "
              "T_d %.4f s, peak ratio per period %.4f\n",
              ws, a_star, b_star, wn, Tn, zeta, Td, ratio_lin);
  std::fflush(stdout);

  const std::string csv = P.out + "/free_decay.csv";
  FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", csv.c_str());
    return 1;
  }
  std::fprintf(f, "# free heave decay, R = %.4f m, rho_b = %.0f, lift %.3f R, R/h %.1f, grid %d x %d; z_G: axis "
                  "height above the still water level (m); F_z: fluid force on the whole hull (N)\n",
               kR, kRhoBody, P.lift, P.rh, g.ny(), g.nz());
  std::fprintf(f, "t,z_G,y_G,heel,coupling_iterations,pressure_solves,pressure_iterations,volume_error_rel,F_z,dt\n");
  std::fprintf(f, "%.8e,%.10e,%.6e,%.6e,0,0,0,0,%.8e,0\n", 0.0, start.x.z(), start.x.y(), 0.0, last_fluid.force.z());

  TimeStepControl control;
  control.cfl_max = P.cfl;
  control.cfl_small = 0.4 * P.cfl;
  control.dt_max = dt_max;
  const double dt_diff = diffusive_dt_limit(g, fluid.nu);
  double dt = std::min({1e-4, dt_max, dt_diff}), dt_cfl = 1e300;
  std::vector<double> ts{0.0}, zs{start.x.z()};
  long n = 0, iter_sum = 0, solve_sum = 0, unconverged = 0;
  int iter_max = 0, solve_max = 0;
  double vol_max = 0.0;
  const double w0 = omp_get_wtime();
  std::string stop;
  while (flow.time() < P.t_end - 1e-12) {
    dt = step.hull_dt(std::min({dt, 0.999 * dt_cfl, dt_diff, dt_max}));
    const double h = std::min(dt, P.t_end - flow.time());
    const CoupledStepReport rep = step.advance(h);
    last_fluid = launch.samples().back().hydro;
    ++n;
    const FreeSurfaceStats& st = flow.stats();
    const RigidState& b = launch.state();
    const motion::CouplingReport& cr = launch.coupling_report();
    if (!b.x.allFinite() || !std::isfinite(st.volume) || !std::isfinite(flow.max_wet_velocity())) {
      stop = "non-finite state at step " + std::to_string(n);
      break;
    }
    if (!cr.converged) ++unconverged;
    iter_sum += cr.iterations;
    iter_max = std::max(iter_max, cr.iterations);
    solve_sum += rep.pressure_solves;
    solve_max = std::max(solve_max, rep.pressure_solves);
    const double verr = (st.volume - V0) / V0;
    vol_max = std::max(vol_max, std::abs(verr));
    const double heel = 2.0 * std::atan2(b.q.x(), b.q.w());
    std::fprintf(f, "%.8e,%.10e,%.6e,%.6e,%d,%d,%d,%.3e,%.8e,%.6e\n", flow.time(), b.x.z(), b.x.y(), heel,
                 cr.iterations, rep.pressure_solves, st.pressure.iterations, verr, last_fluid.force.z(), h);
    ts.push_back(flow.time());
    zs.push_back(b.x.z());
    if (!launch.failure().empty()) {
      stop = "launch failure: " + launch.failure();
      break;
    }
    if (!st.pressure.converged) {
      stop = "pressure solver did not converge at step " + std::to_string(n);
      break;
    }
    const double cfl_unit = cfl_number_flux(g, comm, flow.apertures(), flow.state(), flow.vof().Fs, 1e-3, 1.0);
    dt_cfl = cfl_unit > 0.0 ? P.cfl / cfl_unit : 1e300;
    if (cfl_unit * h > 2.0) {
      stop = "CFL number > 2 at step " + std::to_string(n);
      break;
    }
    dt = control.next(dt, cfl_unit * dt, dt_diff);
    if (n % 200 == 0) {
      std::printf("  t %.3f s  z_G/R %+.5f  step %ld  dt %.2e  iterations %d  wall %.0f s\n", flow.time(), b.x.z() / kR, n,
                  h, cr.iterations, omp_get_wtime() - w0);
      std::fflush(stdout);
    }
  }
  std::fclose(f);
  const double wall = omp_get_wtime() - w0;

  // --- analysis: the period from the zero crossings (3 periods = 6 crossings), the peak ratios
  auto summarise = [&](double z_ref, double& period, int& periods, std::vector<double>& ratios, std::vector<double>& half) {
    const Crossings c = analyse(ts, zs, z_ref);
    periods = std::min<int>(3, (static_cast<int>(c.t.size()) - 1) / 2);
    period = periods > 0 ? (c.t[2 * periods] - c.t[0]) / periods : 0.0;
    ratios.clear();
    half.clear();
    for (std::size_t k = 0; k + 2 < c.ext.size(); ++k) ratios.push_back(c.ext[k + 2] / c.ext[k]);
    for (std::size_t k = 0; k + 1 < c.ext.size(); ++k) half.push_back(-c.ext[k + 1] / c.ext[k]);
    return c;
  };
  double period = 0.0, period_rise = 0.0;
  int periods = 0, periods_rise = 0;
  std::vector<double> ratios, half, ratios_rise, half_rise;
  const Crossings c = summarise(0.0, period, periods, ratios, half);
  summarise(level_rise, period_rise, periods_rise, ratios_rise, half_rise);
  const double mean_iter = n > 0 ? static_cast<double>(iter_sum) / n : 0.0;
  const double mean_solve = n > 0 ? static_cast<double>(solve_sum) / n : 0.0;

  std::printf("%s t = %.3f s in %ld steps, %.1f s wall\n", stop.empty() ? "reached" : ("STOPPED (" + stop + ") at").c_str(),
              flow.time(), n, wall);
  std::printf("period from %d zero-crossing periods: %.4f s (undamped linear T_n %.4f s: %+.2f %%; damped T_d %.4f s: "
              "%+.2f %%)\n",
              periods, period, Tn, 100.0 * (period / Tn - 1.0), Td, 100.0 * (period / Td - 1.0));
  // the period from the times of the extrema (the release at t = 0 is the first): a slow drift of
  // the mean shifts an extremum's time far less than a zero crossing's
  const int pk_periods = std::min<int>(3, (static_cast<int>(c.t_ext.size()) - 1) / 2);
  const double period_peaks = pk_periods > 0 ? (c.t_ext[2 * pk_periods] - c.t_ext[0]) / pk_periods : 0.0;
  std::printf("period from the extrema over %d periods: %.4f s (%+.2f %% against T_n)\n", pk_periods, period_peaks,
              100.0 * (period_peaks / Tn - 1.0));
  std::printf("extrema of z_G/R (t s):");
  for (std::size_t k = 0; k < c.ext.size(); ++k) std::printf(" %+.5f (%.3f)", c.ext[k] / kR, c.t_ext[k]);
  std::printf("\npeak ratios per period (same sign) vs linear %.4f:", ratio_lin);
  for (double r : ratios) std::printf(" %.4f (%+.1f %%)", r, 100.0 * (r / ratio_lin - 1.0));
  std::printf("\nhalf-cycle ratios vs linear %.4f:", std::sqrt(ratio_lin));
  for (double r : half) std::printf(" %.4f", r);
  std::printf("\nwith z_ref = the closed tank's settled level %+.2e m: period %.4f s, peak ratios", level_rise, period_rise);
  for (double r : ratios_rise) std::printf(" %.4f", r);
  std::printf("\ncoupling iterations per step: mean %.2f, max %d (%ld steps unconverged); pressure solves per step: mean "
              "%.2f, max %d; max |volume error| %.2e\n",
              mean_iter, iter_max, unconverged, mean_solve, solve_max, vol_max);

  const std::string sum = P.out + "/free_decay_summary.csv";
  FILE* s = std::fopen(sum.c_str(), "w");
  if (!s) {
    std::fprintf(stderr, "cannot write %s\n", sum.c_str());
    return 1;
  }
  std::fprintf(s, "key,value\n");
  auto kv = [&](const char* k, double v) { std::fprintf(s, "%s,%.10g\n", k, v); };
  kv("R", kR);
  kv("lift", P.lift);
  kv("z0", start.x.z());
  kv("rh", P.rh);
  kv("ny", g.ny());
  kv("nz", g.nz());
  kv("omega_star", ws);
  kv("a_star", a_star);
  kv("b_star", b_star);
  kv("omega_n", wn);
  kv("T_n", Tn);
  kv("zeta", zeta);
  kv("T_d", Td);
  kv("ratio_linear", ratio_lin);
  kv("period", period);
  kv("period_periods", periods);
  kv("period_settled_level", period_rise);
  kv("period_peaks", period_peaks);
  kv("period_peaks_periods", pk_periods);
  kv("level_rise", level_rise);
  for (std::size_t k = 0; k < ratios.size(); ++k) std::fprintf(s, "ratio_%zu,%.10g\n", k, ratios[k]);
  for (std::size_t k = 0; k < c.ext.size(); ++k) std::fprintf(s, "extremum_%zu,%.10g\nt_extremum_%zu,%.10g\n", k, c.ext[k], k, c.t_ext[k]);
  kv("steps", static_cast<double>(n));
  kv("t_reached", flow.time());
  kv("completed", stop.empty() ? 1.0 : 0.0);
  kv("iterations_mean", mean_iter);
  kv("iterations_max", iter_max);
  kv("unconverged_steps", static_cast<double>(unconverged));
  kv("solves_mean", mean_solve);
  kv("solves_max", solve_max);
  kv("volume_error_max", vol_max);
  kv("wall_seconds", wall);
  std::fclose(s);
  std::printf("wrote %s and %s\n", csv.c_str(), sum.c_str());
  return stop.empty() ? 0 : 2;
}
