// sidelaunch: command-line entry point (check | run | presets | preset).
#include <iostream>

#include "app/version.hpp"

int main() {
  std::cout << sl::version_string() << "\n";
  return 0;
}
