// What a run of a case needs against what the machine has: the peak resident memory by run
// model, dimension and grid (a fit of measured peaks, config/README.md "Memory"), and the
// machine's physical and available memory. case.cpp refuses a case whose estimate exceeds the
// physical memory (before anything is allocated); the CLI may print the estimate.
#pragma once
#include <cstdint>
#include <string>

namespace sl::config {

class Case;

// The estimate in parts (bytes, margin included).
struct MemoryEstimate {
  std::uint64_t base = 0;    // executable, libraries, HDF5, the canal and hull geometry
  std::uint64_t grid = 0;    // per-cell fields of the model (apertures, flow, VOF, pressure solver)
  std::uint64_t solver = 0;  // the sparse Cholesky factor (numerics.pressure_solver = "cholmod")
  std::uint64_t steps = 0;   // the hydrostatic launch keeps every time step's sample in memory
  std::uint64_t total = 0;   // the sum
  double launch_steps = 0.0;  // hydrostatic: the fewest steps, run.t_end / min(numerics.dt_max, 2 ms)
};

// The peak resident memory of a run of `c` (`sidelaunch run`), with a 25 % margin over the fit.
MemoryEstimate estimate_memory(const Case& c);
std::uint64_t estimated_memory_bytes(const Case& c);  // estimate_memory(c).total

struct MachineMemory {
  std::uint64_t physical = 0;   // sysconf(_SC_PHYS_PAGES) * sysconf(_SC_PAGESIZE); 0 if unknown
  std::uint64_t available = 0;  // MemAvailable of /proc/meminfo; 0 if unknown
};
MachineMemory machine_memory();

// "48.1 GiB" (one decimal, GiB from 1 GiB up), "312 MiB" below.
std::string format_bytes(std::uint64_t bytes);

}  // namespace sl::config
