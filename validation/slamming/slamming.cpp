// Wedge water entry at constant speed (issue #11, must-show 5): a 2D wedge of deadrise β enters calm
// water at V with gravity off; the peak pressure coefficient Cp_max = P_max / (½ρV²) against the
// Zhao & Faltinsen (1993) similarity solution (6.92 at 30°, 17.8 at 20°; see
// /work/shared/validation-data/README.md). Half domain y >= 0 (free-slip symmetry plane at y = 0),
// uniform cells of size h in a core around the keel and the spray root, stretched outside.
//
// Usage: validate_slamming --beta DEG --h H [--cend C] [--csv FILE] [--cfl 0.3] [--solver mgpcg]
//                          [--small-cell F]  (FreeSurfaceOptions::small_cell: merge cut cells below F)
// Every step writes t, Wagner's c(t), c/h and the peak pressure three ways:
//   cp_cells: max p over all pressure cells (the maximum of the similarity flow lies on the hull),
//   cp_cut / cp_full: the same over the cells cut by the hull (0 < F_b < 1) / the uncut ones,
//   cp_cut_med: cut cells after a per-cell 3-step median in time (value at the previous step),
//   fb_cut_peak: F_b of the cut cell holding cp_cut (are the spikes in small cut cells?),
//   cp_surf: max of pressure_at() on points 0.75 h off the wedge side (normal into the water),
//   cp_wall: max of 2 p(0.75 h) − p(1.5 h) on the same normals (linear extrapolation onto the wall),
// and the y, z of the cell maximum; run.py adds the 3-step median in time of each series
// (opt.pressure_filter acts on the wrench only, so the field's filters are computed here).
#include "solver/surface/free_surface_flow.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace sl;

