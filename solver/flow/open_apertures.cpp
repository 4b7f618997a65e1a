// Apertures of an empty box: 1 inside, 0 on walled domain edges and in the ghosts beyond them.
#include "solver/flow/open_apertures.hpp"

namespace sl {

void fill_open_box_apertures(const Grid& g, const Comm& comm, Apertures& ap) {
  const int ng = Grid::ng;
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  // index id of axis d lies beyond a domain wall (ghosts across a periodic wrap or a slab's inner
  // end are cells)
  auto beyond_wall = [&](int d, int id) {
    return (id < 0 && comm.domain_edge(d, 0)) || (id >= n[d] && comm.domain_edge(d, 1));
  };
  Field* A[3] = {&ap.Ax, &ap.Ay, &ap.Az};
#pragma omp parallel for collapse(2)
  for (int k = -ng; k < n[2] + ng; ++k)
    for (int j = -ng; j < n[1] + ng; ++j)
      for (int i = -ng; i < n[0] + ng; ++i) {
        const int id[3] = {i, j, k};
        bool cell_in = true;
        for (int d = 0; d < 3; ++d)
          if (beyond_wall(d, id[d])) cell_in = false;
        ap.Fb(i, j, k) = cell_in ? 1.0 : 0.0;
        ap.label(i, j, k) = cell_in ? kGeomF : kGeomX;
        for (int d = 0; d < 3; ++d) {
          // face id[d] joins cells id[d] and id[d]+1: open when both are inside
          bool open = true;
          for (int e = 0; e < 3; ++e)
            if (beyond_wall(e, id[e]) || (e == d && beyond_wall(e, id[e] + 1))) open = false;
          (*A[d])(i, j, k) = open ? 1.0 : 0.0;
        }
      }
  // A ghost face beyond a slab's end joins a ghost cell to the neighbour's next cell, which may
  // lie beyond the wall: the neighbour's own values.
  if (comm.size() > 1) {
    comm.exchange_ghosts(ap.Ax);
    comm.exchange_ghosts(ap.Ay);
    comm.exchange_ghosts(ap.Az);
  }
}

}  // namespace sl
