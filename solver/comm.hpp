// The decomposition/communicator abstraction (DESIGN.md "Decomposition (MPI)"): every access to a
// neighbour across the edge of the cells a process owns (periodic images; in an MPI build the
// neighbouring slabs along x) and every global reduction goes through here.
//
// The grid a Comm serves is the process' own: the whole grid in a serial run, one slab of x
// planes [x_offset, x_offset + nx) of the whole (Axis::slab) when the run is split over ranks.
// Sums over cells are formed per global x plane and added in plane order, so a sum is bitwise
// the same for any number of ranks and threads (the serial build is the same code with one rank).
#pragma once
#include "solver/field.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef SIDELAUNCH_HAVE_MPI
#include <mpi.h>
#endif

namespace sl {

// The slab decomposition of nx x cells over `ranks` ranks: rank r owns [b[r], b[r+1]), the first
// nx % ranks ranks one plane more than the others. Throws std::invalid_argument naming the
// numbers when a rank would own no plane (nx < ranks; a 2D grid has one x cell).
std::vector<int> slab_bounds(int nx, int ranks);

// Rank r's grid of a decomposition of `whole` (its x axis Axis::slab of the planes b[r]..b[r+1];
// y and z as whole's).
Grid slab_grid(const Grid& whole, const std::vector<int>& bounds, int rank);

#ifdef SIDELAUNCH_HAVE_MPI
// MPI_Init_thread asking for MPI_THREAD_FUNNELED (OpenMP threads run beside the main thread's MPI
// calls); false, with the reason in why, when the library offers less (MPI is initialised then);
// without why, the reason is printed and every rank aborted (tests, benchmarks).
bool init_mpi_funneled(int* argc, char*** argv, std::string* why = nullptr);
#endif

class Comm {
 public:
  // One process owns the whole grid g.
  explicit Comm(const Grid& g);
#ifdef SIDELAUNCH_HAVE_MPI
  // Rank `rank of comm` owns `local`, its slab of a decomposition with the given bounds (the
  // same on every rank; bounds.size() == ranks + 1). x_periodic: the whole x axis is periodic
  // (rank 0 and the last rank are then neighbours). Collective: the Comm works on its own
  // duplicate of comm.
  Comm(const Grid& local, MPI_Comm comm, std::vector<int> bounds, bool x_periodic);
#endif

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Global x index of the local cell 0, and the whole grid's number of x cells.
  int x_offset() const { return bounds_[static_cast<std::size_t>(rank_)]; }
  int nx_global() const { return bounds_.back(); }
  const std::vector<int>& bounds() const { return bounds_; }
  // The whole x axis is periodic (a slab of it split over ranks is not periodic itself).
  bool x_periodic() const { return x_periodic_; }
  // The local grid's side (d, hi) is a wall of the whole domain: neither a periodic wrap nor the
  // edge of a neighbouring slab, whose ghost cells are then real cells (filled by exchange_ghosts).
  // Every "is this face a domain wall" test of the flow asks here, not Axis::periodic(): a slab's
  // own x axis is not periodic, yet its inner ends are no walls.
  bool domain_edge(int d, int hi) const {
    if (d != 0 || size_ == 1) return !g_->axis(d).periodic();
    return (hi != 0 ? east_ : west_) < 0;
  }
  // The x end (hi: east) borders another rank's slab (across the periodic wrap too): the cells
  // beyond it are that rank's, reached through the exchanges.
  bool slab_end(int hi) const { return size_ > 1 && (hi != 0 ? east_ : west_) >= 0; }
  // The same, not across the periodic wrap: the neighbour's cells are the whole grid's next ones
  // (for stencils that one process does not wrap either, such as the extrapolation's layers).
  bool inner_slab_end(int hi) const {
    return slab_end(hi) && (hi != 0 ? x_offset() + g_->nx() < nx_global() : x_offset() > 0);
  }
  // Throws std::invalid_argument, on every rank alike (the bounds are the same everywhere), when
  // a slab holds fewer than `planes` x planes: what a stencil `what` needs across a slab end.
  void require_slab_width(int planes, const char* what) const;

