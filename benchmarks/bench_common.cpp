// Machine description, clock and peak memory for benchmark reports.
#include "benchmarks/bench_common.hpp"

#include <omp.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace sl::bench {

std::string machine_description() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  std::ostringstream s;
  s << model << ", " << std::thread::hardware_concurrency() << " hardware threads, OpenMP max threads "
    << omp_get_max_threads() << ", g++ " << __VERSION__;
  return s.str();
}

double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

double peak_rss_bytes() {
  std::ifstream st("/proc/self/status");
  std::string line;
  while (std::getline(st, line))
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream v(line.substr(6));
      double kb = 0;
      v >> kb;
      return kb * 1024.0;
    }
  return 0.0;
}

void reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  if (f) f << "5";
}

}  // namespace sl::bench
