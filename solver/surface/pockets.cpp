// Pressure pockets: components of the pressure unknowns joined by non-zero coefficients that have
// no Dirichlet coefficient (water trapped between hull, sleigh and quay, or a closed tank). Their
// pressure is defined up to a constant and a squeezed pocket can make the right-hand side
// incompatible; each gets its mean of b removed (the continuity defect spread evenly) and one
// cell pinned to its current pressure with the weight of its largest coefficient: regular, no
// spike, and the pressure level continuous in time.
//
// On x slabs a component may cross ranks. Each rank labels the pieces of its own cells (a search
// that stays in its slab); the pieces joined across the slab ends are merged on every rank alike
// (union-find over the gathered table of pieces and links). A pocket's Σ b is formed per x plane,
// the plane's cells in (k, j) order, and the planes added in global order, so the mean is the
// same bits for any number of ranks; the pinned cell is the pocket's first in (k, j, i) order.
#include "solver/surface/free_surface_detail.hpp"
#include "solver/surface/free_surface_flow.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace sl {

using fs_detail::wrap_index;

namespace {

// A connected piece of one rank's unknowns.
struct Piece {
  long first = 0;     // the key (k ny + j) nx_global + global i of its first cell in (k, j, i) order
  int dirichlet = 0;  // it has a Dirichlet coefficient
  int lo = 0, hi = 0; // its local x range
};

// One (pocket, global x plane) partial: Σ b and the cell count over the pocket's cells there.
struct PlanePartial {
  int pocket = 0, plane = 0;
  double sum = 0.0, count = 0.0;
};

int find_root(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) {
    parent[static_cast<std::size_t>(a)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    a = parent[static_cast<std::size_t>(a)];
  }
  return a;
}

}  // namespace

