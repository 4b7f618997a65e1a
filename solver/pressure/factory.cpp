// Selection of the pressure solver by name (case file key numerics.pressure_solver).
#include "solver/pressure/cholmod_solver.hpp"
#include "solver/pressure/mgpcg.hpp"
#include "solver/pressure/pcg_jacobi.hpp"
#include "solver/pressure/pressure_solver.hpp"
#include "solver/pressure/sor.hpp"

#include <stdexcept>

namespace sl {

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name) {
  if (name == "pcg-jacobi") return std::make_unique<PcgJacobi>();
  if (name == "sor") return std::make_unique<RedBlackSor>();
  if (name == "cholmod") return std::make_unique<CholmodSolver>();
  if (name == "mgpcg") return std::make_unique<MgPcg>();
  throw std::invalid_argument("unknown pressure solver '" + name + "'");
}

std::vector<std::string> pressure_solver_names() { return {"pcg-jacobi", "sor", "cholmod", "mgpcg"}; }

const Field& compatible_rhs(const PoissonOperator& A, const Field& b, Field& storage) {
  if (!A.singular()) return b;
  storage = b;
  make_compatible(A, storage);
  return storage;
}

void make_compatible(const PoissonOperator& A, Field& b) {
  const double n = static_cast<double>(A.unknowns());
  if (n == 0) return;
  const double mean = A.comm->sum_cells([&](int i, int j, int k) { return A.active(i, j, k) ? b(i, j, k) : 0.0; }) / n;
  const Grid& g = *A.grid;
#pragma omp parallel for collapse(2)
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        if (A.active(i, j, k)) b(i, j, k) -= mean;
}

}  // namespace sl
