// Geometric, exactly conservative advection of the fluid fraction F_s ∈ [0, F_b] (the kinematic
// condition (2.52), thesis 3.2.1) by Weymouth & Yue (2010) directional splitting: per sweep
//   F_s ← F_s − (Φ_{+} − Φ_{−})/V + c₀ δt (A_+ S_+ u_+ − A_− S_− u_−)/V,   c₀ = [c > 1/2] at tⁿ,
// Φ the PLIC fluid volume in the donor's swept slab through the open face A_f S_f.
#include "solver/surface/vof.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <cmath>
#include <unordered_set>
#include <vector>

namespace sl {

namespace {

// Conservative repair of bound violations: the excess (F_s − F_b)·V, or the deficit F_s·V, goes
// to the nearest cells (breadth-first through open faces, layer by layer until the layers
// reached have room for it, at most kMaxVisited cells) in proportion to their room (F_b − F_s)V
// or F_s V, so no cell is pushed past a bound. Under water every neighbour is full, and the
// excess of a cell a moving hull squeezed must travel to the nearest cells with room, which may
// be many layers away. Serial over the (few) violating cells, in index order (deterministic for
// any thread count).
constexpr std::size_t kMaxVisited = 4096;

// The fields redistribute() works on: the whole grid's on one rank, or gathered onto rank 0.
struct Bounds {
  const Field& Fb;
  const Field* A[3];
  Field& Fs;
};

// The largest bound violation |F_s − F_b| or |F_s| (F_s > F_b or < 0) over the cells.
double max_violation(const Grid& g, const Field& Fb, const Field& Fs) {
  double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const double f = Fs(i, j, k), b = Fb(i, j, k);
        vmax = std::max(vmax, f > b ? f - b : (f < 0.0 ? -f : 0.0));
      }
  return vmax;
}

void redistribute(const Grid& g, const Bounds& B, const VofOptions& opt, VofStats& stats) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  const double tol = opt.clamp_tol, minFb = opt.min_Fb;
  const Field& Fb = B.Fb;
  Field& Fs = B.Fs;
  stats.redistributed_cells = 0;
  stats.max_violation = 0.0;
  stats.residual_violation = 0.0;
  auto violation = [&](int i, int j, int k) {
    const double fs = Fs(i, j, k), fb = Fb(i, j, k);
    if (fs > fb) return fs - fb;
    if (fs < 0.0) return fs;
    return 0.0;
  };
  std::vector<std::vector<std::array<int, 3>>> slabs(static_cast<std::size_t>(nz));
  double vmax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double v = std::abs(violation(i, j, k));
        vmax = std::max(vmax, v);
        if (v > tol) slabs[static_cast<std::size_t>(k)].push_back({i, j, k});
      }
  stats.max_violation = vmax;
  std::vector<std::array<int, 3>> front, next, visited;
  std::unordered_set<std::size_t> visit_mark;
  std::vector<double> room;
  double vres = 0.0;
  for (const auto& sl : slabs)
    for (const auto& c0 : sl) {
      const int i = c0[0], j = c0[1], k = c0[2];
      const double V = g.cell_volume(i, j, k);
      const double e = violation(i, j, k) * V;  // > 0 excess, < 0 deficit (m³)
      if (std::abs(e) <= tol * V) continue;
      ++stats.redistributed_cells;
      // breadth-first collection of cells with room
      visit_mark.clear();
      visited.assign(1, c0);
      room.assign(1, 0.0);
      front.assign(1, c0);
      double total = 0.0;
      visit_mark.insert(g.idx(i, j, k));
      for (int layer = 0; total < std::abs(e) && !front.empty() && visited.size() < kMaxVisited; ++layer) {
        next.clear();
        for (const auto& c : front)
          for (int d = 0; d < 3; ++d)
            for (int hi = 0; hi < 2; ++hi) {
              const std::size_t ds = static_cast<std::size_t>(d);
              if (n[ds] == 1) continue;
              std::array<int, 3> q = c;
              q[ds] += hi ? 1 : -1;
              if (q[ds] < 0 || q[ds] >= n[ds]) {
                if (!per[ds]) continue;
                q[ds] = (q[ds] + n[ds]) % n[ds];
              }
              std::array<int, 3> f = c;
              if (!hi) f[ds] -= 1;
              const Field& A = *B.A[d];
              // a cell the solid has covered (F_b < min_Fb, all faces closed) hands its water
              // to its face-neighbours across the closed faces
              const bool covered = Fb(c[0], c[1], c[2]) < minFb;
              if ((!covered && !(A(f[0], f[1], f[2]) > 0.0)) || Fb(q[0], q[1], q[2]) < minFb) continue;
              if (!visit_mark.insert(g.idx(q[0], q[1], q[2])).second) continue;
              const double Vq = g.cell_volume(q[0], q[1], q[2]);
              const double Fq = Fs(q[0], q[1], q[2]), Fbq = Fb(q[0], q[1], q[2]);
              const double r = std::max(0.0, e > 0 ? (Fbq - Fq) * Vq : Fq * Vq);
              visited.push_back(q);
              room.push_back(r);
              total += r;
              next.push_back(q);
            }
        front.swap(next);
      }
      if (!(total > 0.0)) {
        vres = std::max(vres, std::abs(e) / V);
        continue;
      }
      const double moved = std::min(std::abs(e), total), sgn = e > 0 ? 1.0 : -1.0;
      Fs(i, j, k) -= sgn * moved / V;
      if (moved == std::abs(e)) Fs(i, j, k) = e > 0 ? Fb(i, j, k) : 0.0;  // exactly at the bound
      for (std::size_t a = 1; a < visited.size(); ++a) {
        const auto& q = visited[a];
        Fs(q[0], q[1], q[2]) += sgn * moved * (room[a] / total) / g.cell_volume(q[0], q[1], q[2]);
      }
      vres = std::max(vres, (std::abs(e) - moved) / V);
    }
  stats.residual_violation = vres;
}

