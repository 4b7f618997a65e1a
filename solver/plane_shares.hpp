// Contiguous shares of the k-planes of equal work for the loops whose work lies where the water
// is (the momentum predictor's wet faces, the pressure system's unknowns). A static split of the
// (k, j) rows gives the lower half of the planes, the canal's water, to the first thread and the
// air above to the second: in 3D 2a (40x100x40) the first thread did all of the predictor and
// four fifths of the assembly. Each face or cell is still computed by one thread with the same
// arithmetic, so the results do not depend on the split. The multigrid's slabs (mgpcg.cpp) are
// the same split of its levels' planes.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "solver/field.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sl {

// cum[k] = the work of planes 0 … k−1 (cum.size() = planes + 1): the planes [k0, k1) whose work
// before them reaches the shares t/nt and (t+1)/nt.
inline std::pair<int, int> plane_share(const std::vector<double>& cum, int t, int nt) {
  const int nz = static_cast<int>(cum.size()) - 1;
  auto split = [&](int q) {
    if (q <= 0) return 0;
    if (q >= nt) return nz;
    const double target = cum.back() * q / nt;
    return std::min(nz, static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin()));
  };
  return {split(t), split(t + 1)};
}

// f(k) for the planes of this thread's share (inside a parallel region; all planes outside one).
template <class F>
void for_plane_share(const std::vector<double>& cum, F&& f) {
#ifdef _OPENMP
  const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
  const int t = 0, nt = 1;
#endif
  const auto [k0, k1] = plane_share(cum, t, nt);
  for (int k = k0; k < k1; ++k) f(k);
}

// cum for planes 0 … nz−1 of work weight(k) (weighed in parallel), or of equal work without a
// team to share them (one thread: the weights would not be used).
template <class W>
std::vector<double> plane_work(int nz, W&& weight) {
  std::vector<double> cum(static_cast<std::size_t>(nz) + 1, 0.0);
  bool team = false;
#ifdef _OPENMP
  team = omp_get_max_threads() > 1;
#endif
  if (!team) {
    for (int k = 0; k < nz; ++k) cum[static_cast<std::size_t>(k) + 1] = k + 1.0;
    return cum;
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) cum[static_cast<std::size_t>(k) + 1] = weight(k);
  for (int k = 0; k < nz; ++k) cum[static_cast<std::size_t>(k) + 1] += cum[static_cast<std::size_t>(k)];
  return cum;
}

// The work of the planes 0 … hi[2] of a cell or face field of flags (entries up to hi[] along
// each axis): their flagged entries (a face mask's wet faces, an operator's unknowns), and a tenth
// of one for each of the others.
inline std::vector<double> flagged_work(const Grid& g, const std::uint8_t* flags, const int hi[3]) {
  return plane_work(hi[2] + 1, [&](int k) {
    long m = 0;
    for (int j = 0; j <= hi[1]; ++j) {
      const std::uint8_t* row = flags + g.idx(0, j, k);
      for (int i = 0; i <= hi[0]; ++i) m += row[i] ? 1 : 0;
    }
    return static_cast<double>(m) + 0.1 * (hi[0] + 1) * (hi[1] + 1);
  });
}

// The cells of g (their last indices).
inline std::array<int, 3> last_cells(const Grid& g) { return {g.nx() - 1, g.ny() - 1, g.nz() - 1}; }

}  // namespace sl