  // The whole grid's x axis (every slab's faces; periodic when the whole is).
  const Axis& whole_x_axis() const { return x_axis_; }
  // Local x index i (a cell, or the face on its high side) in the whole axis' indices as one
  // process numbers it: i + x_offset(), and a slab's face −1 across a periodic wrap as the face
  // n − 1 one process wraps it to. Geometry beside a slab's end evaluated on the whole axis at
  // this index has the serial bits (the ghost cells' own widths across a wrap may differ in the
  // last bit: see x_width).
  int x_global(int i) const {
    const int gi = i + x_offset();
    return x_periodic_ && gi < 0 ? gi + nx_global() : gi;
  }
  // Width of the x cell with local index i, for any cell of the whole axis (i from -x_offset()
  // to nx_global() - x_offset() - 1, any i when x is periodic: the index wraps): the neighbouring
  // slabs' cells beyond the ghost layer too, as the whole axis gives it (the same bits as Axis::h
  // of the slab's own cells; a ghost cell's Axis::h across a periodic wrap, built from the
  // whole's ghost faces, may differ from its image's in the last bit).
  double x_width(int i) const {
    int gi = i + x_offset();
    const int n = nx_global();
    if (x_periodic_) gi = ((gi % n) + n) % n;
    const std::size_t u = static_cast<std::size_t>(gi);
    return x_faces_[u + 1] - x_faces_[u];
  }
  // The `width` x planes beyond each end of the slab that is no domain wall, for stencils that
  // reach further than the ghost layer (the height functions' 7-cell columns): lo[p rows + r]
  // holds local plane p - width of storage row r (rows = sy (nz + 2), a plane's (j, k) rows with
  // their ghosts, row r = (j + 1) + sy (k + 1)), hi[p rows + r] plane nx + p; from the west and
  // east neighbours' owned planes (across the periodic wrap too). Sides that are domain walls (and
  // every side on one rank) are left empty. Collective; throws std::invalid_argument on every rank
  // when a slab holds fewer than `width` planes.
  void exchange_band(const Field& f, int width, std::vector<double>& lo, std::vector<double>& hi) const;
  // Records of the two slab ends: `rec` holds per row 4 records of `elem` bytes, [the west
  // neighbour's east end | this rank's west end | its east end | the east neighbour's west end];
  // the middle two are sent, the outer two received (those of a side without a neighbour are left
  // as they are). The advection's fluxes, the ghost cells' PLIC planes, the band. Collective.
  void exchange_ends(void* rec, std::size_t elem, std::size_t rows) const {
    exchange_x_planes(rec, elem, 2, 4, rows);
  }

  // Extrema over all ranks (exact: independent of the order).
  double max(double local) const;
  double min(double local) const;
  // The sum of per-plane partial sums: plane[i] for the local x planes i = 0..nx-1, added in
  // global plane order after the ranks' planes are gathered (the same bits on every rank and for
  // any number of ranks).
  double sum_planes(const std::vector<double>& plane) const;
  // An exact integer sum over the ranks (counts).
  long sum_count(long local) const;
  // Every rank's `mine`, concatenated in rank order, on every rank (trivially copyable T; the
  // small per-rank tables of a global decision, such as the pockets' components). Collective.
  template <class T>
  std::vector<T> all_gather(const std::vector<T>& mine) const {
    std::vector<unsigned char> all;
    all_gather_bytes(mine.data(), mine.size() * sizeof(T), all);
    std::vector<T> out(all.size() / sizeof(T));
    if (!out.empty()) std::memcpy(out.data(), all.data(), all.size());
    return out;
  }
  // The sum of (z plane, x plane) partials, part[k nx + i] for the local x planes i: summed over
  // k in order per x plane, then sum_planes. Every sum over cells ends here (sum_cells, the
  // pressure operator's dot and residual, the multigrid's CG sums).
  double sum_partials(const std::vector<double>& part) const;

  // fn() on rank 0 alone (work on a gathered whole, e.g. a factorisation); an exception there is
  // thrown on every rank (rank 0's message; `what` on the others), so that no rank is left
  // waiting in the next collective. On one rank, fn() as it is. Collective.
  template <class Fn>
  void on_root(Fn&& fn, const char* what) const;

  // Fill the ghost layers that are images of cells: the neighbouring slabs' planes along x (MPI),
  // then the periodic wraps (x on one rank, y, z), for any field location (a face field along a
  // periodic direction stores n distinct faces, face n-1 == face -1; across slabs face -1 is the
  // west neighbour's face nx-1, like a cell). Other ghosts are left as they are.
  template <class T>
  void exchange_ghosts(BasicField<T>& f) const;

  // Deterministic sum over the local cells: per (z plane, x plane) partials over j, summed over z
  // per x plane, then sum_planes, so the result depends on neither the thread nor the rank count.
  // `fn(i,j,k)` returns the cell's contribution.
  template <class Fn>
  double sum_cells(Fn&& fn) const;
  template <class Fn>
  double max_cells(Fn&& fn) const;

  const Grid& grid() const { return *g_; }

