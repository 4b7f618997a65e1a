// The slab decomposition along x and the communicator's non-template parts: reductions and the
// plane exchange between neighbouring slabs (MPI builds).
#include "solver/comm.hpp"

#include <algorithm>
#include <climits>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace sl {

static_assert(Grid::ng == 1, "the plane exchange moves one ghost plane per side");

namespace {
// MPI's counts (an int each) of one call: a clear error past INT_MAX bytes.
int mpi_count(std::size_t bytes, const char* what) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw std::overflow_error(std::string(what) + ": " + std::to_string(bytes) +
                              " bytes in one MPI call, more than its int count can hold (2^31 - 1)");
  return static_cast<int>(bytes);
}

}  // namespace

std::vector<int> slab_bounds(int nx, int ranks) {
  if (ranks < 1) throw std::invalid_argument("slab decomposition: need at least one rank, got " + std::to_string(ranks));
  if (nx < ranks)
    throw std::invalid_argument("slab decomposition: " + std::to_string(nx) + " x cell" + (nx == 1 ? "" : "s") +
                                " cannot be split over " + std::to_string(ranks) +
                                " ranks (each rank owns at least one x plane" +
                                (nx == 1 ? "; a 2D grid runs on one rank)" : ")"));
  // Bounds in units of `align` planes (the remainder to the last rank), so that the multigrid's
  // levels stay slabs through log2(align) halvings of x (MgPcg: each rank's children pairs must be
  // its own): the largest align of 16, 8, 4, 2 whose slabs are no larger than the plain balance's
  // largest, or 10 % over the mean, and whose smallest slab holds as many planes as the plain
  // balance's smallest or 3 (the free surface's stencils reach 3 planes across a slab end:
  // Comm::require_slab_width); else align 1, the plain balance.
  auto split = [&](int align) {
    std::vector<int> b(static_cast<std::size_t>(ranks) + 1, 0);
    const int units = nx / align, base = units / ranks, extra = units % ranks;
    for (int r = 0; r < ranks; ++r)
      b[static_cast<std::size_t>(r) + 1] = b[static_cast<std::size_t>(r)] + align * (base + (r < extra ? 1 : 0));
    b.back() = nx;
    return b;
  };
  const int plain_max = (nx + ranks - 1) / ranks;
  const double limit = std::max(static_cast<double>(plain_max), 1.1 * nx / ranks);
  for (int align = 16; align >= 2; align /= 2) {
    if (nx / align < ranks) continue;
    const std::vector<int> b = split(align);
    int largest = 0, smallest = nx;
    for (int r = 0; r < ranks; ++r) {
      const int w = b[static_cast<std::size_t>(r) + 1] - b[static_cast<std::size_t>(r)];
      largest = std::max(largest, w);
      smallest = std::min(smallest, w);
    }
    if (largest <= limit && smallest >= std::min(3, nx / ranks)) return b;
  }
  return split(1);
}

Grid slab_grid(const Grid& whole, const std::vector<int>& bounds, int rank) {
  if (rank < 0 || static_cast<std::size_t>(rank) + 1 >= bounds.size())
    throw std::invalid_argument("slab_grid: rank " + std::to_string(rank) + " outside the decomposition");
  const int i0 = bounds[static_cast<std::size_t>(rank)], i1 = bounds[static_cast<std::size_t>(rank) + 1];
  const bool one_rank = bounds.size() == 2;
  return Grid(Axis::slab(whole.x(), i0, i1, whole.x().periodic() && one_rank), whole.y(), whole.z());
}

#ifdef SIDELAUNCH_HAVE_MPI
bool init_mpi_funneled(int* argc, char*** argv, std::string* why) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided >= MPI_THREAD_FUNNELED) return true;
  const std::string reason =
      "the MPI library offers thread support level " + std::to_string(provided) + ", below MPI_THREAD_FUNNELED";
  if (why == nullptr) {
    std::fprintf(stderr, "%s\n", reason.c_str());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  *why = reason;
  return false;
}
#endif

