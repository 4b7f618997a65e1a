// Test-problem generators for the pressure equation (3.18): random cut-cell operators and the
// free-surface tank with a box hull (ghost-fluid Dirichlet of (3.14) in symmetric form).
#include "solver/pressure/test_problems.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace sl::ptest {

int label_components(const PoissonOperator& A, std::vector<int>& comp) {
  const Grid& g = *A.grid;
  comp.assign(g.size(), -1);
  int ncomp = 0;
  std::vector<std::size_t> stack;
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const std::size_t c0 = g.idx(i, j, k);
        if (!A.active[c0] || comp[c0] >= 0) continue;
        comp[c0] = ncomp;
        stack.push_back(c0);
        while (!stack.empty()) {
          const std::size_t c = stack.back();
          stack.pop_back();
          auto visit = [&](std::size_t nb, double coef) {
            if (coef != 0.0 && A.active[nb] && comp[nb] < 0) {
              comp[nb] = ncomp;
              stack.push_back(nb);
            }
          };
          visit(c - 1, A.cx[c - 1]);
          visit(c + 1, A.cx[c]);
          visit(c - sy, A.cy[c - sy]);
          visit(c + sy, A.cy[c]);
          visit(c - sz, A.cz[c - sz]);
          visit(c + sz, A.cz[c]);
        }
        ++ncomp;
      }
  return ncomp;
}

std::unique_ptr<PoissonProblem> make_random_problem(const RandomOptions& o) {
  auto pr = std::make_unique<PoissonProblem>(Grid(Axis::uniform(o.nx, 0.0, o.nx * o.hx), Axis::uniform(o.ny, 0.0, o.ny * o.hy),
                                                  Axis::uniform(o.nz, 0.0, o.nz * o.hz)));
  PoissonOperator& A = pr->op;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto aperture = [&] { return 1.0 - U(rng); };  // (0, 1]
  const double ax = o.hy * o.hz / o.hx, ay = o.hx * o.hz / o.hy, az = o.hx * o.hy / o.hz;
  for (int k = 0; k < o.nz; ++k)
    for (int j = 0; j < o.ny; ++j)
      for (int i = 0; i < o.nx; ++i) {
        A.active(i, j, k) = U(rng) >= o.inactive_fraction ? 1 : 0;
        A.cx(i, j, k) = aperture() * ax;
        A.cy(i, j, k) = aperture() * ay;
        A.cz(i, j, k) = aperture() * az;
        if (U(rng) < o.dirichlet_fraction) {
          const double theta = 0.05 + 0.95 * U(rng);
          const int dir = static_cast<int>(U(rng) * 3.0) % 3;
          const double cf = dir == 0 ? ax : (dir == 1 ? ay : az);
          A.dirichlet(i, j, k) = aperture() * cf / theta;
        }
        pr->rhs(i, j, k) = 2.0 * U(rng) - 1.0;
      }
  A.finalize();
  if (o.ensure_dirichlet) {
    std::vector<int> comp;
    const int nc = label_components(A, comp);
    std::vector<char> has(static_cast<std::size_t>(nc), 0);
    for (std::size_t c = 0; c < comp.size(); ++c)
      if (comp[c] >= 0 && A.dirichlet[c] > 0.0) has[static_cast<std::size_t>(comp[c])] = 1;
    for (std::size_t c = 0; c < comp.size(); ++c)
      if (comp[c] >= 0 && !has[static_cast<std::size_t>(comp[c])]) {
        A.dirichlet[c] = az * (0.5 + U(rng));
        has[static_cast<std::size_t>(comp[c])] = 1;
      }
  }
  for (std::size_t c = 0; c < pr->rhs.size(); ++c)
    if (!A.active[c]) pr->rhs[c] = 0.0;
  return pr;
}

namespace {
double overlap(double a0, double a1, double b0, double b1) { return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)); }
}  // namespace

std::unique_ptr<PoissonProblem> make_tank_problem(int nx, int ny, int nz, double hx, double hy, double hz, unsigned seed) {
  const double Lx = nx * hx, Ly = ny * hy, Lz = nz * hz;
  auto pr = std::make_unique<PoissonProblem>(Grid(Axis::uniform(nx, 0.0, Lx), Axis::uniform(ny, 0.0, Ly), Axis::uniform(nz, 0.0, Lz)));
  const Grid& g = pr->grid;
  PoissonOperator& A = pr->op;
  const double zs = 0.6 * Lz;
  const double bx0 = 0.23 * Lx, bx1 = 0.77 * Lx, by0 = 0.31 * Ly, by1 = 0.58 * Ly, bz0 = 0.37 * Lz, bz1 = 2.0 * Lz;
  // open volume fraction of a cell (box is the only solid)
  auto open_fraction = [&](int i, int j, int k) {
    const double v = overlap(g.x().face(i), g.x().face(i + 1), bx0, bx1) * overlap(g.y().face(j), g.y().face(j + 1), by0, by1) *
                     overlap(g.z().face(k), g.z().face(k + 1), bz0, bz1);
    return 1.0 - v / (hx * hy * hz);
  };
  // open fraction of the x-face at x_f(i+1) of cell (i,j,k) (likewise y, z)
  auto ap_x = [&](int i, int j, int k) {
    const double x = g.x().face(i + 1);
    if (x <= bx0 || x >= bx1) return 1.0;
    return 1.0 - overlap(g.y().face(j), g.y().face(j + 1), by0, by1) * overlap(g.z().face(k), g.z().face(k + 1), bz0, bz1) / (hy * hz);
  };
  auto ap_y = [&](int i, int j, int k) {
    const double y = g.y().face(j + 1);
    if (y <= by0 || y >= by1) return 1.0;
    return 1.0 - overlap(g.x().face(i), g.x().face(i + 1), bx0, bx1) * overlap(g.z().face(k), g.z().face(k + 1), bz0, bz1) / (hx * hz);
  };
  auto ap_z = [&](int i, int j, int k) {
    const double z = g.z().face(k + 1);
    if (z <= bz0 || z >= bz1) return 1.0;
    return 1.0 - overlap(g.x().face(i), g.x().face(i + 1), bx0, bx1) * overlap(g.y().face(j), g.y().face(j + 1), by0, by1) / (hx * hy);
  };
  const double cx0 = hy * hz / hx, cy0 = hx * hz / hy, cz0 = hx * hy / hz;
  auto empty = [&](int i, int j, int k) { return g.z().centre(k) > zs && open_fraction(i, j, k) >= 0.5; };
#pragma omp parallel for collapse(2)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool wet = g.z().centre(k) <= zs;
        const bool fluid = open_fraction(i, j, k) >= 0.5;
        A.active(i, j, k) = (wet && fluid) ? 1 : 0;
        A.cx(i, j, k) = ap_x(i, j, k) * cx0;
        A.cy(i, j, k) = ap_y(i, j, k) * cy0;
        A.cz(i, j, k) = ap_z(i, j, k) * cz0;
        A.dirichlet(i, j, k) = 0.0;
        if (wet && fluid && k + 1 < nz && empty(i, j, k + 1)) {
          const double theta = (zs - g.z().centre(k)) / g.z().dc(k);
          A.dirichlet(i, j, k) = A.cz(i, j, k) / std::max(theta, 1e-3);
        }
      }
  A.finalize();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) pr->rhs(i, j, k) = A.active(i, j, k) ? U(rng) : 0.0;
  return pr;
}

}  // namespace sl::ptest