namespace {

// Faces: uniform cells h over [a, b], geometric growth (ratio r, capped at hmax) outward to lo and hi.
std::vector<double> core_faces(double lo, double a, double b, double hi, double h, double r, double hmax) {
  std::vector<double> f;
  const int n = std::max(1, static_cast<int>(std::lround((b - a) / h)));
  for (int i = 0; i <= n; ++i) f.push_back(a + (b - a) * i / n);
  // below a
  std::vector<double> low;
  double x = a, s = h;
  while (x > lo + 1e-12) {
    s = std::min(s * r, hmax);
    double nx = x - s;
    if (nx - lo < 0.5 * s) nx = lo;  // merge a sliver into the last cell
    low.push_back(nx);
    x = nx;
  }
  std::vector<double> out(low.rbegin(), low.rend());
  out.insert(out.end(), f.begin(), f.end());
  x = b;
  s = h;
  while (x < hi - 1e-12) {
    s = std::min(s * r, hmax);
    double nx = x + s;
    if (hi - nx < 0.5 * s) nx = hi;
    out.push_back(nx);
    x = nx;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double beta_deg = 30.0, h = 0.01, c_end = 0.35, cfl = 0.3, small_cell = 0.0;
  std::string csv, solver = "mgpcg";
  for (int a = 1; a < argc; ++a) {
    auto val = [&]() -> const char* {
      if (a + 1 >= argc) { std::fprintf(stderr, "missing value for %s\n", argv[a]); std::exit(2); }
      return argv[++a];
    };
    if (!std::strcmp(argv[a], "--beta")) beta_deg = std::atof(val());
    else if (!std::strcmp(argv[a], "--h")) h = std::atof(val());
    else if (!std::strcmp(argv[a], "--cend")) c_end = std::atof(val());
    else if (!std::strcmp(argv[a], "--cfl")) cfl = std::atof(val());
    else if (!std::strcmp(argv[a], "--csv")) csv = val();
    else if (!std::strcmp(argv[a], "--small-cell")) small_cell = std::atof(val());
    else if (!std::strcmp(argv[a], "--solver")) solver = val();
    else { std::fprintf(stderr, "unknown argument %s\n", argv[a]); return 2; }
  }
  const double V = 1.0, rho = 1000.0, beta = beta_deg * M_PI / 180.0, tb = std::tan(beta);
  const double q = 0.5 * rho * V * V;
  const double t_end = c_end * 2.0 * tb / (M_PI * V);  // Wagner: c = π V t / (2 tan β)
  // Wedge: apex at the origin of the body frame, sides z = |y| tan β, half-width b at the top.
  const double b = 0.5, H = b * tb, L = 1.0;
  // Domain (m): y in [0, 1.5] (symmetry plane at y = 0), z in [-1.5, top]; core of uniform h:
  // y in [0, 0.5], z in [-(V t_end + 0.05), 0.15].
  const double Y = 1.5, Zlo = -1.5, Ztop = std::max(H + 0.02, 0.3);
  const double zc_lo = -(V * t_end + 0.05), zc_hi = 0.15, yc_hi = 0.5;
  const double r = 1.1, hmax = 0.1;
  std::vector<double> fy = core_faces(0.0, 0.0, yc_hi, Y, h, r, hmax);
  std::vector<double> fz = core_faces(Zlo, zc_lo, zc_hi, Ztop, h, r, hmax);
  const double slab = 0.5 * h;
  const Grid g(Axis::uniform(1, -slab, slab), Axis::from_faces(fy), Axis::from_faces(fz));
  Comm comm(g);

  geo::ConvexPiece p;
  p.planes.push_back({Vec3(0.0, 0.0, 1.0), H});
  p.planes.push_back({Vec3(0.0, std::sin(beta), -std::cos(beta)), 0.0});
  p.planes.push_back({Vec3(0.0, -std::sin(beta), -std::cos(beta)), 0.0});
  p.planes.push_back({Vec3(1.0, 0.0, 0.0), L});
  p.planes.push_back({Vec3(-1.0, 0.0, 0.0), L});
  std::vector<Vec3> vtx;
  for (double x : {-L, L}) {
    vtx.emplace_back(x, 0.0, 0.0);
    vtx.emplace_back(x, b, H);
    vtx.emplace_back(x, -b, H);
  }
  for (const Vec3& x : vtx) p.bounds.expand(x);
  MovingBody body{{p}, {vtx}};

  FluidProps fluid;
  fluid.rho = rho;
  fluid.nu = 0.0;
  fluid.g = Vec3::Zero();
  FreeSurfaceOptions opt;
  opt.momentum.gravity = false;
  opt.pressure_solver = solver;
  opt.pressure.rel_tol = 1e-10;
  opt.small_cell = small_cell;
  FlowBoundary bc = FlowBoundary::walls(g);
  for (auto& s : bc.side) s.kind = SideKind::FreeSlip;
  auto state = [&](double t) {
    RigidState s;
    s.x = Vec3(0.0, 0.0, -V * t);
    s.v = Vec3(0.0, 0.0, -V);
    return s;
  };
  FreeSurfaceFlow flow(g, comm, {}, body, state(0.0), bc, fluid, opt);
  fill_water_level(g, flow.apertures(), 0.0, flow.solid_pieces(), flow.vof());
  flow.initialise();

  std::printf("wedge beta %.1f deg, V %.2f m/s, h %.4g m, grid %d x %d (core %zu x %zu over y [0, %.2f], z [%.3f, %.2f]), "
              "domain y [0, %.2f] z [%.2f, %.3f], t_end %.4f s (c_end %.3f m = %.1f h)\n",
              beta_deg, V, h, g.ny(), g.nz(), static_cast<std::size_t>(std::lround(yc_hi / h)),
              static_cast<std::size_t>(std::lround((zc_hi - zc_lo) / h)), yc_hi, zc_lo, zc_hi, Y, Zlo, Ztop, t_end, c_end,
              c_end / h);
  std::FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (!csv.empty() && !out) { std::fprintf(stderr, "cannot write %s\n", csv.c_str()); return 1; }
  if (out)
    std::fprintf(out, "# wedge beta %.3f deg V %.3f rho %.1f h %.6g ny %d nz %d\nstep,t,dt,c_wagner,c_over_h,depth,"
                 "cp_cells,cp_cut,cp_full,cp_cut_med,cp_surf,cp_wall,y_peak,z_peak,fb_cut_peak,iters,unknowns,merged,volume\n", beta_deg, V, rho, h, g.ny(), g.nz());

  const double t0 = omp_get_wtime();
  double t = 0.0;
  int steps = 0;
  const auto& Fb = flow.apertures().Fb;
  const std::size_t ncell = static_cast<std::size_t>(g.ny()) * static_cast<std::size_t>(g.nz());
  std::vector<double> h1(ncell, 0.0), h2(ncell, 0.0);
  std::vector<unsigned char> hist_ok(ncell, 0);
  while (t < t_end - 1e-12) {
    const double dt = std::min({0.999 * flow.cfl_dt(cfl), flow.body_dt(state(t), 0.25), t_end - t, 0.25 * h / V});
    const FreeSurfaceStats st = flow.step(dt, state(t + dt));
    t += dt;
    ++steps;
    const auto& pc = flow.pressure_cells();
    const auto& P = flow.state().p;
    // cp_cells: all pressure cells; cp_cut: pressure cells cut by the hull (0 < F_b < 1); cp_full:
    // uncut pressure cells (F_b = 1); cp_cut_med: cut cells after a per-cell 3-step median in time
    // (median of p^{n-2}, p^{n-1}, p^n in cells that were pressure cells at all three, i.e. the
    // value at t^{n-1}, the thesis 3.2.3 filter applied to the field instead of the wrench).
    double pc_max = -1e300, pcut = -1e300, pfull = -1e300, pmed = -1e300, yp = 0.0, zp = 0.0, fb_cut = 0.0;
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j) {
        const std::size_t id = static_cast<std::size_t>(k) * static_cast<std::size_t>(g.ny()) + static_cast<std::size_t>(j);
        if (!pc(0, j, k)) { hist_ok[id] = 0; continue; }
        const double pv = P(0, j, k);
        if (pv > pc_max) { pc_max = pv; yp = g.y().centre(j); zp = g.z().centre(k); }
        const bool cut = Fb(0, j, k) < 1.0;
        if (cut) {
          if (pv > pcut) { pcut = pv; fb_cut = Fb(0, j, k); }
        } else {
          pfull = std::max(pfull, pv);
        }
        if (cut && hist_ok[id] >= 2) {
          const double a = h2[id], bb = h1[id], cc = pv;
          const double med = std::max(std::min(a, bb), std::min(std::max(a, bb), cc));
          pmed = std::max(pmed, med);
        }
        h2[id] = h1[id];
        h1[id] = pv;
        hist_ok[id] = static_cast<unsigned char>(std::min(2, hist_ok[id] + 1));
      }
    // points 0.75 h off the right side, normal (sin β, −cos β) into the water, every h/2 up the side
    double ps_max = -1e300, pe_max = -1e300;
    const Vec3 apex(0.0, 0.0, -V * t), nrm(0.0, std::sin(beta), -std::cos(beta));
    const Vec3 tang(0.0, std::cos(beta), std::sin(beta));
    for (double sarc = 0.0; sarc * std::cos(beta) <= b; sarc += 0.5 * h) {
      const Vec3 x = apex + sarc * tang + 0.75 * h * nrm;
      if (x.z() > zc_hi || x.y() > yc_hi) break;
      const double p1 = flow.pressure_at(x), p2 = flow.pressure_at(x + 0.75 * h * nrm);
      ps_max = std::max(ps_max, p1);
      pe_max = std::max(pe_max, 2.0 * p1 - p2);  // linear extrapolation onto the wall
    }
    const double c = M_PI * V * t / (2.0 * tb);
    if (out)
      std::fprintf(out, "%d,%.8e,%.4e,%.6e,%.4f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.5e,%.5e,%.4e,%d,%zu,%d,%.15e\n", steps, t, dt, c, c / h, V * t,
                   pc_max / q, pcut / q, pfull / q, pmed / q, ps_max / q, pe_max / q, yp, zp, fb_cut, st.pressure.iterations, st.unknowns, st.merged_cells, st.volume);
    if (!std::isfinite(pc_max)) { std::fprintf(stderr, "non-finite pressure at step %d\n", steps); return 1; }
  }
  const double wall = omp_get_wtime() - t0;
  if (out) std::fclose(out);
  std::printf("done: %d steps, %.1f s wall\n", steps, wall);
  std::printf("WALL %.3f STEPS %d NY %d NZ %d\n", wall, steps, g.ny(), g.nz());
  return 0;
}
