// Cartesian staggered (MAC) grid, uniform or stretched per direction, 3D or 2D (one cell in x).
// Cell (i,j,k) spans [x_f(i), x_f(i+1)] × …; u(i,j,k) lives on the x-face x_f(i+1) between cells
// i and i+1 (so the domain's west face is u(-1,·,·)), likewise v on y-faces, w on z-faces.
// Every field carries `ng` ghost layers on each side; x is the fastest index.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace sl {

// One coordinate direction: n cells with face positions f[0..n]; ghost cells mirror the spacing
// of the first/last cell (or wrap, if periodic) so that h(i) and centre(i) work for i in
// [-ng, n+ng-1].
class Axis {
 public:
  // One ghost layer: every stencil (7-point pressure operator, momentum fluxes, the wall and
  // periodic images) reaches one cell or face beyond the interior. (Two layers gave the same
  // results bitwise and cost 2D grids 5 stored values per cell row instead of 3.)
  static constexpr int ng = 1;
  Axis() = default;
  static Axis uniform(int n, double lo, double hi, bool periodic = false);
  // Faces given explicitly (strictly increasing, size n+1).
  static Axis from_faces(std::vector<double> faces, bool periodic = false);
  // Geometric stretching: cells grow by `ratio` from lo to hi (ratio 1 = uniform).
  static Axis stretched(int n, double lo, double hi, double ratio, bool periodic = false);
  // Cells [i0, i1) of `whole` as an axis of their own: one rank's slab of a decomposed axis
  // (DESIGN.md "Decomposition (MPI)"). Its ghost faces are whole's faces beyond i0 and i1 (the
  // neighbouring slabs' cells, or whole's own ghosts at its ends), so h(), centre() and dc() of a
  // ghost cell are the neighbour's true ones. `periodic`: the slab is the whole periodic axis (one
  // rank); a periodic axis split over ranks is not periodic in itself, the Comm wraps it.
  static Axis slab(const Axis& whole, int i0, int i1, bool periodic);

  int n() const { return n_; }
  bool periodic() const { return periodic_; }
  double face(int i) const { return f_[static_cast<std::size_t>(i + ng)]; }       // i in [-ng, n+ng]
  double h(int i) const { return face(i + 1) - face(i); }                        // cell width
  double centre(int i) const { return 0.5 * (face(i) + face(i + 1)); }
  double dc(int i) const { return centre(i + 1) - centre(i); }                    // centre distance across face i+1
  double lo() const { return face(0); }
  double hi() const { return face(n_); }
  double min_h() const;
  double max_h() const;
  // Index of the cell holding coordinate x (clamped to [0, n-1]).
  int locate(double x) const;

 private:
  int n_ = 0;
  bool periodic_ = false;
  std::vector<double> f_;  // n + 1 + 2 ng faces
};

class Grid {
 public:
  static constexpr int ng = Axis::ng;
  Grid() = default;
  Grid(Axis x, Axis y, Axis z);

  const Axis& axis(int d) const { return ax_[static_cast<std::size_t>(d)]; }
  const Axis& x() const { return ax_[0]; }
  const Axis& y() const { return ax_[1]; }
  const Axis& z() const { return ax_[2]; }
  int nx() const { return ax_[0].n(); }
  int ny() const { return ax_[1].n(); }
  int nz() const { return ax_[2].n(); }
  int n(int d) const { return ax_[static_cast<std::size_t>(d)].n(); }
  bool is_2d() const { return nx() == 1; }
  std::size_t cells() const { return static_cast<std::size_t>(nx()) * ny() * nz(); }

  // Storage layout including ghosts: x fastest.
  std::size_t sx() const { return sx_; }
  std::size_t sy() const { return sy_; }
  std::size_t size() const { return size_; }
  std::size_t stride(int d) const { return d == 0 ? 1 : (d == 1 ? sx_ : sx_ * sy_); }
  std::size_t idx(int i, int j, int k) const {
    return static_cast<std::size_t>(i + ng) + sx_ * (static_cast<std::size_t>(j + ng) + sy_ * static_cast<std::size_t>(k + ng));
  }
  // (i, j, k) of storage index c (the inverse of idx).
  std::array<int, 3> ijk(std::size_t c) const {
    return {static_cast<int>(c % sx_) - ng, static_cast<int>((c / sx_) % sy_) - ng, static_cast<int>(c / (sx_ * sy_)) - ng};
  }
  double cell_volume(int i, int j, int k) const { return ax_[0].h(i) * ax_[1].h(j) * ax_[2].h(k); }
  std::string describe() const;

 private:
  std::array<Axis, 3> ax_;
  std::size_t sx_ = 0, sy_ = 0, size_ = 0;
};

// Chunk (in rows of x) for loops over the (k, j) rows whose work is concentrated at the free
// surface: chunks of about 256 cells dealt round-robin to the threads (schedule(static, ·))
// balance the interface cells without the shared counter of a dynamic schedule, whose
// contended cache line cost more than the work in 2D (one cell per row).
inline int surface_rows_per_chunk(const Grid& g) { return g.nx() >= 256 ? 1 : 256 / g.nx(); }

}  // namespace sl
