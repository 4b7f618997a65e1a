// PLIC reconstruction of F_s (thesis 3.2.1): normals from height functions (columns of 7 cells
// along the dominant normal direction) where the columns are complete, Youngs' centred 3×3(×3)
// gradient elsewhere, plane constant from the analytic inverse (Scardovelli & Zaleski 2000);
// initial water regions, solid-aware equivalent fractions in cut cells, and E/S/F labels.
#include "solver/surface/vof.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace sl {

namespace {

inline int wrap_clamp(int i, int n, bool periodic) {
  if (periodic) {
    i %= n;
    return i < 0 ? i + n : i;
  }
  return std::clamp(i, 0, n - 1);
}

// Water below level `top` of the open part of `box` (m³).
double open_volume(const geo::Aabb& box, const std::vector<geo::ConvexPiece>& pieces) {
  double v = box.volume();
  if (!(v > 0.0)) return 0.0;
  for (const auto& p : pieces)
    if (p.bounds.overlaps(box)) v -= geo::clipped_volume(box, p);
  return std::max(v, 0.0);
}

geo::Aabb cell_box(const Grid& g, int i, int j, int k) {
  geo::Aabb b;
  b.lo = Vec3(g.x().face(i), g.y().face(j), g.z().face(k));
  b.hi = Vec3(g.x().face(i + 1), g.y().face(j + 1), g.z().face(k + 1));
  return b;
}

geo::Aabb intersect(const geo::Aabb& a, const geo::Aabb& b) {
  geo::Aabb r;
  r.lo = a.lo.cwiseMax(b.lo);
  r.hi = a.hi.cwiseMin(b.hi);
  return r;
}

}  // namespace

const char* face_label_name(SurfaceFaceLabel l) {
  static const char* names[] = {"FF", "FS", "SS", "SE", "EE", "FB", "SB", "EB", "BB"};
  return names[static_cast<int>(l)];
}

void fill_water_boxes(const Grid& g, const Apertures& ap, const std::vector<geo::Aabb>& boxes,
                      const std::vector<geo::ConvexPiece>& pieces, Vof& vof) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  vof.Fs.fill(0.0);
  vof.planes_current = false;
#pragma omp parallel for collapse(2) schedule(static, surface_rows_per_chunk(g))
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const geo::Aabb cb = cell_box(g, i, j, k);
        double v = 0.0;
        for (const auto& b : boxes) {
          const geo::Aabb ib = intersect(cb, b);
          if (ib.empty() || !(ib.volume() > 0.0)) continue;
          v += open_volume(ib, pieces);
        }
        vof.Fs(i, j, k) = std::clamp(v / g.cell_volume(i, j, k), 0.0, ap.Fb(i, j, k));
      }
}

void fill_water_level(const Grid& g, const Apertures& ap, double level, const std::vector<geo::ConvexPiece>& pieces,
                      Vof& vof) {
  geo::Aabb b;
  b.lo = Vec3(g.x().lo() - 1.0, g.y().lo() - 1.0, g.z().lo() - 1.0);
  b.hi = Vec3(g.x().hi() + 1.0, g.y().hi() + 1.0, level);
  fill_water_boxes(g, ap, {b}, pieces, vof);
}