  // Arrays of other layouts that share the decomposition's x neighbours (the multigrid's levels):
  // `rows` rows of `sx` elements of `elem` bytes each, x fastest, a row holding one ghost element,
  // the nx owned ones, then one ghost element (the grid's own layout: sx = nx + 2, rows = sy (nz + 2)).
  // exchange_x_planes: the ghost planes from the x neighbours (a no-op on one rank);
  // gather_planes: the owned planes of every rank into rank 0's whole array (its rows of whole_sx
  // elements; `bounds` as bounds(): the global x index of each rank's first plane, and the whole
  // count last); scatter_planes: back from rank 0's whole array. Collective: every rank calls.
  void exchange_x_planes(void* base, std::size_t elem, int nx, std::size_t sx, std::size_t rows) const;
  void gather_planes(const void* local, std::size_t elem, std::size_t sx, std::size_t rows, const std::vector<int>& bounds,
                     void* whole, std::size_t whole_sx) const;
  void scatter_planes(const void* whole, std::size_t whole_sx, const std::vector<int>& bounds, void* local,
                      std::size_t elem, std::size_t sx, std::size_t rows) const;
  // The value of rank 0 on every rank.
  int broadcast(int v) const;
  double broadcast(double v) const;
#ifdef SIDELAUNCH_HAVE_MPI
  // The communicator the ranks share (a duplicate of the one given; MPI_COMM_NULL on one rank
  // without MPI): collective libraries such as parallel HDF5 open their files on it.
  MPI_Comm mpi_comm() const { return mpi_; }
#endif

  // What this rank has sent since the last reset (benchmarks/mpi_poisson.cpp, the communication
  // model): point-to-point messages and collective calls, and the bytes it contributed to them.
  struct Traffic {
    std::size_t messages = 0, collectives = 0, bytes = 0;
  };
  Traffic traffic() const { return traffic_; }
  void reset_traffic() const { traffic_ = Traffic{}; }

 private:
  void all_gather_bytes(const void* mine, std::size_t bytes, std::vector<unsigned char>& all) const;

  const Grid* g_;
  int rank_ = 0, size_ = 1;
  std::vector<int> bounds_;
  int west_ = -1, east_ = -1;  // neighbour ranks along x (-1: none, a domain edge)
  std::vector<double> x_faces_;  // the whole x axis' faces 0 .. nx_global()
  Axis x_axis_;                  // the whole x axis (from x_faces_)
  bool x_periodic_ = false;
  mutable Traffic traffic_;
#ifdef SIDELAUNCH_HAVE_MPI
  MPI_Comm mpi_ = MPI_COMM_NULL;
  std::shared_ptr<MPI_Comm> mpi_owner_;  // the duplicate of the caller's communicator (freed last)
#endif
};

template <class T>
void Comm::exchange_ghosts(BasicField<T>& f) const {
  const Grid& g = *g_;
  const int ng = Grid::ng;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  if (size_ > 1) {
    exchange_x_planes(f.data(), sizeof(T), nx, g.sx(), g.sy() * static_cast<std::size_t>(nz + 2 * ng));
  } else if (g.x().periodic()) {
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int j = -ng; j < ny + ng; ++j)
        for (int gi = 1; gi <= ng; ++gi) {
          f(-gi, j, k) = f(nx - gi, j, k);
          f(nx - 1 + gi, j, k) = f(gi - 1, j, k);
        }
  }
  if (g.y().periodic()) {
#pragma omp parallel for collapse(2)
    for (int k = -ng; k < nz + ng; ++k)
      for (int gj = 1; gj <= ng; ++gj)
        for (int i = -ng; i < nx + ng; ++i) {
          f(i, -gj, k) = f(i, ny - gj, k);
          f(i, ny - 1 + gj, k) = f(i, gj - 1, k);
        }
  }
  if (g.z().periodic()) {
#pragma omp parallel for collapse(2)
    for (int gk = 1; gk <= ng; ++gk)
      for (int j = -ng; j < ny + ng; ++j)
        for (int i = -ng; i < nx + ng; ++i) {
          f(i, j, -gk) = f(i, j, nz - gk);
          f(i, j, nz - 1 + gk) = f(i, j, gk - 1);
        }
  }
}

template <class Fn>
double Comm::sum_cells(Fn&& fn) const {
  const Grid& g = *g_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::size_t snx = static_cast<std::size_t>(nx);
  std::vector<double> part(snx * static_cast<std::size_t>(nz), 0.0);  // part[k nx + i] = Σ_j fn(i, j, k)
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double* p = part.data() + snx * static_cast<std::size_t>(k);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p[i] += fn(i, j, k);
  }
  return sum_partials(part);
}

template <class Fn>
void Comm::on_root(Fn&& fn, const char* what) const {
  if (size_ == 1) {
    fn();
    return;
  }
  std::string failed;
  if (rank_ == 0) {
    try {
      fn();
    } catch (const std::exception& e) {
      failed = e.what();
      if (failed.empty()) failed = what;
    }
  }
  if (broadcast(failed.empty() ? 1 : 0) == 0) throw std::runtime_error(rank_ == 0 ? failed : std::string(what));
}

template <class Fn>
double Comm::max_cells(Fn&& fn) const {
  const Grid& g = *g_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  double m = -1e300;
#pragma omp parallel for reduction(max : m) schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) m = std::max(m, static_cast<double>(fn(i, j, k)));
  return max(m);
}

}  // namespace sl
