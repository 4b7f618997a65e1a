// Geometric, exactly conservative advection of the fluid fraction F_s ∈ [0, F_b] (the kinematic
// condition (2.52), thesis 3.2.1) by Weymouth & Yue (2010) directional splitting: per sweep
//   F_s ← F_s − (Φ_{+} − Φ_{−})/V + c₀ δt (A_+ S_+ u_+ − A_− S_− u_−)/V,   c₀ = [c > 1/2] at tⁿ,
// Φ the PLIC fluid volume in the donor's swept slab through the open face A_f S_f.
#include "solver/surface/vof.hpp"

#include <algorithm>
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

void redistribute(const Grid& g, const Apertures& ap, Vof& vof) {
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g.x().periodic(), g.y().periodic(), g.z().periodic()};
  const double tol = vof.opt.clamp_tol, minFb = vof.opt.min_Fb;
  vof.stats.redistributed_cells = 0;
  vof.stats.max_violation = 0.0;
  vof.stats.residual_violation = 0.0;
  auto violation = [&](int i, int j, int k) {
    const double Fs = vof.Fs(i, j, k), Fb = ap.Fb(i, j, k);
    if (Fs > Fb) return Fs - Fb;
    if (Fs < 0.0) return Fs;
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
  vof.stats.max_violation = vmax;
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
      ++vof.stats.redistributed_cells;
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
              const Field& A = d == 0 ? ap.Ax : (d == 1 ? ap.Ay : ap.Az);
              // a cell the solid has covered (F_b < min_Fb, all faces closed) hands its water
              // to its face-neighbours across the closed faces
              const bool covered = ap.Fb(c[0], c[1], c[2]) < minFb;
              if ((!covered && !(A(f[0], f[1], f[2]) > 0.0)) || ap.Fb(q[0], q[1], q[2]) < minFb) continue;
              if (!visit_mark.insert(g.idx(q[0], q[1], q[2])).second) continue;
              const double Vq = g.cell_volume(q[0], q[1], q[2]);
              const double Fq = vof.Fs(q[0], q[1], q[2]), Fbq = ap.Fb(q[0], q[1], q[2]);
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
      vof.Fs(i, j, k) -= sgn * moved / V;
      if (moved == std::abs(e)) vof.Fs(i, j, k) = e > 0 ? ap.Fb(i, j, k) : 0.0;  // exactly at the bound
      for (std::size_t a = 1; a < visited.size(); ++a) {
        const auto& q = visited[a];
        vof.Fs(q[0], q[1], q[2]) += sgn * moved * (room[a] / total) / g.cell_volume(q[0], q[1], q[2]);
      }
      vres = std::max(vres, (std::abs(e) - moved) / V);
    }
  vof.stats.residual_violation = vres;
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
  (void)comm;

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
  // cell widths per direction (Axis::h), so that a cell's volume is hw[0][i]·hw[1][j]·hw[2][k]
  std::array<std::vector<double>, 3> hw;
  for (std::size_t a = 0; a < 3; ++a) {
    hw[a].resize(static_cast<std::size_t>(n[a]));
    for (int t = 0; t < n[a]; ++t) hw[a][static_cast<std::size_t>(t)] = g.axis(static_cast<int>(a)).h(t);
  }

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
    const double* hd = hw[ds].data();
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
        const double hjk = hw[1][static_cast<std::size_t>(j)], hkk = hw[2][static_cast<std::size_t>(k)];
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t c = row + i;
          const int t = d == 0 ? i : (d == 1 ? j : k);
          double phi = 0.0, q = 0.0;
          const double Uf = UU[c], Af = AA[c];
          const bool open = t + 1 < n[ds] || per[ds];
          if (open && Af > 0.0 && Uf != 0.0 && FB[c] >= minFb) {
            const std::ptrdiff_t r = t + 1 < n[ds] ? c + sd : c - wrap;
            if (FB[r] >= minFb) {
              const double hi_ = hw[0][static_cast<std::size_t>(i)];
              const double Vc = hi_ * hjk * hkk;  // g.cell_volume(i, j, k)
              const double S = Vc / hd[t];        // face area
              q = Af * S * Uf * dt;
              const bool from_left = Uf > 0.0;
              const std::ptrdiff_t D = from_left ? c : r;  // donor
              const int tD = from_left ? t : (t + 1 < n[ds] ? t + 1 : 0);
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
        const double hjk = hw[1][static_cast<std::size_t>(j)], hkk = hw[2][static_cast<std::size_t>(k)];
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t c = row + i;
          if (FB[c] < minFb) continue;
          const int t = d == 0 ? i : (d == 1 ? j : k);
          double phi_in = 0.0, q_in = 0.0;
          if (t > 0 || per[ds]) {
            const std::ptrdiff_t up = t > 0 ? c - sd : c + wrap;
            phi_in = FL[up];
            q_in = QF[up];
          }
          const double V = hw[0][static_cast<std::size_t>(i)] * hjk * hkk;  // g.cell_volume(i, j, k)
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
  redistribute(g, ap, vof);
  equivalent_fraction(g, ap, vof);
  reconstruct(g, ap, vof, &comm);
  vof.planes_current = true;
}

}  // namespace sl
