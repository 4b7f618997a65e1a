// Forced heave of a half-submerged circular cylinder in deep water (issue #11, must-show 4):
// added mass and radiation damping against Ursell (1949) / Vugts (1968).
//
// 2D (one x cell of width Lx; the 64-gon prism spans beyond it), cylinder radius R = 0.0762 m,
// axis in the still water level z = 0, moved as z(t) = a r(t) sin(ωt) with a smooth ramp r(t)
// (r = sin²(πt/(2 T_ramp)) for t < T_ramp, then 1). The tank: half-width W = n_free λ + n_zone λ,
// damping zones (solver/flow/sponge.hpp) of n_zone λ at both y ends, depth ≥ λ/2, λ = 2πg/ω².
// The grid is uniform (h = R/rh) in a box around the body and stretches geometrically (ratio
// `growth`) to h_far = λ/cells_per_lambda in y and below the body in z.
//
// The vertical force per unit length F(t) = F_z/Lx (raw, and median-filtered as a check) is
// reduced two ways, both fitted over the last whole periods with motion::fit_harmonic:
//  - "hs": minus the exact hydrostatic force ρ g V_sub(t)/Lx of the polygon at its pose
//    (clipped below z = 0), restoring 0: the radiation force alone;
//  - "lin": the whole force, restoring c = ρ g 2R (linear waterplane of the circle).
// Nondimensional: a* = m_a/(ρ π R²/2), b* = b/(ρ π R²/2) √(R/g) (the CSVs' headers).
//
// Usage: validation_heave [--omega 0.5,0.8,1.1] [--rh 10] [--spp 600] [--periods 8] [--ramp 2]
//        [--fit-skip 4] [--amp 0.05] [--free 3] [--zone 2] [--cpl 25] [--rate 1.5] [--growth 1.08]
//        [--out DIR] [--series]
// --rate is the zone's outer rate in units of ω (the sponge study's best rate ≈ 1.5 √(g k) = 1.5 ω
// in deep water).
#include "geometry/convex.hpp"
#include "geometry/prism.hpp"
#include "motion/harmonic_fit.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace sl;

constexpr double kR = 0.0762, kG = 9.81, kRho = 1000.0;

// A polygon prism along x (geo::polygon_prism) as a moving body.
MovingBody polygon_prism(int sides, double R, double half_len) {
  geo::PrismPiece pr = geo::polygon_prism(sides, R, half_len);
  return MovingBody{{std::move(pr.piece)}, {std::move(pr.vertices)}};
}

// Faces of one symmetric-or-not axis: uniform h0 on [f_lo, f_hi] (f_lo on a face), growing by
// `ratio` per cell outward until h_far, then h_far, out to lo and hi (the last cell adjusted).
std::vector<double> graded_faces(double lo, double hi, double f_lo, double f_hi, double h0, double h_far, double ratio) {
  std::vector<double> mid;
  const int n0 = static_cast<int>(std::lround((f_hi - f_lo) / h0));
  for (int i = 0; i <= n0; ++i) mid.push_back(f_lo + i * h0);
  std::vector<double> up, down;
  double x = f_lo + n0 * h0, h = h0;
  while (x < hi - 1e-12) {
    h = std::min(h * ratio, h_far);
    double nx = x + h;
    if (nx > hi - 0.3 * h) nx = hi;
    up.push_back(nx);
    x = nx;
  }
  x = f_lo;
  h = h0;
  while (x > lo + 1e-12) {
    h = std::min(h * ratio, h_far);
    double nx = x - h;
    if (nx < lo + 0.3 * h) nx = lo;
    down.push_back(nx);
    x = nx;
  }
  std::vector<double> f(down.rbegin(), down.rend());
  f.insert(f.end(), mid.begin(), mid.end());
  f.insert(f.end(), up.begin(), up.end());
  return f;
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::atof(tok.c_str()));
  return v;
}

struct Params {
  std::vector<double> omega_star{0.5, 0.8, 1.1};
  double rh = 10.0;           // R/h near the body
  double spp = 600.0;         // steps per period
  double periods = 8.0;       // simulated periods
  double ramp = 2.0;          // ramp periods
  double fit_skip = 4.0;      // fit from this many periods on
  double amp = 0.05;          // a/R
  double free_lambda = 3.0;   // free tank half-width (λ)
  double zone_lambda = 2.0;   // damping zone length (λ)
  double cpl = 25.0;          // far-field cells per wavelength
  double rate = 1.5;          // zone rate (units of ω)
  double growth = 1.08;       // geometric growth ratio of the graded grid
  double depth_lambda = 0.5;  // depth (λ), at least 6 R
  int sides = 64;
  std::string out = "out/validation/heave";
  bool series = false;
};

