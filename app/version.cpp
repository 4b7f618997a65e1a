// Version and build description (written into every output file's metadata).
#include "app/version.hpp"
namespace sl {
std::string version_string() { return std::string("sidelaunch 0.1.0 (g++ ") + __VERSION__ + ")"; }
}  // namespace sl