void equivalent_fraction(const Grid& g, const Field& open_fraction, Vof& vof) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double tol = vof.opt.plane_tol, minFb = vof.opt.min_Fb;
  const std::vector<geo::ConvexPiece>* pieces = vof.pieces;
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double Fb = open_fraction(i, j, k), Fs = vof.Fs(i, j, k);
        double c;
        const double ftol = vof.opt.full_tol;
        if (Fb < minFb) {
          c = 0.0;
        } else if (ftol > 0.0 && (Fs >= (1.0 - ftol) * Fb || Fs <= ftol * Fb)) {
          c = Fs >= (1.0 - ftol) * Fb ? 1.0 : 0.0;
        } else if (Fb >= 1.0 - 1e-14 || pieces == nullptr) {
          c = Fs / Fb;
        } else {
          const double cf = Fs / Fb;
          // full or empty up to round-off of the whole cell's volume: a sliver of open volume
          // (F_b ~ 1e-5 behind a moving hull) that is full to 1e-16 has cf = 1 − 1e-11 and
          // must not become an interface cell with a level low in the uncut cube
          if (cf <= tol || cf >= 1.0 - tol || Fb - Fs <= tol || Fs <= tol) {
            c = Fb - Fs <= tol ? 1.0 : (Fs <= tol ? 0.0 : cf);
          } else {
            // level η in [z_lo, z_hi] with |open ∩ {z <= η}| = F_s V: the open volume below η is
            // monotone and piecewise cubic in η, so false position with the Illinois halving
            // (bracketing, superlinear) finds it in ~10 clips of the cell instead of bisection's
            // 50; against the pieces that reach into the cell only (a sectioned hull has hundreds)
            const geo::Aabb cb = cell_box(g, i, j, k);
            thread_local std::vector<const geo::ConvexPiece*> near;
            near.clear();
            for (const auto& p : *pieces)
              if (p.bounds.overlaps(cb)) near.push_back(&p);
            const double V = g.cell_volume(i, j, k), target = Fs * V;
            auto below = [&](double eta) {
              geo::Aabb sub = cb;
              sub.hi.z() = eta;
              double v = sub.volume();
              for (const geo::ConvexPiece* p : near)
                if (p->bounds.overlaps(sub)) v -= geo::clipped_volume(sub, *p);
              return std::max(v, 0.0) - target;
            };
            double lo = cb.lo.z(), hi = cb.hi.z(), flo = -target, fhi = Fb * V - target, eta = 0.5 * (lo + hi);
            int side = 0;
            for (int it = 0; it < 100 && hi - lo > 1e-15 * (1.0 + std::abs(hi)); ++it) {
              eta = fhi > flo ? (lo * fhi - hi * flo) / (fhi - flo) : 0.5 * (lo + hi);
              if (!(eta > lo && eta < hi)) eta = 0.5 * (lo + hi);
              const double f = below(eta);
              if (std::abs(f) <= 1e-15 * V) break;
              if (f < 0.0) {
                lo = eta;
                flo = f;
                if (side == -1) fhi *= 0.5;
                side = -1;
              } else {
                hi = eta;
                fhi = f;
                if (side == 1) flo *= 0.5;
                side = 1;
              }
              eta = 0.5 * (lo + hi);
            }
            c = (eta - cb.lo.z()) / (cb.hi.z() - cb.lo.z());
          }
        }
        vof.c(i, j, k) = std::clamp(c, 0.0, 1.0);
      }
}