Comm::Comm(const Grid& g) : g_(&g), bounds_{0, g.nx()}, x_periodic_(g.x().periodic()) {
  x_faces_.resize(static_cast<std::size_t>(g.nx()) + 1);
  for (int i = 0; i <= g.nx(); ++i) x_faces_[static_cast<std::size_t>(i)] = g.x().face(i);
  x_axis_ = Axis::from_faces(x_faces_, x_periodic_);
}

#ifdef SIDELAUNCH_HAVE_MPI
Comm::Comm(const Grid& local, MPI_Comm comm, std::vector<int> bounds, bool x_periodic)
    : g_(&local), bounds_(std::move(bounds)), x_periodic_(x_periodic) {
  // A communicator of its own (collective): the halo tags cannot meet the caller's messages.
  auto* own = new MPI_Comm(MPI_COMM_NULL);
  MPI_Comm_dup(comm, own);
  mpi_owner_ = std::shared_ptr<MPI_Comm>(own, [](MPI_Comm* c) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Comm_free(c);
    delete c;
  });
  mpi_ = *own;
  MPI_Comm_rank(mpi_, &rank_);
  MPI_Comm_size(mpi_, &size_);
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
  // The whole x axis: each rank's faces of its cells (the last rank's end face too), gathered.
  const int nxg = bounds_.back();
  x_faces_.assign(static_cast<std::size_t>(nxg) + 1, 0.0);
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const std::size_t rs = static_cast<std::size_t>(r);
    displs[rs] = bounds_[rs];
    counts[rs] = bounds_[rs + 1] - bounds_[rs] + (r == size_ - 1 ? 1 : 0);
  }
  std::vector<double> mine(static_cast<std::size_t>(counts[static_cast<std::size_t>(rank_)]));
  for (std::size_t i = 0; i < mine.size(); ++i) mine[i] = local.x().face(static_cast<int>(i));
  MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, x_faces_.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, mpi_);
  x_axis_ = Axis::from_faces(x_faces_, x_periodic_);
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

long Comm::sum_count(long local) const {
#ifdef SIDELAUNCH_HAVE_MPI
  if (size_ > 1) {
    long s = 0;
    MPI_Allreduce(&local, &s, 1, MPI_LONG, MPI_SUM, mpi_);
    ++traffic_.collectives, traffic_.bytes += sizeof(long);
    return s;
  }
#endif
  return local;
}

void Comm::all_gather_bytes(const void* mine, std::size_t bytes, std::vector<unsigned char>& all) const {
  const auto* m = static_cast<const unsigned char*>(mine);
  if (size_ == 1) {
    all.assign(m, m + bytes);
    return;
  }
#ifdef SIDELAUNCH_HAVE_MPI
  const int n = mpi_count(bytes, "gathering a table");
  std::vector<int> counts(static_cast<std::size_t>(size_)), displs(static_cast<std::size_t>(size_));
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, mpi_);
  std::size_t total = 0;
  for (std::size_t u = 0; u < counts.size(); ++u) {
    displs[u] = mpi_count(total, "gathering a table");
    total += static_cast<std::size_t>(counts[u]);
  }
  all.resize(total);
  MPI_Allgatherv(m, n, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, mpi_);
  traffic_.collectives += 2, traffic_.bytes += sizeof(int) + bytes;
#endif
}

