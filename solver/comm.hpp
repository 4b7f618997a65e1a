// The decomposition/communicator abstraction: every neighbour access across the domain edge
// (ghost exchange for periodic directions, later MPI slab halos along x) and every global
// reduction goes through here. The serial build owns the whole grid.
#pragma once
#include "solver/field.hpp"

#include <vector>

namespace sl {

class Comm {
 public:
  explicit Comm(const Grid& g) : g_(&g) {}
  int rank() const { return 0; }
  int size() const { return 1; }
  // Owned index range along x (slab decomposition); serial: the whole axis.
  int x_begin() const { return 0; }
  int x_end() const { return g_->nx(); }

  double sum(double local) const { return local; }
  double max(double local) const { return local; }
  double min(double local) const { return local; }

  // Fill ghost layers of periodic directions by wrapping (for any field location; a face
  // field along a periodic direction stores n distinct faces, face n-1 == face -1).
  template <class T>
  void exchange_periodic(BasicField<T>& f) const;

  // Deterministic sum over cells: per-z-slab partials summed in slab order, so the result does
  // not depend on the thread count. `fn(i,j,k)` returns the cell's contribution.
  template <class Fn>
  double sum_cells(Fn&& fn) const;
  template <class Fn>
  double max_cells(Fn&& fn) const;

  const Grid& grid() const { return *g_; }

 private:
  const Grid* g_;
};

template <class T>
void Comm::exchange_periodic(BasicField<T>& f) const {
  const Grid& g = *g_;
  const int ng = Grid::ng;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  if (g.x().periodic()) {
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int j = -ng; j < ny + ng; ++j)
        for (int gi = 1; gi <= ng; ++gi) {
          f(-gi, j, k) = f(nx - gi, j, k);
          f(nx - 1 + gi, j, k) = f(gi - 1, j, k);
        }
  }
  if (g.y().periodic()) {
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int gj = 1; gj <= ng; ++gj)
        for (int i = -ng; i < nx + ng; ++i) {
          f(i, -gj, k) = f(i, ny - gj, k);
          f(i, ny - 1 + gj, k) = f(i, gj - 1, k);
        }
  }
  if (g.z().periodic()) {
#pragma omp parallel for collapse(2)
    for (int gk = 1; gk <= ng; ++gk)
      for (int j = -ng; j < ny + ng; ++j)
        for (int i = -ng; i < nx + ng; ++i) {
          f(i, j, -gk) = f(i, j, nz - gk);
          f(i, j, nz - 1 + gk) = f(i, j, gk - 1);
        }
  }
}

template <class Fn>
double Comm::sum_cells(Fn&& fn) const {
  const Grid& g = *g_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  std::vector<double> slab(static_cast<std::size_t>(nz), 0.0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double s = 0.0;
    for (int j = 0; j < ny; ++j)
      for (int i = x_begin(); i < x_end(); ++i) s += fn(i, j, k);
    slab[static_cast<std::size_t>(k)] = s;
  }
  (void)nx;
  double s = 0.0;
  for (double v : slab) s += v;
  return sum(s);
}

template <class Fn>
double Comm::max_cells(Fn&& fn) const {
  const Grid& g = *g_;
  const int ny = g.ny(), nz = g.nz();
  double m = -1e300;
#pragma omp parallel for reduction(max : m) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = x_begin(); i < x_end(); ++i) m = std::max(m, static_cast<double>(fn(i, j, k)));
  return max(m);
}

}  // namespace sl