void reconstruct(const Grid& g, const Field& open_fraction, Vof& vof, const Comm* comm) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  const double tol = vof.opt.plane_tol, minFb = vof.opt.min_Fb;
  const bool use_hf = vof.opt.height_functions;
  int hf_count = 0, y_count = 0;
  // A slab of a grid split over ranks: the columns reach 3 cells beyond its ends that are no
  // walls, into the neighbours' planes (Comm::exchange_band); a slab is never a 2D grid.
  const bool slab = comm != nullptr && comm->size() > 1;
  constexpr int kBand = 3;
  if (slab) comm->require_slab_width(kBand, "reconstruct (the height-function columns)");
  const bool two_d = g.is_2d() && !slab;
  const bool open_lo = slab && comm->slab_end(0), open_hi = slab && comm->slab_end(1);
  std::vector<double> cv_lo, cv_hi, of_lo, of_hi;
  if (slab) {
    comm->exchange_band(vof.c, kBand, cv_lo, cv_hi);
    comm->exchange_band(open_fraction, kBand, of_lo, of_hi);
  }
  const std::size_t band_rows = g.sy() * static_cast<std::size_t>(nz + 2 * Grid::ng);
  // Storage-index access: OF/CV at index q; a cell three or more cells from every edge of the
  // grid (along the directions it has) reaches all its stencil cells (Youngs' 3×3(×3), the
  // height functions' 7-cell columns one cell aside) without clamping or wrapping, by strides.
  const double* OF = open_fraction.data();
  const double* CV = vof.c.data();
  // OF and c of a (possibly out-of-range) cell: clamped at walls (zero gradient), wrapped if
  // periodic, from the band beyond a slab's end that is no wall.
  auto sample = [&](std::array<int, 3> q, double& of, double& cv) {
    q[1] = wrap_clamp(q[1], n[1], per[1]);
    q[2] = wrap_clamp(q[2], n[2], per[2]);
    if ((open_lo && q[0] < 0) || (open_hi && q[0] >= nx)) {
      const bool low = q[0] < 0;
      const std::size_t p = static_cast<std::size_t>(low ? q[0] + kBand : q[0] - nx);
      const std::size_t r = static_cast<std::size_t>(q[1] + Grid::ng) + g.sy() * static_cast<std::size_t>(q[2] + Grid::ng);
      of = (low ? of_lo : of_hi)[p * band_rows + r];
      cv = (low ? cv_lo : cv_hi)[p * band_rows + r];
      return;
    }
    q[0] = wrap_clamp(q[0], n[0], per[0]);
    const std::size_t c = g.idx(q[0], q[1], q[2]);
    of = OF[c];
    cv = CV[c];
  };
  // the index along axis d of cell q after the clamp or wrap of sample() (beyond a slab's open
  // end: as it is), and the width of that cell along d
  auto index_along = [&](int d, int qd) {
    if (d == 0 && ((open_lo && qd < 0) || (open_hi && qd >= nx))) return qd;
    return wrap_clamp(qd, n[static_cast<std::size_t>(d)], per[static_cast<std::size_t>(d)]);
  };
  auto width_along = [&](int d, int qd) {
    return d == 0 && slab && (qd < 0 || qd > nx - 1) ? comm->x_width(qd) : g.axis(d).h(qd);
  };
  const std::array<std::ptrdiff_t, 3> str{1, static_cast<std::ptrdiff_t>(g.stride(1)), static_cast<std::ptrdiff_t>(g.stride(2))};
  auto has_plane_at = [&](std::size_t q) {
    const double cc = CV[q];
    return OF[q] >= minFb && cc > tol && cc < 1.0 - tol;
  };
  auto deep_in = [&](int t, int nn) { return t >= 3 && t <= nn - 4; };
  // The planes are stored row by row in index order: count each row's interface cells, then
  // each row writes its planes from its offset.
  std::vector<std::int64_t>& offset = vof.row_offset;
  offset.assign(static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz) + 1, 0);
  auto row = [&](int j, int k) { return static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j); };
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      std::int64_t m = 0;
      const std::size_t r0 = g.idx(0, j, k);
      for (int i = 0; i < nx; ++i) m += has_plane_at(r0 + static_cast<std::size_t>(i)) ? 1 : 0;
      offset[row(j, k) + 1] = m;
    }
  for (std::size_t r = 1; r < offset.size(); ++r) offset[r] += offset[r - 1];
  if (offset.back() > std::numeric_limits<std::int32_t>::max())
    throw std::runtime_error("reconstruct: more interface cells than a 32-bit plane index holds");
  vof.planes.resize(static_cast<std::size_t>(offset.back()));
  // Each thread takes a contiguous range of rows of equal work (an interface cell weighs as much
  // as kInterfaceWeight other cells): balanced, and the rows stay with the thread that touched
  // them in the statically scheduled passes before (advection, fractions), in its cache.
  constexpr double kInterfaceWeight = 64.0;
  const std::size_t rows = offset.size() - 1;
  auto work = [&](std::size_t r) { return kInterfaceWeight * static_cast<double>(offset[r]) + static_cast<double>(r) * nx; };
