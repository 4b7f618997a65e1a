// The case file's values turned into the modules' own types: the grid (MAC, stretched), the
// canal of Appendix A (Figure A.2), the hull (Figure A.1), the launch parameters of chapter 2,
// the prescribed motion of the forced model, the flow's boundary conditions and the free-surface
// flow options. The one place where config/ meets solver/ and motion/.
#pragma once
#include "config/case.hpp"
#include "geometry/box_hull.hpp"
#include "geometry/canal.hpp"
#include "motion/forced_motion.hpp"
#include "motion/hydrostatic.hpp"
#include "motion/launch.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/grid.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sl {

Grid make_grid(const config::Case& c);
// The canal, its pieces reaching beyond the grid and its ghost cells.
geo::Canal make_canal(const config::Case& c, const Grid& g);
std::unique_ptr<geo::Hull> make_hull(const config::Case& c);
motion::LaunchParams make_launch_params(const config::Case& c);
// The hull's pose at t = 0: on the slipway, or free (initial.start = "free").
RigidState start_state(const motion::LaunchParams& p);
motion::HydrostaticParams make_hydrostatic_params(const config::Case& c, const geo::Canal& canal);
FreeSurfaceOptions make_free_surface_options(const config::Case& c);
FluidProps make_fluid(const config::Case& c);
// The domain sides: FlowBoundary::walls(g), every side that is not periodic free-slip when
// canal.walls = "free_slip" (thesis 2.49; the canal's cut-cell walls are the solver's part).
FlowBoundary make_flow_boundary(const config::Case& c, const Grid& g);
// The prescribed motion of run.model = "forced" ([forced]); reads the table file of
// forced.kind = "table" (checked by config/ at load; std::runtime_error if it no longer reads).
motion::ForcedMotionSpec make_forced_spec(const config::Case& c);
// The case's water (canal.h_w when water.fill_canal, and water.boxes) into the flow's VOF.
void fill_case_water(const config::Case& c, const Grid& g, const geo::Canal& canal, FreeSurfaceFlow& flow);
// The hull at its start pose (initial.Y0, Z0, beta on the slipway) against the canal: one message
// per canal piece the hull overlaps (empty if it stands free). An input error, like the schema's.
std::vector<std::string> placement_errors(const config::Case& c);

}  // namespace sl
