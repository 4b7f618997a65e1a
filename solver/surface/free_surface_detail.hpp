// Index helpers shared by the phase kernels of FreeSurfaceFlow (classify, assemble, extrapolate,
// wrench): wrapping of periodic indices (wrap_index) and the location of a velocity family.
#pragma once
#include "solver/field.hpp"
#include "solver/flow/flow_state.hpp"

namespace sl::fs_detail {

using sl::wrap_index;

inline Where where_of(int d) { return d == 0 ? Where::FaceX : (d == 1 ? Where::FaceY : Where::FaceZ); }

}  // namespace sl::fs_detail