#pragma omp parallel reduction(+ : hf_count, y_count)
  {
#ifdef _OPENMP
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
#else
    const int tid = 0, nt = 1;
#endif
    auto split = [&](int q) {  // first row whose preceding work reaches the share q/nt
      if (q >= nt) return rows;
      const double target = work(rows) * q / nt;
      std::size_t lo = 0, hi = rows;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (work(mid) < target) lo = mid + 1; else hi = mid;
      }
      return lo;
    };
    const std::size_t row_end = split(tid + 1);
    for (std::size_t rw = split(tid); rw < row_end; ++rw) {
      const int k = static_cast<int>(rw / static_cast<std::size_t>(ny)), j = static_cast<int>(rw % static_cast<std::size_t>(ny));
      std::int64_t next = offset[rw];
      const std::size_t r0 = g.idx(0, j, k);
      const bool deep_jk = deep_in(j, ny) && deep_in(k, nz);
      for (int i = 0; i < nx; ++i) {
        const std::size_t c0 = r0 + static_cast<std::size_t>(i);
        vof.plane_id.data()[c0] = -1;
        if (!has_plane_at(c0)) continue;
        const double cc = CV[c0];
        const bool deep = deep_jk && (two_d || deep_in(i, nx));
        // OF and c of the cell at offset (di, dj, dk): by strides deep inside, else sample()
        auto get = [&](int di, int dj, int dk, double& of, double& cv) {
          if (deep) {
            const std::size_t q = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c0) + di * str[0] + dj * str[1] + dk * str[2]);
            of = OF[q];
            cv = CV[q];
            return;
          }
          sample({i + di, j + dj, k + dk}, of, cv);
        };
        // c of a neighbour; a closed neighbour takes the value of the centre column at its
        // height (offset (0, 0, dk)), else the centre's: a level interface against a wall or a
        // slope keeps a vertical normal.
        auto C = [&](int di, int dj, int dk) {
          double of, cv;
          get(di, dj, dk, of, cv);
          if (of >= minFb) return cv;
          get(0, 0, dk, of, cv);
          if (of >= minFb) return cv;
          return cc;
        };
        // Youngs: centred differences of c averaged with weights (1, 2, 1) across (index space).
        static constexpr int w[3] = {1, 2, 1};
        std::array<double, 3> grad{0.0, 0.0, 0.0};
        if (two_d) {
          for (int o = -1; o <= 1; ++o) {
            grad[1] += w[o + 1] * (C(0, 1, o) - C(0, -1, o));
            grad[2] += w[o + 1] * (C(0, o, 1) - C(0, o, -1));
          }
        } else {
          // the 26 neighbours once each (the three differences read each of them twice)
          double nb[3][3][3];
          for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b)
              for (int e = -1; e <= 1; ++e) nb[a + 1][b + 1][e + 1] = (a | b | e) == 0 ? cc : C(a, b, e);
          auto N = [&](int a, int b, int e) { return nb[a + 1][b + 1][e + 1]; };
          for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b) {
              const double ww = w[a + 1] * w[b + 1];
              grad[0] += ww * (N(1, a, b) - N(-1, a, b));
              grad[1] += ww * (N(a, 1, b) - N(a, -1, b));
              grad[2] += ww * (N(a, b, 1) - N(a, b, -1));
            }
        }
        std::array<double, 3> nrm{-grad[0], -grad[1], -grad[2]};
        if (std::abs(nrm[0]) + std::abs(nrm[1]) + std::abs(nrm[2]) == 0.0) nrm = {0.0, 0.0, 1.0};
        bool hf_ok = false;
        if (use_hf) {
          // dominant direction of the Youngs normal
          const int dd = vof::dominant_axis(nrm, two_d);
          const std::size_t dds = static_cast<std::size_t>(dd);
          const bool fluid_low = nrm[dds] > 0.0;  // n points out of the fluid
          const std::array<int, 3> base{i, j, k};
          const Axis& axd = g.axis(dd);
          // column height (m) at transverse offset t1 along d1 (d1 < 0: the cell's own column)
          auto column = [&](int d1, int t1, double& H) {
            H = 0.0;
            for (int s = -3; s <= 3; ++s) {
              std::array<int, 3> off{0, 0, 0};
              off[dds] += s;
              if (d1 >= 0) off[static_cast<std::size_t>(d1)] += t1;
              double of, cv, h;
              get(off[0], off[1], off[2], of, cv);
              if (deep) {
                h = axd.h(base[dds] + s);
              } else {
                h = width_along(dd, index_along(dd, base[dds] + off[dds]));
              }
              if (of < minFb) return false;
              if (s == -3 && !(fluid_low ? cv >= 1.0 - tol : cv <= tol)) return false;
              if (s == 3 && !(fluid_low ? cv <= tol : cv >= 1.0 - tol)) return false;
              H += cv * h;
            }
            return true;
          };
          std::array<double, 3> hn{0.0, 0.0, 0.0};
          hn[dds] = (fluid_low ? 1.0 : -1.0) * axd.h(base[dds]);
          hf_ok = true;
          double H0;
          if (!column(-1, 0, H0)) hf_ok = false;
          for (int t = 0; t < 3 && hf_ok; ++t) {
            if (t == dd || (two_d && t == 0)) continue;
            const std::size_t ts = static_cast<std::size_t>(t);
            const Axis& ax = g.axis(t);
            const int it = base[ts];
            // a neighbouring column exists unless a domain wall is next to the cell
            const bool has_lo = per[ts] || it > 0 || (ts == 0 && open_lo);
            const bool has_hi = per[ts] || it < n[ts] - 1 || (ts == 0 && open_hi);
            double Hm = H0, Hp = H0, xm = ax.centre(it), xp = ax.centre(it);
            if (has_lo) {
              if (!column(t, -1, Hm)) { hf_ok = false; break; }
              xm = ax.centre(it - 1);
            }
            if (has_hi) {
              if (!column(t, 1, Hp)) { hf_ok = false; break; }
              xp = ax.centre(it + 1);
            }
            const double slope = xp > xm ? (Hp - Hm) / (xp - xm) : 0.0;
            hn[ts] = -slope * ax.h(it);
          }
          if (hf_ok) nrm = hn;
        }
        if (hf_ok) ++hf_count; else ++y_count;
        if (two_d) nrm[0] = 0.0;
        const double s = std::abs(nrm[0]) + std::abs(nrm[1]) + std::abs(nrm[2]);
        for (double& x : nrm) x /= s;
        vof.plane_id.data()[c0] = static_cast<std::int32_t>(next);
        vof.planes[static_cast<std::size_t>(next++)] = vof::PlicPlane{nrm, vof::plane_alpha(nrm, cc)};
      }
    }
  }
  vof.stats.hf_normals = hf_count;
  vof.stats.youngs_normals = y_count;
  if (slab) exchange_ghost_planes(g, *comm, vof);
}

