// Velocities of the dry faces next to the water, extrapolated layer by layer from the wet ones
// (the momentum stencils of the next step and the VOF fluxes read them), and the velocity of a
// moving solid on its closed faces.
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>

namespace sl {

using fs_detail::where_of;

void FreeSurfaceFlow::extrapolate() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  // 2D with x walls: u is 0 on both x faces of every cell (no wet x face to extrapolate from)
  const bool skip_x = g_.is_2d() && !g_.x().periodic();
  for (int d = 0; d < 3; ++d) {
    Field& q = s_.vel(d);
    const LabelField& md = mask_.at(d);
    if (d == 0 && skip_x) {
#pragma omp parallel for collapse(2)
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i <= last_face(comm_, 0); ++i) q(i, j, k) = 0.0;
      continue;
    }
    if (known_.size() != g_.size()) known_ = LabelField(g_, where_of(d), "known", 0);
    // known: 1 wet or extrapolated in an earlier layer, 2 reached in this layer (its value in
    // next until the layer ends: each layer sees only the earlier ones), 0 not reached
    std::uint8_t* known = known_.data();
    double* next = star_.u.data();  // the predicted velocity is dead after the correction
    {
      const std::uint8_t* m = md.data();
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(known_.size());
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t c = 0; c < n; ++c) known[c] = m[c];
    }
    int hi[3] = {nx - 1, ny - 1, nz - 1};
    hi[d] = last_face(comm_, d);
    // On a slab the faces beyond its ends that are no walls (the ghost layer) are neighbours
    // too: their known flags and values come from the owners before every layer. Not across a
    // periodic wrap, which the layers of one process do not cross either.
    const bool open_lo = comm_.inner_slab_end(0), open_hi = comm_.inner_slab_end(1), slab = comm_.size() > 1;
    const int lo_x = open_lo ? -1 : 0, hi_x = open_hi ? hi[0] + 1 : hi[0];
    // Planes k whose faces are all known (under water) or all unknown with no known face in the
    // planes beside them (air away from the surface) have nothing to scan: a layer reaches only
    // faces next to known ones. A plane's state changes only where a layer reaches it, so the
    // planes to scan are those with both kinds of face, or none known but a known face beside.
    // plane_known[k]: number of known faces of plane k (updated by each layer's apply pass).
    const int planes = hi[2] + 1;
    const long plane_faces = static_cast<long>(hi[0] + 1) * (hi[1] + 1);
    plane_known_.assign(static_cast<std::size_t>(planes), 0);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < planes; ++k) {
      long m = 0;
      for (int j = 0; j <= hi[1]; ++j)
        for (int i = 0; i <= hi[0]; ++i) m += known[g_.idx(i, j, k)] ? 1 : 0;
      plane_known_[static_cast<std::size_t>(k)] = m;
    }
    // per plane: a ghost face beyond a slab end is known (it may reach the plane's own faces)
    std::vector<std::uint8_t> ghost_known(static_cast<std::size_t>(planes), 0);
    auto scan_plane = [&](int k) {
      const long m = plane_known_[static_cast<std::size_t>(k)];
      if (m == plane_faces) return false;  // all known
      if (m > 0 || ghost_known[static_cast<std::size_t>(k)]) return true;  // both kinds
      return (k > 0 && plane_known_[static_cast<std::size_t>(k - 1)] > 0) ||
             (k + 1 < planes && plane_known_[static_cast<std::size_t>(k + 1)] > 0);
    };
    const std::ptrdiff_t st[3] = {1, static_cast<std::ptrdiff_t>(g_.stride(1)), static_cast<std::ptrdiff_t>(g_.stride(2))};
    const Field& Ad = *A[d];
    const double min_aperture = opt_.extrapolation_min_aperture;
    // per layer a scan and an apply pass; the last apply pass also clears (with no layer, one
    // pass only clears)
    const int layers = opt_.extrapolation_layers, passes = std::max(layers, 1);
    for (int layer = 0; layer < passes; ++layer) {
      if (slab && layer < layers) {
        comm_.exchange_ghosts(known_);
        comm_.exchange_ghosts(q);
        for (int k = 0; k < planes; ++k) {
          std::uint8_t any = 0;
          for (int j = 0; j <= hi[1] && !any; ++j)
            any = (open_lo && known[g_.idx(-1, j, k)] == 1) || (open_hi && known[g_.idx(hi_x, j, k)] == 1) ? 1 : 0;
          ghost_known[static_cast<std::size_t>(k)] = any;
        }
      }
      scan_.resize(static_cast<std::size_t>(planes));
      for (int k = 0; k < planes; ++k) scan_[static_cast<std::size_t>(k)] = scan_plane(k) ? 1 : 0;
      if (layer < layers) {
#pragma omp parallel for collapse(2)
        for (int k = 0; k <= hi[2]; ++k)
          for (int j = 0; j <= hi[1]; ++j)
            for (int i = 0; i <= hi[0]; ++i) {
              if (!scan_[static_cast<std::size_t>(k)]) continue;
              const std::size_t f = g_.idx(i, j, k);
              std::uint8_t kf;
#pragma omp atomic read
              kf = known[f];
              if (kf) continue;
              const int id[3] = {i, j, k};
              // the mean of the known neighbours; those with an aperture under min_aperture
              // only when no other is known (a sliver's velocity carries its cell's swept
              // volume through next to no area: copied onto an open face it would move water)
              double s = 0.0, s_sliver = 0.0;
              int m = 0, m_sliver = 0;
              for (int e = 0; e < 3; ++e)
                for (int o = -1; o <= 1; o += 2) {
                  const int je = id[e] + o;
                  if (e == 0 ? (je < lo_x || je > hi_x) : (je < 0 || je > hi[e])) continue;
                  const std::size_t nb = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(f) + o * st[e]);
                  std::uint8_t kn;  // another thread may be marking nb 2 (not known either way)
#pragma omp atomic read
                  kn = known[nb];
                  if (kn == 1) {
                    if (Ad[nb] < min_aperture) {
                      s_sliver += q[nb];
                      ++m_sliver;
                    } else {
                      s += q[nb];
                      ++m;
                    }
                  }
                }
              if (m == 0) {
                s = s_sliver;
                m = m_sliver;
              }
              if (m > 0) {
                next[f] = s / m;
#pragma omp atomic write
                known[f] = std::uint8_t{2};
              }
            }
      }
      // end of the layer: the reached faces take their values; after the last one, faces
      // neither wet nor reached, or closed, get no velocity
      const bool last = layer + 1 == passes;
