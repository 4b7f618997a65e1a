// What every output column and field means: name, unit and one-line description, written into
// the HDF5 file beside each dataset (and listed in the README's "Output" section).
#pragma once
#include "io/h5_output.hpp"
#include "motion/launch.hpp"

#include <string>
#include <vector>

namespace sl {

// The hydrostatic launch's time series (one row per integrator step or timeseries_interval).
std::vector<io::Column> launch_columns();
// The row of launch_columns() for one launch sample.
std::vector<double> launch_row(const motion::LaunchSample& s, const motion::QuayEdge& edge);
// The fluid model's time series, with one p_probeK column per probe.
std::vector<io::Column> fluid_columns(std::size_t probes);
// The fluid columns, then the forced hull's pose and velocity, and its pressure wrench raw and
// median-filtered (internal frame, then thesis frame R_y, R_z, M_x).
std::vector<io::Column> forced_columns(std::size_t probes);
// Codes and conventions written as attributes of /timeseries and the label fields.
extern const char* const kPhaseCodes;
extern const char* const kHeelConvention;
extern const char* const kGeometryLabelCodes;
extern const char* const kSurfaceLabelCodes;

}  // namespace sl
