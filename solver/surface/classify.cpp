// Classification of a free-surface step (thesis 3.2.1): the pressure cells (open cells whose
// centre is in the water, and fresh cells a moving solid uncovered next to them), the wet faces
// of the momentum equation, and θ, the water fraction of a centre distance across a face toward
// an empty cell (the ghost-fluid Dirichlet condition).
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <array>

namespace sl {

using fs_detail::wrap_index;

// θ ∈ [θ_min, 1]: the fraction of the centre distance across face (d; i,j,k) that lies in the
// water, seen from the water-side cell W (the low cell if low_is_water). From the PLIC plane of W
// and/or of the other cell N, whichever is an interface cell (the mean if both are); the face
// itself if neither is (a full cell next to an empty one).
double FreeSurfaceFlow::theta(int d, int i, int j, int k, bool low_is_water) const {
  const std::size_t ds = static_cast<std::size_t>(d);
  std::array<int, 3> L{i, j, k}, R{i, j, k};
  R[ds] += 1;
  const std::array<int, 3> W = low_is_water ? L : R, N = low_is_water ? R : L;  // unwrapped indices
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  auto data = [&](std::array<int, 3> q) {
    for (std::size_t e = 0; e < 3; ++e) q[e] = wrap_index(q[e], n[e], per[e]);
    return q;
  };
  // the geometry of an unwrapped cell index along axis e: x on the whole axis, in the frame one
  // process uses for this face (Comm::x_global; across a slab's periodic wrap the serial bits)
  const int gx = comm_.x_global(i) - i;
  auto axis = [&](int e) -> const Axis& { return e == 0 ? comm_.whole_x_axis() : g_.axis(e); };
  auto geo = [&](int e, int qe) { return e == 0 ? qe + gx : qe; };
  auto centre = [&](const std::array<int, 3>& q) {
    return Vec3(axis(0).centre(geo(0, q[0])), g_.y().centre(q[1]), g_.z().centre(q[2]));
  };
  // plane of cell q (unwrapped q gives its geometry) evaluated at point x
  auto plane_at = [&](const std::array<int, 3>& q, const Vec3& x) {
    const auto qd = data(q);
    const vof::PlicPlane p = vof_.plane(qd[0], qd[1], qd[2]);
    double s = -p.alpha;
    for (int e = 0; e < 3; ++e) {
      const Axis& ax = axis(e);
      const int qe = geo(e, q[static_cast<std::size_t>(e)]);
      s += p.n[static_cast<std::size_t>(e)] * (x[e] - ax.face(qe)) / ax.h(qe);
    }
    return s;
  };
  const double tol = vof_.opt.plane_tol;
  auto mixed = [&](const std::array<int, 3>& q) {
    const auto qd = data(q);
    const double c = vof_.c(qd[0], qd[1], qd[2]);
    return c > tol && c < 1.0 - tol;
  };
  const Vec3 xw = centre(W), xn = centre(N);
  double sum = 0.0;
  int cnt = 0;
  for (const auto& q : {W, N}) {
    if (!mixed(q)) continue;
    const double gw = plane_at(q, xw), gn = plane_at(q, xn);
    if (gw < 0.0 && gn > 0.0) {
      sum += gw / (gw - gn);
      ++cnt;
    } else if (gw < 0.0 && gn <= 0.0) {
      sum += 1.0;  // this plane puts both centres in the water: the interface is at the far centre
      ++cnt;
    }
  }
  double th;
  if (cnt > 0) {
    th = sum / cnt;
  } else {
    const Axis& ax = axis(d);
    th = 0.5 * ax.h(geo(d, W[ds])) / ax.dc(geo(d, L[ds]));  // interface on the face
  }
  return std::clamp(th, opt_.theta_min, 1.0);
}

double FreeSurfaceFlow::dirichlet_theta_general(int d, int i, int j, int k) const {
  const std::size_t ds = static_cast<std::size_t>(d);
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  std::array<int, 3> L{i, j, k};
  for (std::size_t e = 0; e < 3; ++e) L[e] = wrap_index(L[e], n[e], per[e]);
  if (!mask_.at(d)(L[0], L[1], L[2])) return 0.0;
  std::array<int, 3> R = L;
  R[ds] = wrap_index(R[ds] + 1, n[ds], per[ds]);
  const bool wl = pcell_(L[0], L[1], L[2]) != 0, wr = pcell_(R[0], R[1], R[2]) != 0;
  return wl != wr ? theta(d, L[0], L[1], L[2], wl) : 0.0;
}

// No open face-neighbour of cell (i,j,k) is empty (c <= plane_tol): an interface cell for which
// this holds is water with a deficit a moving hull left, not a free surface.
bool FreeSurfaceFlow::submerged(int i, int j, int k) const {
  const std::array<int, 3> n{g_.nx(), g_.ny(), g_.nz()};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  const double tol = vof_.opt.plane_tol, minFb = vof_.opt.min_Fb;
  for (int d = 0; d < 3; ++d) {
    const std::size_t ds = static_cast<std::size_t>(d);
    if (n[ds] == 1) continue;
    for (int o = -1; o <= 1; o += 2) {
      std::array<int, 3> q{i, j, k};
      q[ds] = wrap_index(q[ds] + o, n[ds], per[ds]);
      // beyond a domain wall there is no neighbour; beyond a slab's other ends, the ghost cell
      if ((q[ds] < 0 && comm_.domain_edge(d, 0)) || (q[ds] >= n[ds] && comm_.domain_edge(d, 1))) continue;
      if (ap_.Fb(q[0], q[1], q[2]) >= minFb && vof_.c(q[0], q[1], q[2]) <= tol) return false;
    }
  }
  return true;
}

void FreeSurfaceFlow::classify_cells() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const double tol = vof_.opt.plane_tol, minFb = vof_.opt.min_Fb;
  const bool body = builder_ != nullptr;
  // pressure cells: open cells whose centre is in the water (φ < 0, i.e. c > 1/2 for a plane)
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::uint8_t wet = 0;
        const double c = vof_.c(i, j, k);
        if (ap_.Fb(i, j, k) >= minFb && vof_.Fs(i, j, k) > 0.0) {
          if (c >= 1.0 - tol) {
            wet = 1;
          } else if (c > tol) {
            const vof::PlicPlane p = vof_.plane(i, j, k);
            wet = (0.5 * (p.n[0] + p.n[1] + p.n[2]) - p.alpha) < 0.0 ? 1 : 0;
            // With a moving hull: an interface cell none of whose face-neighbours is empty is a
            // deficit the hull left under water (or in a cut cell under its bottom), not a free
            // surface; the ghost-fluid p = p0 there would pull the pressure around the hull down.
            if (!wet && body) wet = submerged(i, j, k) ? 1 : 0;
          }
        }
        pcell_(i, j, k) = wet;
      }
  // Fresh cells (uncovered by a moving solid this step, F_s = 0) next to a pressure cell across
  // an open face are pressure cells: the swept-volume continuity makes the water flow in and
  // fill them, instead of a void opening behind the hull.
  int fresh = 0;
  if (moved_ && comm_.size() > 1) comm_.exchange_ghosts(pcell_);  // the neighbours across the slab ends
  if (moved_) {
    const Field* Af[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
    const CellRange& r = region_;
    std::vector<std::size_t> add;
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
          const std::size_t c = g_.idx(i, j, k);
          if (!(fb_start(i, j, k) < minFb && ap_.Fb[c] >= minFb) || pcell_[c]) continue;
          ++fresh;
          bool nb = false;
          for (int d = 0; d < 3 && !nb; ++d) {
            if (g_.n(d) == 1) continue;
            const std::size_t sd = g_.stride(d);
            const int id[3] = {i, j, k};
            // (across a slab's end that is no wall: the ghost cell, exchanged above; not across
            // a periodic wrap, which one process does not look across either)
            const bool lo_open = d == 0 && comm_.inner_slab_end(0), hi_open = d == 0 && comm_.inner_slab_end(1);
            if ((id[d] > 0 || lo_open) && (*Af[d])[c - sd] > 0.0 && pcell_[c - sd]) nb = true;
            if ((id[d] < g_.n(d) - 1 || hi_open) && (*Af[d])[c] > 0.0 && pcell_[c + sd]) nb = true;
          }
          if (nb) add.push_back(c);
        }
    for (std::size_t c : add) pcell_[c] = 1;
  }
  st_.fresh_cells = static_cast<int>(comm_.sum_count(fresh));
  comm_.exchange_ghosts(pcell_);
  // momentum mask: every open face next to a pressure cell
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  for (int d = 0; d < 3; ++d) {
    LabelField& md = mask_.at(d);
    md.fill(0);
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(comm_, d);
    const std::size_t ds = static_cast<std::size_t>(d);
#pragma omp parallel for collapse(2)
    for (int k = 0; k <= hi[2]; ++k)
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) {
          if (!((*A[d])(i, j, k) > 0.0)) continue;
          std::array<int, 3> R{i, j, k};
          R[ds] = wrap_index(R[ds] + 1, n[ds], per[ds]);
          if (ap_.Fb(i, j, k) < minFb || ap_.Fb(R[0], R[1], R[2]) < minFb) continue;
          const bool wl = pcell_(i, j, k) != 0, wr = pcell_(R[0], R[1], R[2]) != 0;
          if (wl || wr) md(i, j, k) = 1;
        }
    comm_.exchange_ghosts(md);
  }
}

}  // namespace sl
