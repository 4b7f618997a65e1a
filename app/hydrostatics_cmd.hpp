// `sidelaunch hydrostatics CASE`: the hull's hydrostatics at the case's mass and centre of gravity
// (geometry/hydrostatics.hpp) — the floating draft and trim, ∇, A_wp, LCB, LCF, KB, BM, GM — and
// its GZ curve, printed, and written to OUT/hydrostatics.txt, OUT/gz.csv and OUT/gz.png.
#pragma once
#include "config/case.hpp"

#include <string>

namespace sl {

struct HydrostaticsOptions {
  std::string out_dir;
  double heel_max_deg = 60.0;  // the GZ curve from 0 to this heel
  double heel_step_deg = 2.0;
};

// Exit code (app/exit_codes.hpp): 0, or 1 if an output file cannot be written.
int run_hydrostatics(const config::Case& c, const HydrostaticsOptions& opt);

}  // namespace sl
