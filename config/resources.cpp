// Peak-memory estimate of a run and the machine's memory. The estimate is a fit of measured
// peaks ("Maximum resident set size" of /usr/bin/time -v, sidelaunch run 2a, 2 threads; the
// numbers and the command are in config/README.md "Memory"):
//   peak = base + bytes_per_stored_cell * stored cells                       (per model and dimension)
//        + the Cholesky factor if numerics.pressure_solver = "cholmod"
//        + bytes_per_step * steps                                              (hydrostatic only)
// times 1.25 (the margin). Stored cells count the ghost layer: (nx + 2)(ny + 2)(nz + 2) in 3D,
// 3 (ny + 2)(nz + 2) in 2D (solver/grid.hpp keeps three x-layers for nx = 1), which is why a 2D
// cell costs about three times a 3D one. The fit is within 3 % of every measured point but the
// smallest 2D flow grid's (10 % below it).
#include "config/resources.hpp"

#include "config/case.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace sl::config {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kMargin = 1.25;

struct Fit {
  double base_mib;         // intercept
  double bytes_per_cell;   // slope, per stored cell
};
// Least-squares fits of 4 grid sizes each (config/README.md "Memory").
constexpr Fit kHydrostatic2D{16.0, 33.4};
constexpr Fit kHydrostatic3D{16.3, 33.5};
constexpr Fit kFluid2D{15.6, 189.7};
constexpr Fit kFluid3D{17.9, 175.0};
// The sparse Cholesky factor (CHOLMOD, nested dissection) beyond the mgpcg fields: its fill
// grows like N log N in 2D and N^(4/3) in 3D (N = cells); the coefficients cover the measured
// extras (2D 6.5-10.4 B N log2 N at 0.15-2.5 M cells, 3D 11.8-13.2 B N^(4/3) at 0.15-0.36 M).
constexpr double kCholmod2D = 10.5;  // bytes per N log2 N
constexpr double kCholmod3D = 13.5;  // bytes per N^(4/3)
// The hydrostatic launch keeps every step's LaunchSample (about 330 B) in a std::vector, which
// doubles its capacity as it grows: measured 600 B per step at 150k and 300k steps; 1000 B covers
// the peak just after a doubling. Its step is at most min(numerics.dt_max, 2e-3 s): app/
// case_setup.cpp caps the launch model's step at 2 ms to resolve its events.
constexpr double kBytesPerStep = 1000.0;
constexpr double kLaunchMaxStep = 2e-3;

std::uint64_t to_bytes(double b) {
  if (!(b > 0.0)) return 0;
  if (b >= 1.8e19) return UINT64_MAX;
  return static_cast<std::uint64_t>(std::ceil(b));
}

}  // namespace

MemoryEstimate estimate_memory(const Case& c) {
  const double nx = static_cast<double>(c.i("grid.nx")), ny = static_cast<double>(c.i("grid.ny")),
               nz = static_cast<double>(c.i("grid.nz"));
  const bool two_d = c.is_2d();
  const double stored = (two_d ? 3.0 : nx + 2.0) * (ny + 2.0) * (nz + 2.0);
  const double cells = nx * ny * nz;
  const bool fluid = c.s("run.model") != "hydrostatic";  // "coupled" is refused; count it as the flow
  const Fit& fit = fluid ? (two_d ? kFluid2D : kFluid3D) : (two_d ? kHydrostatic2D : kHydrostatic3D);
  double solver = 0.0, steps = 0.0;
  if (fluid && c.s("numerics.pressure_solver") == "cholmod")
    solver = two_d ? kCholmod2D * cells * std::log2(std::max(cells, 2.0)) : kCholmod3D * std::pow(cells, 4.0 / 3.0);
  MemoryEstimate e;
  if (!fluid) {
    e.launch_steps = c.f("run.t_end") / std::min(c.f("numerics.dt_max"), kLaunchMaxStep);
    steps = kBytesPerStep * e.launch_steps;
  }
  e.base = to_bytes(kMargin * fit.base_mib * kMiB);
  e.grid = to_bytes(kMargin * fit.bytes_per_cell * stored);
  e.solver = to_bytes(kMargin * solver);
  e.steps = to_bytes(kMargin * steps);
  const double total = static_cast<double>(e.base) + static_cast<double>(e.grid) + static_cast<double>(e.solver) +
                       static_cast<double>(e.steps);
  e.total = to_bytes(total);
  return e;
}

std::uint64_t estimated_memory_bytes(const Case& c) { return estimate_memory(c).total; }

MachineMemory machine_memory() {
  MachineMemory m;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) m.physical = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream ss(line.substr(13));
    unsigned long long kb = 0;
    std::string unit;
    if (ss >> kb >> unit && unit == "kB") m.available = static_cast<std::uint64_t>(kb) * 1024u;
    break;
  }
  return m;
}

std::string format_bytes(std::uint64_t bytes) {
  char b[48];
  const double v = static_cast<double>(bytes);
  if (v >= 1024.0 * kMiB)
    std::snprintf(b, sizeof b, "%.1f GiB", v / (1024.0 * kMiB));
  else
    std::snprintf(b, sizeof b, "%.0f MiB", std::max(1.0, std::ceil(v / kMiB)));
  return b;
}

}  // namespace sl::config
