// The two run models of this version: the launch with hydrostatic water forces (motion/ only)
// and the free-surface flow in the canal with the hull held at its start pose (solver/ only).
#pragma once
#include "app/run_case.hpp"
#include "io/h5_output.hpp"

namespace sl {

// Both return the process exit code (0 completed, 1 failed) and close `out` in either case, so
// everything computed up to a failure survives.
int run_hydrostatic_launch(const config::Case& c, const RunOptions& opt, io::RunOutput& out);
// run.model = "fluid" (hull held at its start pose) and "forced" (hull moved by [forced]):
// app/run_flow.cpp.
int run_fluid(const config::Case& c, const RunOptions& opt, io::RunOutput& out);

}  // namespace sl
