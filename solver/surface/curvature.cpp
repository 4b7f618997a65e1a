// Height-function curvature; see curvature.hpp.
#include "solver/surface/curvature.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sl {

namespace {

// First and second derivative at x0 from values at x− < x0 < x+ (non-uniform, second order).
inline void derivatives(double Hm, double H0, double Hp, double xm, double x0, double xp, double& d1, double& d2) {
  const double hm = x0 - xm, hp = xp - x0;
  d1 = ((Hp - H0) * hm / hp + (H0 - Hm) * hp / hm) / (hm + hp);
  d2 = 2.0 * ((Hp - H0) / hp - (H0 - Hm) / hm) / (hm + hp);
}

}  // namespace

CurvatureStats interface_curvature(const Grid& g, const Apertures& ap, const Vof& vof, Field& kappa, Field& scratch) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const bool two_d = g.is_2d();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  const double tol = vof.opt.plane_tol, minFb = vof.opt.min_Fb;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Field& hf = scratch;
  int n_hf = 0, n_avg = 0, n_none = 0;
  auto interface = [&](int i, int j, int k) {
    const double c = vof.c(i, j, k);
    return ap.Fb(i, j, k) >= minFb && c > tol && c < 1.0 - tol;
  };
  // fn(q) for the cells of the 3×3(×3) block around (i, j, k) inside the domain
  auto for_block = [&](int i, int j, int k, auto&& fn) {
    for (int c = -1; c <= 1; ++c)
      for (int b = -1; b <= 1; ++b)
        for (int a = two_d ? 0 : -1; a <= (two_d ? 0 : 1); ++a) {
          const int q0 = i + a, q1 = j + b, q2 = k + c;
          if (q0 < 0 || q0 >= nx || q1 < 0 || q1 >= ny || q2 < 0 || q2 >= nz) continue;
          fn(q0, q1, q2);
        }
  };
  // Pass 1: height-function curvature where the columns are complete (NaN elsewhere).
