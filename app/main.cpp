// sidelaunch: command-line entry point (check | run | presets | preset | keys); see app/cli.hpp.
//
// OpenMP threads wait passively (sleep) by default: on a shared two-core machine a thread that
// spins at a barrier while the other core runs another job takes the time slice its partner
// needs, and a 2-thread run became 10-37 times slower than a 1-thread one. The OpenMP runtime
// reads OMP_WAIT_POLICY once, when it is loaded, so the policy is set by re-executing the program
// with it in the environment. A user's own OMP_WAIT_POLICY (or GOMP_SPINCOUNT) is respected.
//
// An MPI build (SIDELAUNCH_MPI=ON) initialises MPI here. So far the pressure solvers, the flow of a
// fixed geometry, the moving hull's apertures and the output are decomposed over ranks (tests/mpi),
// but not the moving hull's flow, which the flow models have (the hydrostatic model has no grid to
// split); a run started on more than one rank is refused before it reads anything, with exit code 2.
#include "app/cli.hpp"
#include "app/exit_codes.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#ifdef SIDELAUNCH_HAVE_MPI
#include "solver/comm.hpp"

#include <mpi.h>

#include <string>
#endif

int main(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") == nullptr && std::getenv("GOMP_SPINCOUNT") == nullptr) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
#ifdef SIDELAUNCH_HAVE_MPI
  int rank = 0, size = 1;
  std::string why;
  const bool funneled = sl::init_mpi_funneled(&argc, &argv, &why);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (!funneled) {
    if (rank == 0) std::fprintf(stderr, "sidelaunch: %s\n", why.c_str());
    MPI_Finalize();
    return sl::kExitInternal;
  }
  if (size > 1) {
    if (rank == 0)
      std::fprintf(stderr,
                   "sidelaunch: started on %d MPI ranks, but this version does not decompose the moving hull's "
                   "flow (its wrench and the coupled step) across ranks yet, and the hydrostatic model has no grid to "
                   "split: start it on one rank (nothing was run)\n",
                   size);
    MPI_Finalize();
    return sl::kExitInput;
  }
  const int rc = sl::cli_main(argc, argv);
  MPI_Finalize();
  return rc;
#else
  return sl::cli_main(argc, argv);
#endif
}
