// Apertures of an empty box domain (no solid inside): F_b = A = 1 in the domain, walls (A = 0)
// on the non-periodic domain edges, solid ghost cells unless periodic (thesis 3.2.1). The
// geometry-free special case of compute_apertures, for flow tests and benchmarks.
#pragma once
#include "solver/apertures.hpp"

namespace sl {
void fill_open_box_apertures(const Grid& g, const Comm& comm, Apertures& ap);
}  // namespace sl