int FreeSurfaceFlow::solve_pockets() {
  const int nx = g_.nx(), ny = g_.ny(), nz = g_.nz();
  const std::array<int, 3> n{nx, ny, nz};
  const std::array<bool, 3> per{g_.x().periodic(), g_.y().periodic(), g_.z().periodic()};
  const long nxg = comm_.nx_global(), x0 = comm_.x_offset();
  // Visited flags in the extrapolation's state (dead until the extrapolation resets it): 1 seen,
  // 2 a pocket's cell (coupled_step.cpp reads them).
  if (known_.size() != g_.size()) known_ = LabelField(g_, Where::Cell, "known", 0);
  known_.fill(0);
  std::uint8_t* seen = known_.data();
  // The search's stack in s_.u and each seen cell's piece in s_.v (both dead from the right-hand
  // side to the correction; storage indices and piece numbers are exact as doubles).
  double* stack = s_.u.data();
  double* label = s_.v.data();
  const double* CF[3] = {op_.cx.data(), op_.cy.data(), op_.cz.data()};
  const std::uint8_t* act = op_.active.data();
  // Without a periodic direction and slab ends the neighbours are c ± stride: a ghost cell is
  // then never active (the assembly marks interior cells only and exchanges the flags of images
  // alone), so the search does not leave the slab. Across a slab end the ghost cells are the
  // neighbours' active cells: the general form stops there.
  const bool by_stride = !per[0] && !per[1] && !per[2] && !comm_.slab_end(0) && !comm_.slab_end(1);
  auto search = [&](std::size_t c0, double id, Piece& pc) {
    std::size_t top = 0;
    stack[top++] = static_cast<double>(c0);
    seen[c0] = 1;
    while (top > 0) {
      const std::size_t c = static_cast<std::size_t>(stack[--top]);
      label[c] = id;
      pc.dirichlet = pc.dirichlet || op_.dirichlet[c] > 0.0;
      const std::array<int, 3> q0 = g_.ijk(c);
      pc.lo = std::min(pc.lo, q0[0]);
      pc.hi = std::max(pc.hi, q0[0]);
      for (int d = 0; d < 3; ++d) {
        const std::size_t ds = static_cast<std::size_t>(d);
        if (n[ds] == 1) continue;
        for (int o = -1; o <= 1; o += 2) {
          std::size_t nb, f;
          if (by_stride) {
            const std::size_t sd = g_.stride(d);
            nb = o < 0 ? c - sd : c + sd;
            f = o < 0 ? nb : c;  // the face between them has the lower index
          } else {
            std::array<int, 3> q = q0;
            q[ds] = wrap_index(q[ds] + o, n[ds], per[ds]);
            if (q[ds] < 0 || q[ds] >= n[ds]) continue;
            nb = g_.idx(q[0], q[1], q[2]);
            f = o < 0 ? nb : c;
          }
          if (!(CF[d][f] > 0.0) || !act[nb] || seen[nb]) continue;
          seen[nb] = 1;
          stack[top++] = static_cast<double>(nb);
        }
      }
    }
  };
  // 1. this rank's pieces, numbered in the order of their first cells
  std::vector<Piece> pieces;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c0 = g_.idx(i, j, k);
        if (!act[c0] || seen[c0]) continue;
        Piece pc;
        pc.first = (static_cast<long>(k) * ny + j) * nxg + x0 + i;
        pc.lo = pc.hi = i;
        search(c0, static_cast<double>(pieces.size()), pc);
        pieces.push_back(pc);
      }
  // 2. the pieces joined across the east slab end (the west end is its neighbour's east end)
  std::vector<std::array<long, 2>> links;  // (local piece, the east rank's local piece)
  if (comm_.size() > 1) comm_.exchange_ghosts(s_.v);  // collective: every rank, an east end or not
  if (comm_.slab_end(1)) {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::size_t c = g_.idx(nx - 1, j, k);
        if (act[c] && act[c + 1] && CF[0][c] > 0.0)
          links.push_back({static_cast<long>(label[c]), static_cast<long>(label[c + 1])});
      }
  }
  // 3. the components, the same on every rank: pieces numbered in rank order, merged by links
  const std::vector<long> counts = comm_.all_gather(std::vector<long>{static_cast<long>(pieces.size())});
  std::vector<long> offset(counts.size() + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), offset.begin() + 1);
  const long me = offset[static_cast<std::size_t>(comm_.rank())];
  const long east = comm_.slab_end(1) ? offset[static_cast<std::size_t>((comm_.rank() + 1) % comm_.size())] : 0;
  for (auto& l : links) l = {l[0] + me, l[1] + east};
  const std::vector<Piece> all = comm_.size() > 1 ? comm_.all_gather(pieces) : pieces;
  const std::vector<std::array<long, 2>> all_links = comm_.size() > 1 ? comm_.all_gather(links) : links;
  std::vector<int> parent(all.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& l : all_links) {
    const int a = find_root(parent, static_cast<int>(l[0])), b = find_root(parent, static_cast<int>(l[1]));
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
  // per root: a Dirichlet coefficient anywhere, and the first cell
  std::vector<int> root_dirichlet(all.size(), 0);
  std::vector<long> root_first(all.size(), -1);
  for (std::size_t p = 0; p < all.size(); ++p) {
    const std::size_t r = static_cast<std::size_t>(find_root(parent, static_cast<int>(p)));
    root_dirichlet[r] = root_dirichlet[r] || all[p].dirichlet;
    root_first[r] = root_first[r] < 0 ? all[p].first : std::min(root_first[r], all[p].first);
  }
  std::vector<int> pocket_of_root(all.size(), -1);
  std::vector<long> pin;  // each pocket's first cell
  for (std::size_t r = 0; r < all.size(); ++r)
    if (parent[r] == static_cast<int>(r) && !root_dirichlet[r]) {
      pocket_of_root[r] = static_cast<int>(pin.size());
      pin.push_back(root_first[r]);
    }
  const int pockets = static_cast<int>(pin.size());
  if (pockets == 0) return 0;
  std::vector<int> pocket(pieces.size(), -1);  // of each local piece
  for (std::size_t p = 0; p < pieces.size(); ++p)
    pocket[p] = pocket_of_root[static_cast<std::size_t>(find_root(parent, static_cast<int>(me + static_cast<long>(p))))];
  // 4. Σ b and the count per (pocket, plane): a segment of the pocket's local x range each
  std::vector<int> lo(static_cast<std::size_t>(pockets), nx), hi(static_cast<std::size_t>(pockets), -1);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (pocket[p] < 0) continue;
    const std::size_t q = static_cast<std::size_t>(pocket[p]);
    lo[q] = std::min(lo[q], pieces[p].lo);
    hi[q] = std::max(hi[q], pieces[p].hi);
  }
  std::vector<std::size_t> seg(static_cast<std::size_t>(pockets) + 1, 0);
  for (std::size_t q = 0; q < lo.size(); ++q) seg[q + 1] = seg[q] + static_cast<std::size_t>(std::max(0, hi[q] - lo[q] + 1));
  std::vector<PlanePartial> part(seg.back());
  for (std::size_t q = 0; q < lo.size(); ++q)
    for (int i = lo[q]; i <= hi[q]; ++i) {
      PlanePartial& pp = part[seg[q] + static_cast<std::size_t>(i - lo[q])];
      pp.pocket = static_cast<int>(q);
      pp.plane = static_cast<int>(x0) + i;
    }
  // fn(c, i, pocket) for every cell of a pocket, in (k, j, i) order
  auto for_pocket_cells = [&](auto&& fn) {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = g_.idx(i, j, k);
          const int q = act[c] ? pocket[static_cast<std::size_t>(label[c])] : -1;
          if (q >= 0) fn(c, i, static_cast<std::size_t>(q));
        }
  };
  for_pocket_cells([&](std::size_t c, int i, std::size_t q) {
    PlanePartial& pp = part[seg[q] + static_cast<std::size_t>(i - lo[q])];
    pp.sum += rhs_[c];
    pp.count += 1.0;
  });
  // gathered in rank order, the partials of each pocket come in global plane order
  const std::vector<PlanePartial> all_part = comm_.size() > 1 ? comm_.all_gather(part) : part;
  std::vector<double> sum(static_cast<std::size_t>(pockets), 0.0), count(static_cast<std::size_t>(pockets), 0.0);
  for (const PlanePartial& pp : all_part) {
    sum[static_cast<std::size_t>(pp.pocket)] += pp.sum;
    count[static_cast<std::size_t>(pp.pocket)] += pp.count;
  }
  // 5. the mean removed, and the first cell pinned by the rank that owns it
  for_pocket_cells([&](std::size_t c, int, std::size_t q) {
    rhs_[c] -= sum[q] / count[q];
    seen[c] = 2;
  });
  for (const long key : pin) {
    const int pi = static_cast<int>(key % nxg - x0), pj = static_cast<int>((key / nxg) % ny), pk = static_cast<int>(key / nxg / ny);
    if (pi < 0 || pi >= nx) continue;
    const std::size_t c = g_.idx(pi, pj, pk);
    const double w = std::max({op_.cx(pi - 1, pj, pk), op_.cx(pi, pj, pk), op_.cy(pi, pj - 1, pk), op_.cy(pi, pj, pk),
                               op_.cz(pi, pj, pk - 1), op_.cz(pi, pj, pk)});
    op_.dirichlet[c] += w;
    rhs_[c] += w * s_.p[c];
  }
  return pockets;
}

}  // namespace sl