void exchange_ghost_planes(const Grid& g, const Comm& comm, Vof& vof) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  comm.exchange_ghosts(vof.c);  // Vof::plane of a cell without a plane reads its c
  // per (j, k) row the 4 records of Comm::exchange_ends: the west neighbour's last plane of
  // cells, this rank's first and last, the east neighbour's first
  struct Rec {
    double n0, n1, n2, alpha, has;
  };
  const std::size_t rows = static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  std::vector<Rec> rec(4 * rows, Rec{0.0, 0.0, 0.0, 0.0, 0.0});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::size_t r = static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j);
      for (int side = 0; side < 2; ++side) {
        const int i = side == 0 ? 0 : nx - 1;
        if (vof.plane_id(i, j, k) < 0) continue;
        const vof::PlicPlane p = vof.plane(i, j, k);
        rec[4 * r + 1 + static_cast<std::size_t>(side)] = Rec{p.n[0], p.n[1], p.n[2], p.alpha, 1.0};
      }
    }
  comm.exchange_ends(rec.data(), sizeof(Rec), rows);
  const bool open[2] = {comm.slab_end(0), comm.slab_end(1)};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::size_t r = static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j);
      for (int side = 0; side < 2; ++side) {
        const int i = side == 0 ? -1 : nx;
        const Rec& q = rec[4 * r + (side == 0 ? 0 : 3)];
        std::int32_t id = -1;
        if (open[side] && q.has != 0.0) {
          id = static_cast<std::int32_t>(vof.planes.size());
          vof.planes.push_back(vof::PlicPlane{{q.n0, q.n1, q.n2}, q.alpha});
        }
        vof.plane_id(i, j, k) = id;
      }
    }
}

