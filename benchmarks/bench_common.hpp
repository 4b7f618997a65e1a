// Shared helpers of the benchmarks: machine description, wall clock, peak memory.
#pragma once
#include <string>

namespace sl::bench {
std::string machine_description();  // CPU model, cores, OpenMP threads, compiler
double wall_seconds();              // monotonic clock
double peak_rss_bytes();            // VmHWM of this process
void reset_peak_rss();              // best effort: writes /proc/self/clear_refs
}  // namespace sl::bench