// redistribute() on a slab of a grid split over ranks: its breadth-first searches cross the slab
// ends and go on in the serial order of the violating cells, so the fields are gathered onto rank
// 0, repaired there on the whole grid exactly as one process would, and F_s scattered back. Only
// in steps with a violation above the tolerance on some rank (the test is one reduction). The
// gather moves and holds the whole grid's F_s, F_b, A_x, A_y and A_z on rank 0 (40 B per cell
// there, transient): a window of the planes the searches reach would do with less.
void redistribute_across(const Grid& g, const Comm& comm, const Apertures& ap, Vof& vof) {
  const double vmax = comm.max(max_violation(g, ap.Fb, vof.Fs));
  vof.stats.redistributed_cells = 0;
  vof.stats.residual_violation = 0.0;
  vof.stats.max_violation = vmax;
  if (!(vmax > vof.opt.clamp_tol)) return;
  const bool root = comm.rank() == 0;
  std::unique_ptr<Grid> whole;
  std::vector<Field> W;  // Fs, Fb, Ax, Ay, Az of the whole grid (rank 0)
  if (root) {
    whole = std::make_unique<Grid>(comm.whole_x_axis(), g.y(), g.z());
    W.emplace_back(*whole, Where::Cell, "F_s");
    W.emplace_back(*whole, Where::Cell, "F_b", 0.0);
    W.emplace_back(*whole, Where::FaceX, "A_x", 0.0);
    W.emplace_back(*whole, Where::FaceY, "A_y", 0.0);
    W.emplace_back(*whole, Where::FaceZ, "A_z", 0.0);
  }
  const std::size_t rows = g.sy() * static_cast<std::size_t>(g.nz() + 2 * Grid::ng);
  const Field* local[5] = {&vof.Fs, &ap.Fb, &ap.Ax, &ap.Ay, &ap.Az};
  for (int f = 0; f < 5; ++f)
    comm.gather_planes(local[f]->data(), sizeof(double), g.sx(), rows, comm.bounds(),
                       root ? W[static_cast<std::size_t>(f)].data() : nullptr, root ? whole->sx() : 0);
  VofStats st;
  comm.on_root([&] {
    // the whole grid's ghosts as one process has them: walls solid and closed, periodic images
    if (whole->x().periodic()) {
      const Comm one(*whole);
      for (Field& f : W) one.exchange_ghosts(f);
    }
    redistribute(*whole, Bounds{W[1], {&W[2], &W[3], &W[4]}, W[0]}, vof.opt, st);
  }, "redistributing the bound violations on rank 0 failed");
  comm.scatter_planes(root ? W[0].data() : nullptr, root ? whole->sx() : 0, comm.bounds(), vof.Fs.data(), sizeof(double),
                      g.sx(), rows);
  vof.stats.redistributed_cells = comm.broadcast(st.redistributed_cells);
  vof.stats.residual_violation = comm.broadcast(st.residual_violation);
}

}  // namespace