#pragma omp parallel for collapse(2) schedule(static, surface_rows_per_chunk(g)) reduction(+ : n_hf)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        hf(i, j, k) = nan;
        if (!interface(i, j, k)) continue;
        const std::array<double, 3> nrm = vof.plane(i, j, k).n;
        const int dd = vof::dominant_axis(nrm, two_d);
        const std::size_t ds = static_cast<std::size_t>(dd);
        const bool water_low = nrm[ds] > 0.0;  // n points out of the water
        const std::array<int, 3> base{i, j, k};
        // transverse directions (one in 2D)
        int ta = -1, tb = -1;
        for (int t = two_d ? 1 : 0; t < 3; ++t) {
          if (t == dd) continue;
          if (ta < 0) ta = t; else tb = t;
        }
        // transverse offset o along t: the index and the coordinate of the column's centre
        // (a wall mirrors the cell itself: index clamped, coordinate reflected)
        auto offset = [&](int t, int o, int& idx, double& x) {
          const Axis& ax = g.axis(t);
          const int i0 = base[static_cast<std::size_t>(t)];
          const int q = i0 + o;
          if (q >= 0 && q < n[static_cast<std::size_t>(t)]) {
            idx = q;
            x = ax.centre(q);
          } else if (per[static_cast<std::size_t>(t)]) {
            idx = (q + n[static_cast<std::size_t>(t)]) % n[static_cast<std::size_t>(t)];
            x = ax.centre(i0) + o * 0.5 * (ax.h(i0) + ax.h(idx));
          } else {
            idx = i0;
            x = o < 0 ? 2.0 * ax.face(0) - ax.centre(0) : 2.0 * ax.face(n[static_cast<std::size_t>(t)]) - ax.centre(i0);
          }
        };
        // column height (m) at transverse indices
        auto column = [&](std::array<int, 3> q, double& H) {
          H = 0.0;
          for (int s = -3; s <= 3; ++s) {
            std::array<int, 3> r = q;
            int v = base[ds] + s;
            if (v < 0 || v >= n[ds]) {
              if (!per[ds]) return false;
              v = (v + n[ds]) % n[ds];
            }
            r[ds] = v;
            if (ap.Fb(r[0], r[1], r[2]) < minFb) return false;
            const double cv = vof.c(r[0], r[1], r[2]);
            if (s == -3 && !(water_low ? cv >= 1.0 - tol : cv <= tol)) return false;
            if (s == 3 && !(water_low ? cv <= tol : cv >= 1.0 - tol)) return false;
            H += cv * g.axis(dd).h(v);
          }
          return true;
        };
        double kap = nan;
        if (tb < 0) {  // 2D
          std::array<double, 3> H{}, x{};
          bool ok = true;
          for (int o = -1; o <= 1 && ok; ++o) {
            int idx;
            offset(ta, o, idx, x[static_cast<std::size_t>(o + 1)]);
            std::array<int, 3> q = base;
            q[static_cast<std::size_t>(ta)] = idx;
            ok = column(q, H[static_cast<std::size_t>(o + 1)]);
          }
          if (ok) {
            double h1, h2;
            derivatives(H[0], H[1], H[2], x[0], x[1], x[2], h1, h2);
            kap = -h2 / std::pow(1.0 + h1 * h1, 1.5);
          }
        } else {  // 3D: 3×3 columns
          std::array<std::array<double, 3>, 3> H{};
          std::array<double, 3> xa{}, xb{};
          std::array<int, 3> ia{}, ib{};
          for (int o = -1; o <= 1; ++o) {
            offset(ta, o, ia[static_cast<std::size_t>(o + 1)], xa[static_cast<std::size_t>(o + 1)]);
            offset(tb, o, ib[static_cast<std::size_t>(o + 1)], xb[static_cast<std::size_t>(o + 1)]);
          }
          bool ok = true;
          for (int a = 0; a < 3 && ok; ++a)
            for (int b = 0; b < 3 && ok; ++b) {
              std::array<int, 3> q = base;
              q[static_cast<std::size_t>(ta)] = ia[static_cast<std::size_t>(a)];
              q[static_cast<std::size_t>(tb)] = ib[static_cast<std::size_t>(b)];
              ok = column(q, H[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)]);
            }
          if (ok) {
            double ha, haa, hb, hbb;
            derivatives(H[0][1], H[1][1], H[2][1], xa[0], xa[1], xa[2], ha, haa);
            derivatives(H[1][0], H[1][1], H[1][2], xb[0], xb[1], xb[2], hb, hbb);
            const double hab = (H[2][2] - H[2][0] - H[0][2] + H[0][0]) / ((xa[2] - xa[0]) * (xb[2] - xb[0]));
            kap = -(haa * (1.0 + hb * hb) + hbb * (1.0 + ha * ha) - 2.0 * hab * ha * hb) /
                  std::pow(1.0 + ha * ha + hb * hb, 1.5);
          }
        }
        if (std::isfinite(kap)) {
          double hmin = g.y().h(j);
          hmin = std::min(hmin, g.z().h(k));
          if (!two_d) hmin = std::min(hmin, g.x().h(i));
          kap = std::clamp(kap, -1.0 / hmin, 1.0 / hmin);
          ++n_hf;
        }
        hf(i, j, k) = kap;
      }
  // Pass 2: every cell takes its own value, or the mean of the values around it if it is an
  // interface cell or next to one; 0 elsewhere.
#pragma omp parallel for collapse(2) schedule(static, surface_rows_per_chunk(g)) reduction(+ : n_avg, n_none)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double own = hf(i, j, k);
        if (std::isfinite(own)) {
          kappa(i, j, k) = own;
          continue;
        }
        const bool self_interface = interface(i, j, k);
        double s = 0.0;
        int m = 0;
        bool near_interface = self_interface;
        for_block(i, j, k, [&](int q0, int q1, int q2) {
          const double v = hf(q0, q1, q2);
          if (std::isfinite(v)) {
            s += v;
            ++m;
          }
          if (!near_interface && interface(q0, q1, q2)) near_interface = true;
        });
        if (near_interface && m > 0) {
          kappa(i, j, k) = s / m;
          ++n_avg;
        } else {
          kappa(i, j, k) = self_interface ? nan : 0.0;  // NaN: pass 3
        }
      }
  // Pass 3: interface cells still without a value (no height function within one cell, e.g.
  // slivers of a coarse sphere) take the mean of the values of pass 2 around them, else 0.
#pragma omp parallel for collapse(2) schedule(static, surface_rows_per_chunk(g)) reduction(+ : n_avg, n_none)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!std::isnan(kappa(i, j, k))) continue;  // hf is read below only where κ is NaN
        double s = 0.0;
        int m = 0;
        for_block(i, j, k, [&](int q0, int q1, int q2) {
          const double v = kappa(q0, q1, q2);
          if (!std::isnan(v) && interface(q0, q1, q2)) {
            s += v;
            ++m;
          }
        });
        hf(i, j, k) = m > 0 ? s / m : 0.0;
        if (m > 0) ++n_avg; else ++n_none;
      }
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (std::isnan(kappa(i, j, k))) kappa(i, j, k) = hf(i, j, k);
  return {n_hf, n_avg, n_none};
}

}  // namespace sl
