// /proc/self/status lines "VmHWM:  46224 kB" and "RssFile:  11236 kB".
#include "app/process_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace sl {

ProcessMemory process_memory() {
  ProcessMemory m;
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    std::uint64_t* dst = line.rfind("VmHWM:", 0) == 0 ? &m.peak_bytes : line.rfind("RssFile:", 0) == 0 ? &m.file_bytes : nullptr;
    if (!dst) continue;
    std::istringstream v(line.substr(line.find(':') + 1));
    std::uint64_t kib = 0;
    if (v >> kib) *dst = kib * 1024;
  }
  return m;
}

}  // namespace sl