void advect(const Grid& g, const Comm& comm, const Apertures& ap, const Field& u, const Field& v, const Field& w,
            double dt, Vof& vof) {
  advect(g, comm, ap, u, v, w, dt, vof, MovingSolidStep{});
}

void advect(const Grid& g, const Comm& comm, const Apertures& ap, const Field& u, const Field& v, const Field& w,
            double dt, Vof& vof, const MovingSolidStep& moving) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  const double tol = vof.opt.plane_tol, minFb = vof.opt.min_Fb;
  // A slab of a grid split over ranks: the x sweep's fluxes through its ends that are no walls are
  // computed by the rank that holds the donor cell (its PLIC plane) and sent to the other.
  const bool slab = comm.size() > 1;
  if (slab) comm.require_slab_width(3, "advect");
  const bool open_lo = comm.slab_end(0), open_hi = comm.slab_end(1);

  const bool fresh = vof.planes_current;
  // reconstruction between sweeps: against F_bⁿ when the solid moved (see MovingSolidStep)
  const Field& Fb_sweep = moving.Fb_start ? *moving.Fb_start : ap.Fb;
  auto sweep_fraction = [&]() {
    const std::vector<geo::ConvexPiece>* own = vof.pieces;
    if (moving.pieces_start) vof.pieces = moving.pieces_start;
    equivalent_fraction(g, Fb_sweep, vof);
    vof.pieces = own;
  };
  if (!fresh) sweep_fraction();
  vof.planes_current = false;
  // c₀ = [c > 1/2] at the start of the step (WY 2010, eq. (9))
  static const char* names[3] = {"vof_flux", "vol_flux", "corr_sum"};
  std::array<Field*, 3> scratch{};
  for (std::size_t a = 0; a < 3; ++a) {
    Field* f = vof.lent_scratch[a];
    if (f == nullptr || f->size() != g.size() || &f->grid() != &g) {
      f = &vof.own_scratch[a];
      if (f->size() != g.size() || &f->grid() != &g) *f = Field(g, Where::Cell, names[a]);
    }
    scratch[a] = f;
  }
  if (vof.c0.size() != g.size() || &vof.c0.grid() != &g) vof.c0 = LabelField(g, Where::Cell, "c0", 0);
  LabelField& c0 = vof.c0;  // 0 or 1: a byte holds it exactly
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) c0(i, j, k) = vof.c(i, j, k) > 0.5 ? 1 : 0;

  std::vector<int> order;
  for (int d = g.is_2d() ? 1 : 0; d < 3; ++d) order.push_back(d);
  if (vof.step_parity) std::reverse(order.begin(), order.end());
  vof.step_parity ^= 1;

  Field& flux = *scratch[0];   // Φ at the high face of each cell (m³)
  Field& qflux = *scratch[1];  // A S u δt at the high face (m³)
  Field& corr_sum = *scratch[2];
  corr_sum.fill(0.0);
  // cell widths per direction (Axis::h) from the ghost cell −1 on, so that a cell's volume is
  // hw[0][i]·hw[1][j]·hw[2][k] (hw[a] points at cell 0)
  std::array<std::vector<double>, 3> hw_store;
  std::array<const double*, 3> hw;
  for (std::size_t a = 0; a < 3; ++a) {
    hw_store[a].resize(static_cast<std::size_t>(n[a]) + 2);
    for (int t = -1; t <= n[a]; ++t)  // beyond a slab's ends: the neighbours' cells (their images across a wrap)
      hw_store[a][static_cast<std::size_t>(t + 1)] =
          a == 0 && ((t < 0 && open_lo) || (t >= nx && open_hi)) ? comm.x_width(t) : g.axis(static_cast<int>(a)).h(t);
    hw[a] = hw_store[a].data() + 1;
  }
  // the x sweep's fluxes through a slab's ends, (Φ, q, 1 if this rank holds the donor), per (j, k)
  // the 4 records of Comm::exchange_ends: the west neighbour's east end, this rank's west end
  // (face −1), its east end (face nx − 1), the east neighbour's west end
  std::vector<std::array<double, 3>> ends;
  const std::size_t end_rows = static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  if (slab) ends.assign(4 * end_rows, {0.0, 0.0, 0.0});

  for (std::size_t s = 0; s < order.size(); ++s) {
    const int d = order[s];
    const std::size_t ds = static_cast<std::size_t>(d);
    const bool last = s + 1 == order.size();
    if (s > 0) sweep_fraction();
    if (s > 0 || !fresh) reconstruct(g, Fb_sweep, vof, &comm);
    const Field& U = d == 0 ? u : (d == 1 ? v : w);
    const Field& A = d == 0 ? ap.Ax : (d == 1 ? ap.Ay : ap.Az);
    // fluxes through the high face of every cell (face index = cell index along d), on storage
    // indices: the right cell is c + s_d, or across a periodic edge c − (n_d − 1) s_d
    const std::ptrdiff_t sd = static_cast<std::ptrdiff_t>(g.stride(d));
    const std::ptrdiff_t wrap = static_cast<std::ptrdiff_t>(n[ds] - 1) * sd;
    const double *UU = U.data(), *AA = A.data(), *FB = ap.Fb.data(), *FS = vof.Fs.data(), *CC = vof.c.data();
    double *FL = flux.data(), *QF = qflux.data();
    const double* hd = hw[ds];
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
        const double hjk = hw[1][j], hkk = hw[2][k];
        // along x on a slab, the face −1 of its open west end too (from the ghost cell)
        const int i0 = d == 0 && open_lo ? -1 : 0;
        for (int i = i0; i < nx; ++i) {
          const std::ptrdiff_t c = row + i;
          const int t = d == 0 ? i : (d == 1 ? j : k);
          double phi = 0.0, q = 0.0;
          const double Uf = UU[c], Af = AA[c];
          const bool open = t + 1 < n[ds] || per[ds] || (d == 0 && open_hi);
          // a slab end's face: this rank holds the donor (upwind) cell, or the other rank does
          const bool end = d == 0 && (i == -1 || (i == nx - 1 && open_hi));
          const bool mine = !end || (i == -1 ? !(Uf > 0.0) : Uf > 0.0);
          if (open && mine && Af > 0.0 && Uf != 0.0 && FB[c] >= minFb) {
            const std::ptrdiff_t r = t + 1 < n[ds] || !per[ds] ? c + sd : c - wrap;
            if (FB[r] >= minFb) {
              const double hi_ = hw[0][i];
              const double Vc = hi_ * hjk * hkk;  // g.cell_volume(i, j, k)
              const double S = Vc / hd[t];        // face area
              q = Af * S * Uf * dt;
              const bool from_left = Uf > 0.0;
              const std::ptrdiff_t D = from_left ? c : r;  // donor
              const int tD = from_left ? t : (t + 1 < n[ds] || !per[ds] ? t + 1 : 0);
              // the donor's volume: the cell's with the width along d of the donor's
              double VD = Vc;
              if (tD != t) {
                std::array<double, 3> hh{hi_, hjk, hkk};
                hh[ds] = hd[tD];
                VD = hh[0] * hh[1] * hh[2];
              }
              const double lam = std::min(1.0, std::abs(Uf) * dt / hd[tD]);
              const double cd = CC[D];
              double frac;
              if (cd >= 1.0 - tol) frac = lam;
              else if (cd <= tol) frac = 0.0;
              else {
                const vof::PlicPlane pl = vof.plane_at(static_cast<std::size_t>(D));
                frac = from_left ? vof::slab_volume(pl, d, 1.0 - lam, 1.0) : vof::slab_volume(pl, d, 0.0, lam);
              }
              double vol = Af * VD * frac;
              vol = std::min(vol, std::max(0.0, FS[D]) * VD);  // never more than the donor holds
              phi = from_left ? vol : -vol;
            }
          }
          FL[c] = phi;
          QF[c] = q;
          if (end)
            ends[4 * (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j)) + (i == -1 ? 1 : 2)] = {phi, q, mine ? 1.0 : 0.0};
        }
      }
    if (d == 0 && slab) {
      // each end's flux from the rank that holds its donor: the west neighbour's east end is
      // this rank's face −1, the east neighbour's west end its face nx − 1
      comm.exchange_ends(ends.data(), sizeof(ends[0]), end_rows);
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
          const std::size_t r = static_cast<std::size_t>(k) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j);
          const std::array<double, 3>& west = ends[4 * r];      // the west neighbour's east end
          const std::array<double, 3>& east = ends[4 * r + 3];  // the east neighbour's west end
          if (open_lo && west[2] != 0.0) {
            FL[g.idx(-1, j, k)] = west[0];
            QF[g.idx(-1, j, k)] = west[1];
          }
          if (open_hi && east[2] != 0.0) {
            FL[g.idx(nx - 1, j, k)] = east[0];
            QF[g.idx(nx - 1, j, k)] = east[1];
          }
        }
    }
    // update
    double* FSw = vof.Fs.data();
    const std::uint8_t* C0 = c0.data();
    double* CS = corr_sum.data();
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
        const double hjk = hw[1][j], hkk = hw[2][k];
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t c = row + i;
          if (FB[c] < minFb) continue;
          const int t = d == 0 ? i : (d == 1 ? j : k);
          double phi_in = 0.0, q_in = 0.0;
          if (t > 0 || per[ds] || (d == 0 && open_lo)) {
            const std::ptrdiff_t up = t > 0 || !per[ds] ? c - sd : c + wrap;
            phi_in = FL[up];
            q_in = QF[up];
          }
          const double V = hw[0][i] * hjk * hkk;  // g.cell_volume(i, j, k)
          double corr;
          if (!last) {
            corr = (C0[c] != 0 ? 1.0 : 0.0) * (QF[c] - q_in) / V;
            CS[c] += corr;
          } else {
            corr = -CS[c];  // Σ over sweeps = 0 exactly: volume conserved to round-off
          }
          FSw[c] += (phi_in - FL[c]) / V + corr;
        }
      }
  }
  if (slab)
    redistribute_across(g, comm, ap, vof);
  else
    redistribute(g, Bounds{ap.Fb, {&ap.Ax, &ap.Ay, &ap.Az}, vof.Fs}, vof.opt, vof.stats);
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof, &comm);
  vof.planes_current = true;
}

}  // namespace sl
