// The slab decomposition along x and the communicator's non-template parts: reductions and the
// plane exchange between neighbouring slabs (MPI builds).
#include "solver/comm.hpp"

#include <stdexcept>
#include <string>

namespace sl {

static_assert(Grid::ng == 1, "the plane exchange moves one ghost plane per side");

std::vector<int> slab_bounds(int nx, int ranks) {
  if (ranks < 1) throw std::invalid_argument("slab decomposition: need at least one rank, got " + std::to_string(ranks));
  if (nx < ranks)
    throw std::invalid_argument("slab decomposition: " + std::to_string(nx) + " x cell" + (nx == 1 ? "" : "s") +
                                " cannot be split over " + std::to_string(ranks) +
                                " ranks (each rank owns at least one x plane" +
                                (nx == 1 ? "; a 2D grid runs on one rank)" : ")"));
  std::vector<int> b(static_cast<std::size_t>(ranks) + 1, 0);
  const int base = nx / ranks, extra = nx % ranks;
  for (int r = 0; r < ranks; ++r) b[static_cast<std::size_t>(r) + 1] = b[static_cast<std::size_t>(r)] + base + (r < extra ? 1 : 0);
  return b;
}

Grid slab_grid(const Grid& whole, const std::vector<int>& bounds, int rank) {
  if (rank < 0 || static_cast<std::size_t>(rank) + 1 >= bounds.size())
    throw std::invalid_argument("slab_grid: rank " + std::to_string(rank) + " outside the decomposition");
  const int i0 = bounds[static_cast<std::size_t>(rank)], i1 = bounds[static_cast<std::size_t>(rank) + 1];
  const bool one_rank = bounds.size() == 2;
  return Grid(Axis::slab(whole.x(), i0, i1, whole.x().periodic() && one_rank), whole.y(), whole.z());
}

Comm::Comm(const Grid& g) : g_(&g), bounds_{0, g.nx()}, x_periodic_(g.x().periodic()) {}

#ifdef SIDELAUNCH_HAVE_MPI
Comm::Comm(const Grid& local, MPI_Comm comm, std::vector<int> bounds, bool x_periodic)
    : g_(&local), bounds_(std::move(bounds)), x_periodic_(x_periodic), mpi_(comm) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  if (bounds_.size() != static_cast<std::size_t>(size_) + 1)
    throw std::invalid_argument("Comm: the decomposition has " + std::to_string(bounds_.size() - 1) + " slabs for " +
                                std::to_string(size_) + " ranks");
  const int n_own = bounds_[static_cast<std::size_t>(rank_) + 1] - bounds_[static_cast<std::size_t>(rank_)];
  if (n_own != local.nx())
    throw std::invalid_argument("Comm: rank " + std::to_string(rank_) + " owns " + std::to_string(n_own) +
                                " x planes but its grid has " + std::to_string(local.nx()));
  if (size_ > 1 && local.x().periodic())
    throw std::invalid_argument("Comm: a slab of a split periodic axis must not be periodic itself (Axis::slab)");
  west_ = rank_ > 0 ? rank_ - 1 : (x_periodic ? size_ - 1 : -1);
  east_ = rank_ < size_ - 1 ? rank_ + 1 : (x_periodic ? 0 : -1);
}
#endif

double Comm::max(double local) const {
#ifdef SIDELAUNCH_HAVE_MPI
  if (size_ > 1) {
    double m = local;
    MPI_Allreduce(&local, &m, 1, MPI_DOUBLE, MPI_MAX, mpi_);
    ++traffic_.collectives, traffic_.bytes += sizeof(double);
    return m;
  }
#endif
  return local;
}

double Comm::min(double local) const { return -max(-local); }  // (negation is exact)

