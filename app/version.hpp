// Version and build description of the sidelaunch executable.
#pragma once
#include <string>
namespace sl {
std::string version_string();
}
