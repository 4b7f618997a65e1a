// Matrix-free application of the pressure operator (3.18) and its residual.
#include "solver/pressure/poisson_operator.hpp"

#include <cmath>
#include <vector>

namespace sl {


PoissonOperator::PoissonOperator(const Grid& g, const Comm& c)
    : grid(&g), comm(&c), cx(g, Where::FaceX, "cx"), cy(g, Where::FaceY, "cy"), cz(g, Where::FaceZ, "cz"),
      dirichlet(g, Where::Cell, "dirichlet"), active(g, Where::Cell, "active") {}

void PoissonOperator::finalize() {
  const Grid& g = *grid;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz(), ng = Grid::ng;
  // Every ghost inactive, then the exchange brings back the flags of the ghosts that are images of
  // cells (periodic wraps, the neighbouring slabs): the others are walls.
#pragma omp parallel for collapse(2)
  for (int k = -ng; k < nz + ng; ++k)
    for (int j = -ng; j < ny + ng; ++j) {
      const bool row_inside = j >= 0 && j < ny && k >= 0 && k < nz;
      for (int i = -ng; i < nx + ng; ++i) {
        if (row_inside && i == 0) {
          i = nx - 1;  // the row's interior is left as assembled
          continue;
        }
        active(i, j, k) = 0;
      }
    }
  comm->exchange_ghosts(active);
#pragma omp parallel for collapse(2)
  for (int k = -ng; k < nz + ng - 1; ++k)
    for (int j = -ng; j < ny + ng - 1; ++j)
      for (int i = -ng; i < nx + ng - 1; ++i) {
        const bool a = active(i, j, k) != 0;
        if (!a || !active(i + 1, j, k)) cx(i, j, k) = 0.0;
        if (!a || !active(i, j + 1, k)) cy(i, j, k) = 0.0;
        if (!a || !active(i, j, k + 1)) cz(i, j, k) = 0.0;
        if (!a) dirichlet(i, j, k) = 0.0;
      }
  comm->exchange_ghosts(cx);
  comm->exchange_ghosts(cy);
  comm->exchange_ghosts(cz);
}

void PoissonOperator::apply(Field& x, Field& y) const {
  const Grid& g = *grid;
  comm->exchange_ghosts(x);
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(g.stride(1)), sz = static_cast<std::ptrdiff_t>(g.stride(2));
  const double* X = x.data();
  double* Y = y.data();
  const double *CX = cx.data(), *CY = cy.data(), *CZ = cz.data(), *D = dirichlet.data();
  const std::uint8_t* act = active.data();
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
#pragma omp simd
      for (int i = 0; i < nx; ++i) {
        const std::ptrdiff_t c = row + i;
        const double v = stencil_apply(CX, CY, CZ, D, X, c, sy, sz);
        Y[c] = act[c] ? v : 0.0;
      }
    }
}

double PoissonOperator::residual(Field& x, const Field& b, Field& r) const {
  // One pass: r = b − A x and the partial sums of r² per (z plane, x plane), summed as
  // Comm::sum_cells does (rank and thread count independent).
  const Grid& g = *grid;
  comm->exchange_ghosts(x);
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::ptrdiff_t sy = static_cast<std::ptrdiff_t>(g.stride(1)), sz = static_cast<std::ptrdiff_t>(g.stride(2));
  const double* X = x.data();
  const double* B = b.data();
  double* R = r.data();
  const double *CX = cx.data(), *CY = cy.data(), *CZ = cz.data(), *D = dirichlet.data();
  const std::uint8_t* act = active.data();
  // ghost layers of r are 0 (as before: r was b − A x on active cells, 0 elsewhere)
  const std::size_t n = g.size();
  const std::size_t snx = static_cast<std::size_t>(nx);
  std::vector<double> part(snx * static_cast<std::size_t>(nz), 0.0);
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < n; ++c)
      if (!act[c]) R[c] = 0.0;
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k) {
      double* s = part.data() + snx * static_cast<std::size_t>(k);
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(g.idx(0, j, k));
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t c = row + i;
          if (!act[c]) continue;
          const double rc = B[c] - stencil_apply(CX, CY, CZ, D, X, c, sy, sz);
          R[c] = rc;
          s[i] += rc * rc;
        }
      }
    }
  }
  return std::sqrt(comm->sum_partials(part));
}

bool PoissonOperator::singular() const {
  const double s = comm->sum_cells([&](int i, int j, int k) { return active(i, j, k) ? dirichlet(i, j, k) : 0.0; });
  return s == 0.0;
}

std::size_t PoissonOperator::unknowns() const {
  return static_cast<std::size_t>(comm->sum_cells([&](int i, int j, int k) { return active(i, j, k) ? 1.0 : 0.0; }));
}

double PoissonOperator::dot(const Field& a, const Field& b) const {
  // Same order as comm->sum_cells (per (z plane, x plane) partials over j), with raw row pointers.
  const Grid& g = *grid;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double *A = a.data(), *B = b.data();
  const std::uint8_t* act = active.data();
  const std::size_t snx = static_cast<std::size_t>(nx);
  std::vector<double> part(snx * static_cast<std::size_t>(nz), 0.0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double* s = part.data() + snx * static_cast<std::size_t>(k);
    for (int j = 0; j < ny; ++j) {
      const std::size_t row = g.idx(0, j, k);
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = row + static_cast<std::size_t>(i);
        s[i] += act[c] ? A[c] * B[c] : 0.0;
      }
    }
  }
  return comm->sum_partials(part);
}

}  // namespace sl