void equivalent_fraction(const Grid& g, const Apertures& ap, Vof& vof) { equivalent_fraction(g, ap.Fb, vof); }

void reconstruct(const Grid& g, const Apertures& ap, Vof& vof, const Comm* comm) { reconstruct(g, ap.Fb, vof, comm); }

void relabel(const Grid& g, const Apertures& ap, Vof& vof, const Comm* comm) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  // a slab's ends that are no walls: the ghost cells beyond them are the neighbours' cells
  const bool slab = comm != nullptr && comm->size() > 1;
  if (slab) comm->require_slab_width(3, "relabel");
  const bool open_lo = slab && comm->slab_end(0), open_hi = slab && comm->slab_end(1);
  if (slab) comm->exchange_ghosts(vof.Fs);
  const double etol = vof.opt.empty_tol, minFb = vof.opt.min_Fb;
  const double *FB = ap.Fb.data(), *FS = vof.Fs.data();
  auto empty_at = [&](std::ptrdiff_t c) { return FS[c] <= etol * FB[c]; };
  auto empty = [&](int i, int j, int k) { return empty_at(static_cast<std::ptrdiff_t>(g.idx(i, j, k))); };
  // neighbour across face side (d, hi) if that face is open; false otherwise
  auto neighbour = [&](int i, int j, int k, int d, int hi, std::array<int, 3>& q) {
    q = {i, j, k};
    const std::size_t ds = static_cast<std::size_t>(d);
    q[ds] += hi ? 1 : -1;
    const bool open_end = d == 0 && (hi ? open_hi : open_lo);
    if ((q[ds] < 0 || q[ds] >= n[ds]) && !open_end) {
      if (!per[ds]) return false;
      q[ds] = wrap_clamp(q[ds], n[ds], true);
    }
    const Field& A = d == 0 ? ap.Ax : (d == 1 ? ap.Ay : ap.Az);
    std::array<int, 3> f{i, j, k};
    if (!hi) f[ds] -= 1;
    if (!(A(f[0], f[1], f[2]) > 0.0)) return false;
    return ap.Fb(q[0], q[1], q[2]) >= minFb;
  };
  // Storage indices: a cell one or more cells from every edge (along the directions the grid
  // has) finds its face-neighbours by strides; the others take the general test above.
  const double* Ad[3] = {ap.Ax.data(), ap.Ay.data(), ap.Az.data()};
  std::array<std::ptrdiff_t, 3> sd{};
  int dims = 0;  // the directions with more than one cell, and their strides
  std::array<int, 3> dir{};
  for (int d = 0; d < 3; ++d)
    if (n[static_cast<std::size_t>(d)] > 1) {
      dir[static_cast<std::size_t>(dims)] = d;
      sd[static_cast<std::size_t>(dims++)] = static_cast<std::ptrdiff_t>(g.stride(d));
    }
  auto inner = [](int t, int nn) { return nn == 1 || (t >= 1 && t <= nn - 2); };
  std::uint8_t* LB = vof.cell_label.data();
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t r0 = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
      const bool inner_jk = inner(j, ny) && inner(k, nz);
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = r0 + i;
        std::uint8_t l;
        if (FB[c] < minFb) {
          l = kCellX;
        } else if (empty_at(c)) {
          l = kCellE;
        } else {
          l = kCellF;
          if (inner_jk && inner(i, nx)) {
            for (int m = 0; m < dims && l == kCellF; ++m) {
              const std::ptrdiff_t s = sd[static_cast<std::size_t>(m)];
              const double* A = Ad[dir[static_cast<std::size_t>(m)]];
              for (int hi = 0; hi < 2; ++hi) {
                const std::ptrdiff_t q = hi ? c + s : c - s, f = hi ? c : c - s;
                if (A[f] > 0.0 && FB[q] >= minFb && empty_at(q)) {
                  l = kCellS;
                  break;
                }
              }
            }
          } else {
            for (int d = 0; d < 3 && l == kCellF; ++d)
              for (int hi = 0; hi < 2; ++hi) {
                std::array<int, 3> q;
                if (neighbour(i, j, k, d, hi, q) && empty(q[0], q[1], q[2])) {
                  l = kCellS;
                  break;
                }
              }
          }
        }
        LB[c] = l;
      }
    }
  if (slab) comm->exchange_ghosts(vof.cell_label);
}

