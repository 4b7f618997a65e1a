// The models of `sidelaunch run`, each a RunModel (app/run_loop.hpp) that run_loop drives: the
// launch with hydrostatic water forces (motion/ only; app/model_hydrostatic.cpp) and the
// free-surface flow in the canal with the hull held at its start pose or moved on a prescribed
// path (solver/ only; app/model_flow.cpp).
#pragma once
#include "app/run_case.hpp"
#include "app/run_loop.hpp"
#include "io/h5_output.hpp"

#include <memory>

namespace sl {

// Each constructs its model at the start of the run and declares its time-series columns, field
// descriptions and attributes in `out`.
// run.model = "hydrostatic".
std::unique_ptr<RunModel> make_hydrostatic_model(const config::Case& c, const RunOptions& opt, io::RunOutput& out);
// run.model = "fluid" (hull held at its start pose) and "forced" (hull moved by [forced]).
std::unique_ptr<RunModel> make_flow_model(const config::Case& c, const RunOptions& opt, io::RunOutput& out);
// run.model = "coupled": the launch model moved by the flow's wrench (app/model_coupled.cpp).
std::unique_ptr<RunModel> make_coupled_model(const config::Case& c, const RunOptions& opt, io::RunOutput& out);

}  // namespace sl