double Comm::sum_planes(const std::vector<double>& plane) const {
  const std::vector<double>* all = &plane;
#ifdef SIDELAUNCH_HAVE_MPI
  std::vector<double> gathered;
  if (size_ > 1) {
    std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
    for (int r = 0; r < size_; ++r) {
      displs[static_cast<std::size_t>(r)] = bounds_[static_cast<std::size_t>(r)];
      counts[static_cast<std::size_t>(r)] = bounds_[static_cast<std::size_t>(r) + 1] - bounds_[static_cast<std::size_t>(r)];
    }
    gathered.resize(static_cast<std::size_t>(nx_global()));
    MPI_Allgatherv(plane.data(), static_cast<int>(plane.size()), MPI_DOUBLE, gathered.data(), counts.data(),
                   displs.data(), MPI_DOUBLE, mpi_);
    ++traffic_.collectives, traffic_.bytes += plane.size() * sizeof(double);
    all = &gathered;
  }
#endif
  double s = 0.0;
  for (double v : *all) s += v;
  return s;
}

void Comm::exchange_x_planes(void* base, std::size_t elem, int nx, std::size_t sx, std::size_t rows) const {
#ifdef SIDELAUNCH_HAVE_MPI
  if (size_ < 2) return;
  const std::size_t plane_bytes = rows * elem;
  auto* b = static_cast<unsigned char*>(base);
  // Pack plane i (-1 .. nx, ghost layer 1) of every row into buf, or unpack it.
  auto copy_plane = [&](int i, unsigned char* buf, bool pack) {
    for (std::size_t r = 0; r < rows; ++r) {
      unsigned char* e = b + (r * sx + static_cast<std::size_t>(i + 1)) * elem;
      unsigned char* q = buf + r * elem;
      for (std::size_t t = 0; t < elem; ++t) {
        if (pack) q[t] = e[t];
        else e[t] = q[t];
      }
    }
  };
  std::vector<unsigned char> to_west(plane_bytes), to_east(plane_bytes), from_west(plane_bytes), from_east(plane_bytes);
  MPI_Request req[4];
  int nreq = 0;
  const int tag_east = 1, tag_west = 2;  // the direction a message travels
  const int count = static_cast<int>(plane_bytes);
  if (west_ >= 0) MPI_Irecv(from_west.data(), count, MPI_BYTE, west_, tag_east, mpi_, &req[nreq++]);
  if (east_ >= 0) MPI_Irecv(from_east.data(), count, MPI_BYTE, east_, tag_west, mpi_, &req[nreq++]);
  if (west_ >= 0) {
    copy_plane(0, to_west.data(), true);
    MPI_Isend(to_west.data(), count, MPI_BYTE, west_, tag_west, mpi_, &req[nreq++]);
  }
  if (east_ >= 0) {
    copy_plane(nx - 1, to_east.data(), true);
    MPI_Isend(to_east.data(), count, MPI_BYTE, east_, tag_east, mpi_, &req[nreq++]);
  }
  MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  const std::size_t sends = static_cast<std::size_t>((west_ >= 0) + (east_ >= 0));
  traffic_.messages += sends, traffic_.bytes += sends * plane_bytes;
  if (west_ >= 0) copy_plane(-1, from_west.data(), false);
  if (east_ >= 0) copy_plane(nx, from_east.data(), false);
#else
  (void)base, (void)elem, (void)nx, (void)sx, (void)rows;
#endif
}

namespace {
// The bytes of planes [0, n) of every row of a layout (row stride sx elements, one ghost first).
void pack_planes(const unsigned char* a, std::size_t elem, std::size_t sx, std::size_t rows, int i0, int n,
                 unsigned char* out) {
  const std::size_t len = static_cast<std::size_t>(n) * elem;
  for (std::size_t r = 0; r < rows; ++r) {
    const unsigned char* src = a + (r * sx + static_cast<std::size_t>(i0 + 1)) * elem;
    for (std::size_t t = 0; t < len; ++t) out[r * len + t] = src[t];
  }
}
void unpack_planes(const unsigned char* in, std::size_t elem, std::size_t sx, std::size_t rows, int i0, int n,
                   unsigned char* a) {
  const std::size_t len = static_cast<std::size_t>(n) * elem;
  for (std::size_t r = 0; r < rows; ++r) {
    unsigned char* dst = a + (r * sx + static_cast<std::size_t>(i0 + 1)) * elem;
    for (std::size_t t = 0; t < len; ++t) dst[t] = in[r * len + t];
  }
}
// MPI's counts and displacements (bytes) of every rank's planes in a gather or scatter.
struct PlaneCounts {
  std::vector<int> counts, displs;
  int total = 0;
  PlaneCounts(const std::vector<int>& bounds, std::size_t elem, std::size_t rows) {
    const std::size_t n = bounds.size() - 1;
    counts.resize(n), displs.resize(n);
    for (std::size_t u = 0; u < n; ++u) {
      counts[u] = static_cast<int>(static_cast<std::size_t>(bounds[u + 1] - bounds[u]) * elem * rows);
      displs[u] = total;
      total += counts[u];
    }
  }
};
}  // namespace

