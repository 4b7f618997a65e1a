// Helpers of the tests that run the real executable: its path, a per-process scratch folder,
// a whole file as a string, and a shell command's exit code.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sl::test {

inline const std::string kBinary = SIDELAUNCH_BINARY_DIR "/sidelaunch";

// temp/<prefix>_<pid>, created on demand (each test removes what it made).
inline std::filesystem::path scratch_dir(const std::string& prefix) {
  const std::filesystem::path q = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(q);
  return q;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The exit code of a std::system / pclose status (128: the command did not exit normally).
inline int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128; }

}  // namespace sl::test
