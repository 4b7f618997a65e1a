// Index helpers shared by the phase kernels of FreeSurfaceFlow (classify, assemble, extrapolate,
// wrench): wrapping of periodic indices and the location of a velocity family.
#pragma once
#include "solver/field.hpp"

namespace sl::fs_detail {

inline int wrap(int i, int n, bool periodic) {
  if (!periodic) return i;
  i %= n;
  return i < 0 ? i + n : i;
}

inline Where where_of(int d) { return d == 0 ? Where::FaceX : (d == 1 ? Where::FaceY : Where::FaceZ); }

}  // namespace sl::fs_detail