#pragma omp parallel for schedule(static)
      for (int k = 0; k <= hi[2]; ++k) {
        const bool scanned = layer < layers && scan_[static_cast<std::size_t>(k)];
        if (!scanned && !last) continue;
        long reached = 0;
        for (int j = 0; j <= hi[1]; ++j)
          for (int i = 0; i <= hi[0]; ++i) {
            const std::size_t f = g_.idx(i, j, k);
            if (known[f] == 2) {
              q[f] = next[f];
              known[f] = 1;
              ++reached;
            }
            if (last && (!known[f] || !(Ad[f] > 0.0))) q[f] = 0.0;
          }
        plane_known_[static_cast<std::size_t>(k)] += reached;
      }
    }
  }
}


void FreeSurfaceFlow::limit_sliver_velocities() {
  const double amin = opt_.extrapolation_min_aperture;
  if (!builder_ || region_.empty() || !(amin > 0.0)) return;
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  const CellRange r = widen(g_, region_, 1);
  // fn(i, j, k) for every d-face of the cells of r, both ends included
  auto for_faces = [&](int d, const auto& fn) {
    const int hi_d = std::min(r.hi[d], last_face(comm_, d));
    for (int k = (d == 2 ? r.lo[2] - 1 : r.lo[2]); k <= (d == 2 ? hi_d : r.hi[2]); ++k)
      for (int j = (d == 1 ? r.lo[1] - 1 : r.lo[1]); j <= (d == 1 ? hi_d : r.hi[1]); ++j)
        for (int i = (d == 0 ? r.lo[0] - 1 : r.lo[0]); i <= (d == 0 ? hi_d : r.hi[0]); ++i) fn(i, j, k);
  };
  // the bound: the hull's fastest corner and the fastest open wet face near it
  double U = 0.0;
  for (const auto& v : body_geom_.vertices)
    for (const Vec3& x : v) U = std::max(U, body_.point_velocity(body_.x + body_.q * x).norm());
  for (int d = 0; d < 3; ++d) {
    if (g_.n(d) == 1) continue;
    const Field& q = s_.vel(d);
    const Field& Ad = *A[d];
    const LabelField& md = mask_.at(d);
    for_faces(d, [&](int i, int j, int k) {
      if (md(i, j, k) && Ad(i, j, k) >= amin) U = std::max(U, std::abs(q(i, j, k)));
    });
  }
  for (int d = 0; d < 3; ++d) {
    if (g_.n(d) == 1) continue;
    Field& q = s_.vel(d);
    const Field& Ad = *A[d];
    for_faces(d, [&](int i, int j, int k) {
      const double a = Ad(i, j, k);
      if (a > 0.0 && a < amin) q(i, j, k) = std::clamp(q(i, j, k), -U, U);
    });
    comm_.exchange_ghosts(q);
  }
}

// Faces the body closes (open in the static apertures, closed now) carry the body's velocity
// v + ω × r at the face centre: the no-slip value of the moving wall for the momentum stencils
// of the faces beside them, and the velocity a face has when the body uncovers it.
void FreeSurfaceFlow::set_body_face_velocities() {
  if (!builder_ || region_.empty()) return;
  const Field* A[3] = {&ap_.Ax, &ap_.Ay, &ap_.Az};
  const CellRange r = widen(g_, region_, 1);
  for (int d = 0; d < 3; ++d) {
    Field& q = s_.vel(d);
    const Field& Ad = *A[d];
    const int lo_d = r.lo[d] - 1, hi_d = std::min(r.hi[d], last_face(comm_, d));
#pragma omp parallel for collapse(2)
    for (int k = (d == 2 ? lo_d : r.lo[2]); k <= (d == 2 ? hi_d : r.hi[2]); ++k)
      for (int j = (d == 1 ? lo_d : r.lo[1]); j <= (d == 1 ? hi_d : r.hi[1]); ++j)
        for (int i = (d == 0 ? lo_d : r.lo[0]); i <= (d == 0 ? hi_d : r.hi[0]); ++i) {
          const std::size_t f = g_.idx(i, j, k);
          // the static aperture is clipped only for the faces closed now
          if (Ad[f] > 0.0 || !(builder_->static_face_aperture(d, {i, j, k}) > 0.0)) continue;
          Vec3 x(g_.x().centre(i), g_.y().centre(j), g_.z().centre(k));
          const int id[3] = {i, j, k};
          x[d] = g_.axis(d).face(id[d] + 1);
          q[f] = body_.point_velocity(x)[d];
        }
  }
}

}  // namespace sl