double Comm::sum_partials(const std::vector<double>& part) const {
  const std::size_t nx = static_cast<std::size_t>(g_->nx());
  std::vector<double> plane(nx, 0.0);
  for (std::size_t o = 0; o + nx <= part.size(); o += nx)
    for (std::size_t i = 0; i < nx; ++i) plane[i] += part[o + i];
  return sum_planes(plane);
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
  const int count = mpi_count(plane_bytes, "the halo exchange");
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

void Comm::require_slab_width(int planes, const char* what) const {
  for (std::size_t r = 0; r + 1 < bounds_.size(); ++r)
    if (bounds_[r + 1] - bounds_[r] < planes)
      throw std::invalid_argument(std::string(what) + ": rank " + std::to_string(r) + "'s slab holds " +
                                  std::to_string(bounds_[r + 1] - bounds_[r]) + " x planes, fewer than the " +
                                  std::to_string(planes) + " it needs across a slab end: use fewer ranks");
}

void Comm::exchange_band(const Field& f, int width, std::vector<double>& lo, std::vector<double>& hi) const {
  lo.clear();
  hi.clear();
  if (size_ < 2) return;
  require_slab_width(width, "the band exchange");
  const Grid& g = *g_;
  const int nx = g.nx();
  const std::size_t rows = g.sy() * static_cast<std::size_t>(g.nz() + 2 * Grid::ng), sx = g.sx();
  const std::size_t w = static_cast<std::size_t>(width);
  const double* a = f.data();
  // per row the 4 records of exchange_ends, each `width` planes
  std::vector<double> rec(4 * w * rows);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t p = 0; p < w; ++p) {
      rec[(4 * r + 1) * w + p] = a[r * sx + p + Grid::ng];
      rec[(4 * r + 2) * w + p] = a[r * sx + static_cast<std::size_t>(nx) - w + p + Grid::ng];
    }
  exchange_ends(rec.data(), w * sizeof(double), rows);
  auto unpack = [&](std::size_t col, std::vector<double>& out) {
    out.resize(w * rows);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t p = 0; p < w; ++p) out[p * rows + r] = rec[(4 * r + col) * w + p];
  };
  if (slab_end(0)) unpack(0, lo);
  if (slab_end(1)) unpack(3, hi);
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
    std::size_t sum = 0;
    for (std::size_t u = 0; u < n; ++u) {
      counts[u] = mpi_count(static_cast<std::size_t>(bounds[u + 1] - bounds[u]) * elem * rows, "gathering planes");
      displs[u] = mpi_count(sum, "gathering planes");
      sum += static_cast<std::size_t>(counts[u]);
    }
    total = mpi_count(sum, "gathering planes");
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
  MPI_Gatherv(mine.data(), mpi_count(mine.size(), "gathering planes"), MPI_BYTE, all.data(), pc.counts.data(), pc.displs.data(), MPI_BYTE,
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
    MPI_Scatterv(all.data(), pc.counts.data(), pc.displs.data(), MPI_BYTE, mine.data(), mpi_count(mine.size(), "scattering planes"),
                 MPI_BYTE, 0, mpi_);
    ++traffic_.collectives, traffic_.bytes += rank_ == 0 ? static_cast<std::size_t>(pc.total) - mine.size() : 0;
#endif
  }
  unpack_planes(mine.data(), elem, sx, rows, 0, n_own, static_cast<unsigned char*>(local));
}

namespace {
// Rank 0's v on every rank of comm (one MPI_Bcast), counted in traffic.
template <class T>
T broadcast_value(T v, int size, int rank, Comm::Traffic& traffic, [[maybe_unused]] const void* mpi) {
#ifdef SIDELAUNCH_HAVE_MPI
  if (size > 1) {
    MPI_Bcast(&v, static_cast<int>(sizeof(T)), MPI_BYTE, 0, *static_cast<const MPI_Comm*>(mpi));
    ++traffic.collectives, traffic.bytes += rank == 0 ? sizeof(T) : 0;
  }
#else
  (void)size, (void)rank, (void)traffic;
#endif
  return v;
}
}  // namespace

#ifdef SIDELAUNCH_HAVE_MPI
int Comm::broadcast(int v) const { return broadcast_value(v, size_, rank_, traffic_, &mpi_); }
double Comm::broadcast(double v) const { return broadcast_value(v, size_, rank_, traffic_, &mpi_); }
#else
int Comm::broadcast(int v) const { return broadcast_value(v, size_, rank_, traffic_, nullptr); }
double Comm::broadcast(double v) const { return broadcast_value(v, size_, rank_, traffic_, nullptr); }
#endif

}  // namespace sl