void Comm::gather_planes(const void* local, std::size_t elem, std::size_t sx, std::size_t rows,
                         const std::vector<int>& bounds, void* whole, std::size_t whole_sx) const {
  const int n_own = bounds[static_cast<std::size_t>(rank_) + 1] - bounds[static_cast<std::size_t>(rank_)];
  std::vector<unsigned char> mine(static_cast<std::size_t>(n_own) * elem * rows);
  pack_planes(static_cast<const unsigned char*>(local), elem, sx, rows, 0, n_own, mine.data());
  if (size_ == 1) {
    unpack_planes(mine.data(), elem, whole_sx, rows, 0, n_own, static_cast<unsigned char*>(whole));
    return;
  }
#ifdef SIDELAUNCH_HAVE_MPI
  const PlaneCounts pc(bounds, elem, rows);
  std::vector<unsigned char> all(rank_ == 0 ? static_cast<std::size_t>(pc.total) : 0);
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, all.data(), pc.counts.data(), pc.displs.data(), MPI_BYTE,
              0, mpi_);
  ++traffic_.collectives, traffic_.bytes += rank_ == 0 ? 0 : mine.size();
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r) {
      const std::size_t u = static_cast<std::size_t>(r);
      unpack_planes(all.data() + pc.displs[u], elem, whole_sx, rows, bounds[u], bounds[u + 1] - bounds[u],
                    static_cast<unsigned char*>(whole));
    }
#endif
}

void Comm::scatter_planes(const void* whole, std::size_t whole_sx, const std::vector<int>& bounds, void* local,
                          std::size_t elem, std::size_t sx, std::size_t rows) const {
  const int n_own = bounds[static_cast<std::size_t>(rank_) + 1] - bounds[static_cast<std::size_t>(rank_)];
  std::vector<unsigned char> mine(static_cast<std::size_t>(n_own) * elem * rows);
  if (size_ == 1) {
    pack_planes(static_cast<const unsigned char*>(whole), elem, whole_sx, rows, 0, n_own, mine.data());
  } else {
#ifdef SIDELAUNCH_HAVE_MPI
    const PlaneCounts pc(bounds, elem, rows);
    std::vector<unsigned char> all(rank_ == 0 ? static_cast<std::size_t>(pc.total) : 0);
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) {
        const std::size_t u = static_cast<std::size_t>(r);
        pack_planes(static_cast<const unsigned char*>(whole), elem, whole_sx, rows, bounds[u], bounds[u + 1] - bounds[u],
                    all.data() + pc.displs[u]);
      }
    MPI_Scatterv(all.data(), pc.counts.data(), pc.displs.data(), MPI_BYTE, mine.data(), static_cast<int>(mine.size()),
                 MPI_BYTE, 0, mpi_);
    ++traffic_.collectives, traffic_.bytes += rank_ == 0 ? static_cast<std::size_t>(pc.total) - mine.size() : 0;
#endif
  }
  unpack_planes(mine.data(), elem, sx, rows, 0, n_own, static_cast<unsigned char*>(local));
}

int Comm::broadcast(int v) const {
#ifdef SIDELAUNCH_HAVE_MPI
  if (size_ > 1) {
    MPI_Bcast(&v, 1, MPI_INT, 0, mpi_);
    ++traffic_.collectives, traffic_.bytes += rank_ == 0 ? sizeof(int) : 0;
  }
#endif
  return v;
}

}  // namespace sl