struct Result {
  double ws = 0.0, omega = 0.0, lambda = 0.0;
  int ny = 0, nz = 0, steps = 0;
  double width = 0.0, depth = 0.0, zone = 0.0, rate = 0.0, dt = 0.0;
  double a_hs = 0.0, b_hs = 0.0, a_lin = 0.0, b_lin = 0.0, a_filt = 0.0, b_filt = 0.0;
  double a_half = 0.0, b_half = 0.0;  // hs, radiation force stamped at t + dt/2
  double resid_hs = 0.0;              // rms residual of the hs fit / its first-harmonic amplitude
  double a_early = 0.0, b_early = 0.0;  // hs over the window one period earlier (drift check)
  double vol_err = 0.0, seconds = 0.0;
  int fit_periods = 0;
  int shortened = 0;  // steps shortened below T/spp by the CFL or body limit
};

Result run(const Params& P, double ws) {
  Result r;
  r.ws = ws;
  const double w = ws * std::sqrt(kG / kR), T = 2.0 * M_PI / w, lam = 2.0 * M_PI * kG / (w * w);
  r.omega = w;
  r.lambda = lam;
  const double a = P.amp * kR, h0 = kR / P.rh, h_far = std::max(h0, lam / P.cpl);
  const double zone = P.zone_lambda * lam, W = P.free_lambda * lam + zone;
  const double depth = std::max(P.depth_lambda * lam, 6.0 * kR);
  // y: uniform over |y| <= 1.6 R; z: uniform from -1.4 R to the top 1.5 R, the still level z = 0 at
  // 0.5 of a cell (the top of the body reaches R + a = 1.1 R; 2D, nothing is computed in the air).
  const double yf = std::ceil(1.6 * P.rh) * h0;
  std::vector<double> fy = graded_faces(-W, W, -yf, yf, h0, h_far, P.growth);
  const double zf_lo = -(std::ceil(1.4 * P.rh) + 0.5) * h0, zf_hi = (std::ceil(1.5 * P.rh) + 0.5) * h0;
  std::vector<double> fz = graded_faces(-depth, zf_hi, zf_lo, zf_hi, h0, h_far, P.growth);
  const double Lx = 0.1;
  const Grid g(Axis::uniform(1, -0.5 * Lx, 0.5 * Lx), Axis::from_faces(fy), Axis::from_faces(fz));
  r.ny = g.ny();
  r.nz = g.nz();
  r.width = 2.0 * W;
  r.depth = depth;
  r.zone = zone;
  Comm comm(g);
  FluidProps fluid;
  fluid.rho = kRho;
  fluid.g = Vec3(0.0, 0.0, -kG);
  FreeSurfaceOptions opt;
  opt.sponge.length[1] = {zone, zone};
  opt.sponge.rate = P.rate * w;
  r.rate = opt.sponge.rate;
  opt.pressure_filter = true;
  // vertex radius giving the polygon the circle's area π R²
  const double Rv = kR * std::sqrt(2.0 * M_PI / (P.sides * std::sin(2.0 * M_PI / P.sides)));
  MovingBody body = polygon_prism(P.sides, Rv, 1.0);
  auto ramp = [&](double t, double& rv, double& dr) {
    const double Tr = P.ramp * T;
    if (Tr <= 0.0 || t >= Tr) {
      rv = 1.0;
      dr = 0.0;
      return;
    }
    const double s = std::sin(0.5 * M_PI * t / Tr);
    rv = s * s;
    dr = M_PI / Tr * s * std::cos(0.5 * M_PI * t / Tr);
  };
  auto state = [&](double t) {
    double rv, dr;
    ramp(t, rv, dr);
    RigidState s;
    s.x = Vec3(0.0, 0.0, a * rv * std::sin(w * t));
    s.v = Vec3(0.0, 0.0, a * (dr * std::sin(w * t) + rv * w * std::cos(w * t)));
    return s;
  };
  FreeSurfaceFlow flow(g, comm, {}, body, state(0.0), FlowBoundary::walls(g), fluid, opt);
  fill_water_level(g, flow.apertures(), 0.0, flow.solid_pieces(), flow.vof());
  flow.initialise();
  const double V0 = water_volume(g, comm, flow.vof());
  auto Vsub = [&]() {
    double v = 0.0;
    for (const auto& p : flow.body_pieces())
      v += geo::clip(p, {{Vec3(0, 0, 1), 0.0}, {Vec3(1, 0, 0), 0.5 * Lx}, {Vec3(-1, 0, 0), 0.5 * Lx}}).volume();
    return v;
  };
  const double dt = T / P.spp;
  r.dt = dt;
  const double t_end = P.periods * T;
  const int steps = static_cast<int>(std::lround(P.periods * P.spp));  // nominal
  std::vector<double> ts, th, Fraw, Ffilt, Frad;
  ts.reserve(steps);
  FILE* ser = nullptr;
  if (P.series) {
    char name[256];
    std::snprintf(name, sizeof name, "%s/series_w%.2f.csv", P.out.c_str(), ws);
    ser = std::fopen(name, "w");
    if (ser) std::fprintf(ser, "t,z,F_raw_per_m,F_filt_per_m,F_hs_per_m\n");
  }
  const double t0 = omp_get_wtime();
  double t = 0.0;
  int n = 0, shortened = 0;
  while (t < t_end - 1e-9 * T) {
    // the nominal step T/spp, shortened when the CFL number (0.5) or the body's motion (half a
    // cell) asks for it; the fit takes any spacing
    const double lim = std::min(0.999 * flow.cfl_dt(0.5), flow.body_dt(state(t), 0.5));
    double dtn = std::min({dt, lim, t_end - t});
    if (dtn < dt && t_end - t > dt) ++shortened;
    if (t_end - t - dtn < 1e-3 * dt) dtn = t_end - t;
    const RigidState next = state(t + dtn);
    const FreeSurfaceStats st = flow.step(dtn, next);
    ++n;
    t += dtn;
    flow.set_time(t);
    if (!std::isfinite(st.wrench.raw.force.z())) {
      std::fprintf(stderr, "non-finite force at step %d\n", n);
      std::exit(2);
    }
    const double Fhs = kRho * kG * Vsub() / Lx;
    ts.push_back(t);
    th.push_back(t - 0.5 * dtn);
    Fraw.push_back(st.wrench.raw.force.z() / Lx);
    Ffilt.push_back(st.wrench.filtered.force.z() / Lx);
    Frad.push_back(Fraw.back() - Fhs);
    r.vol_err = std::max(r.vol_err, std::abs(st.volume - V0) / V0);
    if (ser) std::fprintf(ser, "%.8e,%.8e,%.8e,%.8e,%.8e\n", t, next.x.z(), Fraw.back(), Ffilt.back(), Fhs);
  }
  r.seconds = omp_get_wtime() - t0;
  r.steps = n;
  r.shortened = shortened;
  (void)steps;
  if (ser) std::fclose(ser);
  const double A = kRho * M_PI * kR * kR / 2.0, c = kRho * kG * 2.0 * kR;
  const double am = A, bm = A / std::sqrt(kR / kG);  // a* = m_a / am, b* = b / bm
  const motion::HarmonicFit hs = motion::fit_harmonic(ts, Frad, a, T, 0.0, 0.0, P.fit_skip);
  const motion::HarmonicFit hh = motion::fit_harmonic(th, Frad, a, T, 0.0, 0.0, P.fit_skip);
  const motion::HarmonicFit lin = motion::fit_harmonic(ts, Fraw, a, T, 0.0, c, P.fit_skip);
  const motion::HarmonicFit fil = motion::fit_harmonic(ts, Ffilt, a, T, 0.0, c, P.fit_skip);
  r.a_hs = hs.added_mass / am;
  r.b_hs = hs.damping / bm;
  r.a_half = hh.added_mass / am;
  r.b_half = hh.damping / bm;
  r.a_lin = lin.added_mass / am;
  r.b_lin = lin.damping / bm;
  r.a_filt = fil.added_mass / am;
  r.b_filt = fil.damping / bm;
  r.fit_periods = hs.periods;
  r.resid_hs = hs.rms_residual / std::hypot(hs.in_phase, hs.quadrature);
  if (P.periods - P.fit_skip >= 2.0) {
    // the same fit over a window that ends one period earlier: its drift shows transients/reflections
    std::vector<double> t2, f2;
    for (std::size_t q = 0; q < ts.size(); ++q)
      if (ts[q] <= (P.periods - 1.0) * T + 1e-9) {
        t2.push_back(ts[q]);
        f2.push_back(Frad[q]);
      }
    const motion::HarmonicFit e = motion::fit_harmonic(t2, f2, a, T, 0.0, 0.0, P.fit_skip - 1.0);
    r.a_early = e.added_mass / am;
    r.b_early = e.damping / bm;
  }
  return r;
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
    if (k == "--omega") P.omega_star = parse_list(val());
    else if (k == "--rh") P.rh = std::atof(val().c_str());
    else if (k == "--spp") P.spp = std::atof(val().c_str());
    else if (k == "--periods") P.periods = std::atof(val().c_str());
    else if (k == "--ramp") P.ramp = std::atof(val().c_str());
    else if (k == "--fit-skip") P.fit_skip = std::atof(val().c_str());
    else if (k == "--amp") P.amp = std::atof(val().c_str());
    else if (k == "--free") P.free_lambda = std::atof(val().c_str());
    else if (k == "--zone") P.zone_lambda = std::atof(val().c_str());
    else if (k == "--cpl") P.cpl = std::atof(val().c_str());
    else if (k == "--rate") P.rate = std::atof(val().c_str());
    else if (k == "--growth") P.growth = std::atof(val().c_str());
    else if (k == "--depth") P.depth_lambda = std::atof(val().c_str());
    else if (k == "--sides") P.sides = std::atoi(val().c_str());
    else if (k == "--out") P.out = val();
    else if (k == "--series") P.series = true;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 1;
    }
  }
  std::filesystem::create_directories(P.out);
  std::printf("forced heave, half-submerged cylinder R = %.4f m, a = %.3f R, R/h = %.1f, %g steps/period, %g periods "
              "(ramp %g, fit from %g), %d-gon of area pi R^2, threads %d\n",
              kR, P.amp, P.rh, P.spp, P.periods, P.ramp, P.fit_skip, P.sides, omp_get_max_threads());
  std::vector<Result> res;
  for (double ws : P.omega_star) {
    const Result r = run(P, ws);
    res.push_back(r);
    std::printf("w* %.2f: lambda %.3f m, tank %.3f m wide (zones %.3f m each, rate %.2f 1/s = %.2f w), depth %.3f m, "
                "grid %d x %d, dt %.2e s, %d steps (%d shortened), %.1f s, volume drift %.1e\n",
                r.ws, r.lambda, r.width, r.zone, r.rate, r.rate / r.omega, r.depth, r.ny, r.nz, r.dt, r.steps, r.shortened, r.seconds,
                r.vol_err);
    std::printf("   a* hs %.4f (t+dt/2 %.4f, one period earlier %.4f, lin %.4f, filtered lin %.4f)   b* hs %.4f "
                "(t+dt/2 %.4f, earlier %.4f, lin %.4f, filtered lin %.4f)   fit %d periods, rel. residual %.3f\n",
                r.a_hs, r.a_half, r.a_early, r.a_lin, r.a_filt, r.b_hs, r.b_half, r.b_early, r.b_lin, r.b_filt,
                r.fit_periods, r.resid_hs);
    std::fflush(stdout);
  }
  const std::string csv = P.out + "/heave.csv";
  FILE* f = std::fopen(csv.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", csv.c_str());
    return 1;
  }
  std::fprintf(f, "# forced heave, R = %.4f m, a/R = %.3f, R/h = %.1f, %g steps/period, %g periods, fit from %g; "
                  "a* = m_a/(rho pi R^2/2), b* = b/(rho pi R^2/2) sqrt(R/g); hs: minus exact hydrostatics, "
                  "lin: restoring rho g 2R\n",
          kR, P.amp, P.rh, P.spp, P.periods, P.fit_skip);
  std::fprintf(f, "omega_star,omega,lambda,ny,nz,width,depth,zone,rate,dt,steps,a_hs,b_hs,a_half,b_half,a_early,b_early,"
                  "a_lin,b_lin,a_filt,b_filt,resid,vol_err,seconds,shortened\n");
  for (const Result& r : res)
    std::fprintf(f, "%.4f,%.5f,%.5f,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5e,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.2e,%.2f,%d\n",
                 r.ws, r.omega, r.lambda, r.ny, r.nz, r.width, r.depth, r.zone, r.rate, r.dt, r.steps, r.a_hs, r.b_hs,
                 r.a_half, r.b_half, r.a_early, r.b_early, r.a_lin, r.b_lin, r.a_filt, r.b_filt, r.resid_hs, r.vol_err,
                 r.seconds, r.shortened);
  std::fclose(f);
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}
