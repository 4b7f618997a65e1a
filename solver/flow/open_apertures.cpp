// Apertures of an empty box: 1 inside, 0 on walled domain edges and in non-periodic ghosts.
#include "solver/flow/open_apertures.hpp"

namespace sl {

void fill_open_box_apertures(const Grid& g, const Comm& comm, Apertures& ap) {
  const int ng = Grid::ng;
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
#pragma omp parallel for collapse(2)
  for (int k = -ng; k < n[2] + ng; ++k)
    for (int j = -ng; j < n[1] + ng; ++j)
      for (int i = -ng; i < n[0] + ng; ++i) {
        const int id[3] = {i, j, k};
        bool cell_in = true;
        for (int d = 0; d < 3; ++d)
          if (!g.axis(d).periodic() && (id[d] < 0 || id[d] >= n[d])) cell_in = false;
        ap.Fb(i, j, k) = cell_in ? 1.0 : 0.0;
        ap.label(i, j, k) = cell_in ? kGeomF : kGeomX;
        for (int d = 0; d < 3; ++d) {
          // face id[d] joins cells id[d] and id[d]+1: open when both are inside (or the axis wraps)
          bool open = true;
          for (int e = 0; e < 3; ++e) {
            if (g.axis(e).periodic()) continue;
            const int lo = id[e], hi = e == d ? id[e] + 1 : id[e];
            if (lo < 0 || hi >= n[e]) open = false;
          }
          (*A[d])(i, j, k) = open ? 1.0 : 0.0;
        }
      }
  (void)comm;
}

}  // namespace sl