SurfaceFaceLabel face_label(const Grid& g, const Apertures& ap, const Vof& vof, int d, int i, int j, int k,
                            const Comm* comm) {
  const std::array<int, 3> n{g.nx(), g.ny(), g.nz()};
  const std::size_t ds = static_cast<std::size_t>(d);
  const bool periodic = g.axis(d).periodic();
  // cells f and f+1 along d (wrapped if periodic, absent beyond a wall; beyond a slab's end that
  // is no wall, the ghost cell)
  const bool slab_x = comm != nullptr && d == 0;
  std::array<int, 3> L{i, j, k}, R{i, j, k};
  R[ds] += 1;
  bool hasL = L[ds] >= 0 || (slab_x && comm->slab_end(0)), hasR = R[ds] < n[ds] || (slab_x && comm->slab_end(1));
  if (periodic) {
    L[ds] = wrap_clamp(L[ds], n[ds], true);
    R[ds] = wrap_clamp(R[ds], n[ds], true);
    hasL = hasR = true;
  }
  const Field& A = d == 0 ? ap.Ax : (d == 1 ? ap.Ay : ap.Az);
  int lL = hasL ? static_cast<int>(vof.cell_label(L[0], L[1], L[2])) : static_cast<int>(kCellX);
  int lR = hasR ? static_cast<int>(vof.cell_label(R[0], R[1], R[2])) : static_cast<int>(kCellX);
  if (!(hasL && hasR && A(i, j, k) > 0.0)) {
    // closed face: the open side against a boundary
    if (lL == kCellX) lL = lR;
    lR = kCellX;
  }
  const int a = lL, b = lR;
  const bool ba = a == kCellX, bb = b == kCellX;
  if (ba && bb) return kFaceBB;
  if (ba || bb) {
    const int o = ba ? b : a;
    return o == kCellF ? kFaceFB : (o == kCellS ? kFaceSB : kFaceEB);
  }
  const int lo = std::max(a, b), hi = std::min(a, b);  // F=2 > S=1 > E=0
  if (lo == kCellF && hi == kCellF) return kFaceFF;
  if (lo == kCellF && hi == kCellS) return kFaceFS;
  if (lo == kCellS && hi == kCellS) return kFaceSS;
  if (hi == kCellE && lo != kCellE) return kFaceSE;
  return kFaceEE;
}

double water_volume(const Grid& g, const Comm& comm, const Vof& vof) {
  return comm.sum_cells([&](int i, int j, int k) { return vof.Fs(i, j, k) * g.cell_volume(i, j, k); });
}

double min_fraction(const Grid&, const Comm& comm, const Vof& vof) {
  return -comm.max_cells([&](int i, int j, int k) { return -vof.Fs(i, j, k); });
}

double max_excess(const Grid&, const Comm& comm, const Apertures& ap, const Vof& vof) {
  return comm.max_cells([&](int i, int j, int k) { return vof.Fs(i, j, k) - ap.Fb(i, j, k); });
}

}  // namespace sl
