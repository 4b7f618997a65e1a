// What the running process holds in memory, from /proc/self/status (Linux; zeros elsewhere or if
// the file cannot be read): the peak resident set and the part of it mapped from files.
#pragma once
#include <cstdint>

namespace sl {

struct ProcessMemory {
  std::uint64_t peak_bytes = 0;  // VmHWM: the largest resident set so far, code and libraries included
  std::uint64_t file_bytes = 0;  // RssFile now: resident pages mapped from files (the executable and
                                 // its shared libraries), which the peak includes
};

ProcessMemory process_memory();

}  // namespace sl
