// sidelaunch: command-line entry point (check | run | presets | preset | keys); see app/cli.hpp.
//
// OpenMP threads wait passively (sleep) by default: on a shared two-core machine a thread that
// spins at a barrier while the other core runs another job takes the time slice its partner
// needs, and a 2-thread run became 10-37 times slower than a 1-thread one. The OpenMP runtime
// reads OMP_WAIT_POLICY once, when it is loaded, so the policy is set by re-executing the program
// with it in the environment. A user's own OMP_WAIT_POLICY (or GOMP_SPINCOUNT) is respected.
#include "app/cli.hpp"

#include <unistd.h>

#include <cstdlib>

int main(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && std::getenv("GOMP_SPINCOUNT") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
  return sl::cli_main(argc, argv);
}
