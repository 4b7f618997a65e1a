// Shared helper of the MPI benchmarks (bench_mpi_*): the largest value over the ranks of
// MPI_COMM_WORLD (the slowest rank's time).
#pragma once
#include <mpi.h>

namespace sl::bench {

inline double max_over_ranks(double v) {
  double m = v;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}

}  // namespace sl::bench
