// HDF5 (C API) run output: grid face coordinates, cell-centred fields (face velocities averaged,
// chunked + shuffle + deflate), metadata and case text as strings, an extendible time series,
// events and the run's status; the XDMF sidecar (3DRectMesh + VXVYVZ) and the CSV copy.
//
// Crash consistency (see the header): the file is created as <stem>.h5.tmp and renamed to
// <stem>.h5 once its first state is flushed; every later object is created unlinked
// (H5Gcreate_anon / H5Dcreate_anon), flushed, then linked and flushed again; objects already on
// disk change only in place (fixed-size /status attributes, time-series datasets extended with
// uncompressed chunks, group heaps sized in advance). Space HDF5 frees is reused by later
// allocations, so nothing that a flushed state references is ever freed before the flush that
// stops referencing it: the on-disk file is the last flushed state plus unreferenced bytes.
//
// What remains is the flush itself. HDF5 writes a flush's dirty metadata in address order and
// the superblock, which holds the end-of-allocation address readers check every read against,
// last. An object already on disk that comes to reference newly allocated space (a time-series
// column growing into a new chunk, a group's symbol-table node splitting) would therefore reach
// the disk before the end address that covers the new space: a kill inside that flush would
// leave a reference past the end, and reading that object would fail ("addr overflow") although
// the file opens. Hence no column on disk ever gains a chunk: each holds its rows in one chunk
// of `capacity` rows (1024, doubled as often as the rows need), appends write into that chunk in
// place, and the batch that would pass the capacity rebuilds the whole time-series group
// unlinked, with its rows copied over and a chunk at least twice as large, flushes it, and
// links it over the old one (the copies add up to less than twice the rows: O(N) for the run).
// An attribute on /timeseries or a column takes the same rebuild (an object header can grow
// into a new block). The price is file space: HDF5 does not keep the old chunks' free space past
// the file's close, and the last chunk is up to half empty, so the time series takes 2 to 3.5
// times its rows' bytes (measured: 300000 rows of 38 columns 92 -> 295 MB; 4006 rows, 2a
// hydrostatic to 8 s, a file of 4.0 -> 4.6 MB); the 3D runs' snapshots dwarf it. /status takes
// a new attribute (the verdict) in a rebuilt copy too. Symbol-table nodes hold 128 entries, so
// /fields splits one every 64 snapshots. Kill tests measure what is left
// (tests/io/test_h5_output.cpp, tests/app/test_restart.cpp).
#include "io/h5_output.hpp"

#include "solver/apertures.hpp"
#include "solver/surface/vof.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#if defined(SIDELAUNCH_HAVE_MPI) && defined(H5_HAVE_PARALLEL)
#define SIDELAUNCH_PARALLEL_HDF5 1
#endif

namespace sl::io {

namespace detail {
// How this process takes part in the file's raw-data writes. Serial: it writes everything. A file
// open on several MPI ranks (MPI-IO): every rank makes every HDF5 call (metadata operations are
// collective), the data transfers are collective, and the data of the small datasets (grid,
// case, time series, events) is rank 0's, the other ranks selecting nothing; a 3D field is each
// rank's hyperslab of x planes.
struct Xfer {
  bool parallel = false;
  bool root = true;
  hid_t dxpl = H5P_DEFAULT;  // collective transfers when parallel
  int x0 = 0;                // the global x index of this rank's first plane
};
}  // namespace detail

namespace {

namespace fs = std::filesystem;

using detail::Xfer;

void check(herr_t r, const char* what) {
  if (r < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
}
hid_t check_id(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
  return id;
}

// Scoped HDF5 handle.
struct H {
  hid_t id;
  herr_t (*closer)(hid_t);
  H(hid_t i, herr_t (*c)(hid_t), const char* what) : id(check_id(i, what)), closer(c) {}
  ~H() {
    if (id >= 0) closer(id);
  }
  H(const H&) = delete;
  H& operator=(const H&) = delete;
  operator hid_t() const { return id; }
};

// Capacities of the /status strings: fixed so that updates rewrite the attributes in place.
constexpr std::size_t kStateCapacity = 16, kReasonCapacity = 1024;
// Local heap of /fields: room for the names of 4096 snapshots (8 bytes each up to step 9999999)
// before the heap has to move.
constexpr std::size_t kFieldsHeapHint = 32768;
// Time-series samples: written at least this often (wall time) and when this many are pending.
constexpr double kSampleWriteInterval_s = 2.0;
constexpr std::size_t kMaxPendingSamples = 65536;
// Time-series chunk (samples): uncompressed, so appending rewrites a chunk in place. A column's
// one chunk holds kSampleChunk rows doubled until its rows fit (see the top of this file).
constexpr hsize_t kSampleChunk = 1024;
hsize_t sample_capacity(hsize_t rows) {
  constexpr hsize_t kMaxRows = hsize_t{1} << 28;  // a chunk of 2 GiB (HDF5 allows up to 4 GiB)
  if (rows > kMaxRows)
    throw std::runtime_error("RunOutput: more than " + std::to_string(kMaxRows) +
                             " time-series samples: a column's one HDF5 chunk cannot hold them");
  hsize_t c = kSampleChunk;
  while (c < rows) c *= 2;
  return c;
}
// Rows copied at a time when a rebuild carries a column's rows over (512 KiB of doubles).
constexpr hsize_t kCopyRows = 65536;

const char* const kStates[] = {"running", "completed", "stopped", "failed", "interrupted"};

hid_t string_type(std::size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(n, 1));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// A fixed-length string attribute of exactly the text's length (an existing one is replaced).
void string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "attribute delete");
  H type(string_type(value.size()), H5Tclose, "string type");
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute create");
  check(H5Awrite(attr, type, value.empty() ? " " : value.c_str()), "attribute write");
}

// A string attribute of a fixed capacity, created once and then rewritten in place (the text
// null-padded, cut to the capacity at a UTF-8 character boundary).
void fixed_string_attribute(hid_t obj, const std::string& name, std::string value, std::size_t capacity) {
  if (value.size() > capacity) {
    std::size_t n = capacity;
    while (n > 0 && (static_cast<unsigned char>(value[n]) & 0xC0) == 0x80) --n;
    value.resize(n);
  }
  std::vector<char> buf(capacity, '\0');
  std::copy(value.begin(), value.end(), buf.begin());
  H type(string_type(capacity), H5Tclose, "string type");
  if (H5Aexists(obj, name.c_str()) > 0) {
    H attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute open");
    check(H5Awrite(attr, type, buf.data()), "attribute write");
    return;
  }
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute create");
  check(H5Awrite(attr, type, buf.data()), "attribute write");
}

// A scalar attribute, created once and then rewritten in place.
template <class T>
void scalar_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, T value) {
  if (H5Aexists(obj, name.c_str()) > 0) {
    H attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "attribute open");
    check(H5Awrite(attr, mem_type, &value), "attribute write");
    return;
  }
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H attr(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute create");
  check(H5Awrite(attr, mem_type, &value), "attribute write");
}
void f64_attribute(hid_t obj, const std::string& name, double v) {
  scalar_attribute<double>(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v);
}
void i64_attribute(hid_t obj, const std::string& name, long long v) {
  scalar_attribute<long long>(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, v);
}

void describe(hid_t obj, const std::string& unit, const std::string& description) {
  string_attribute(obj, "unit", unit);
  string_attribute(obj, "description", description);
}

// H5Dwrite of the selections (H5S_ALL: the whole dataset) of data only rank 0 holds: in a
// parallel file every rank takes part in the collective transfer, the others selecting nothing.
void write_by_root(const Xfer& x, hid_t ds, hid_t mem_type, hid_t mspace, hid_t fspace, const void* buf,
                   const char* what) {
  if (!x.parallel) {
    check(H5Dwrite(ds, mem_type, mspace, fspace, H5P_DEFAULT, buf), what);
    return;
  }
  H fs(fspace == H5S_ALL ? H5Dget_space(ds) : H5Scopy(fspace), H5Sclose, "dataspace");
  H ms(mspace == H5S_ALL ? H5Scopy(fs) : H5Scopy(mspace), H5Sclose, "dataspace");
  if (!x.root) {
    check(H5Sselect_none(fs), "select none");
    check(H5Sselect_none(ms), "select none");
  }
  check(H5Dwrite(ds, mem_type, ms, fs, x.dxpl, buf), what);
}

void write_1d(const Xfer& x, hid_t loc, const std::string& name, const std::vector<double>& v, const std::string& unit,
              const std::string& description) {
  const hsize_t n = v.size();
  H space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  H ds(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
       "dataset create");
  if (n > 0) write_by_root(x, ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, v.data(), "dataset write");
  describe(ds, unit, description);
}

// The transfer property list of the writes that convert types (variable-length strings): a 64 KiB
// conversion buffer instead of HDF5's 1 MiB default. HDF5 takes that buffer (and a background
// buffer) from its free lists at every such write and keeps them for the rest of the run: the
// events' two string datasets, rewritten at every snapshot, held 5.6 MB (heaptrack, a 640-cell
// 2a coupled run: the largest part of its heap). A strip of 64 KiB converts 4096 strings at a time.
hid_t string_transfer() {
  static const hid_t dxpl = [] {
    const hid_t p = H5Pcreate(H5P_DATASET_XFER);
    if (p < 0 || H5Pset_buffer(p, 64 * 1024, nullptr, nullptr) < 0) throw std::runtime_error("HDF5: transfer property list");
    return p;
  }();
  return dxpl;
}

// A 1D UTF-8 string dataset: variable-length strings; in a parallel file fixed-length ones of the
// longest string's length, null-padded (HDF5's parallel I/O cannot write variable-length data).
void write_strings(const Xfer& x, hid_t loc, const std::string& name, const std::vector<std::string>& v,
                   const std::string& unit, const std::string& description) {
  const hsize_t n = v.size();
  std::size_t longest = 1;
  for (const auto& s : v) longest = std::max(longest, s.size());
  H type(x.parallel ? string_type(longest) : H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  if (!x.parallel) {
    check(H5Tset_size(type, H5T_VARIABLE), "string size");
    check(H5Tset_cset(type, H5T_CSET_UTF8), "string cset");
  }
  H space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  H ds(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "dataset create");
  if (n > 0 && x.parallel) {
    std::vector<char> packed(longest * v.size(), '\0');
    for (std::size_t i = 0; i < v.size(); ++i) std::copy(v[i].begin(), v[i].end(), packed.begin() + static_cast<std::ptrdiff_t>(i * longest));
    write_by_root(x, ds, type, H5S_ALL, H5S_ALL, packed.data(), "dataset write");
  } else if (n > 0) {
    std::vector<const char*> p;
    for (const auto& s : v) p.push_back(s.c_str());
    check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, string_transfer(), p.data()), "dataset write");
  }
  describe(ds, unit, description);
}

// The chunk of a (nz, ny, nx) field: at most 16 Ki cells (128 KiB of doubles), whole x-rows up to
// 128 cells and whole planes where they are small, and at least 4 planes deep where the grid has
// them. The chunk's depth is also the slab write_3d fills and writes at a time, and the staging,
// shuffle and deflate buffers are a chunk each: with 64 Ki cells they were 1.5 MiB of a
// 40x100x40 run's peak (10 B per cell), with 16 Ki 0.4 MiB.
std::array<hsize_t, 3> field_chunk(const Grid& g) {
  const hsize_t nx = static_cast<hsize_t>(g.nx()), ny = static_cast<hsize_t>(g.ny()), nz = static_cast<hsize_t>(g.nz());
  const hsize_t cx = std::min<hsize_t>(nx, 128);
  const hsize_t cy = std::min<hsize_t>(ny, std::max<hsize_t>(32, 8192 / cx));
  const hsize_t cz = std::min<hsize_t>(nz, std::max<hsize_t>(4, 16384 / (cx * cy)));
  return {cz, cy, cx};
}

// A (nz, ny, nx) dataset of the whole grid g written one slab of chunk-deep planes at a time:
// fill(k0, k1, buf) puts this process' cells of planes k0 <= k < k1 into buf (x fastest, elem
// bytes per value; nx_local x cells from x.x0 on). The staging buffer is a slab, not the field: at
// a snapshot write it costs a few planes instead of 8 bytes per cell (the whole field staged put
// the run's peak memory there), and every chunk is complete in one H5Dwrite, so HDF5 never reads
// one back. In a parallel file each rank writes its x planes of the slab in one collective
// transfer (HDF5 then compresses the chunks the ranks share).
void write_3d(const Xfer& x, hid_t loc, const std::string& name, const Grid& g, int nx_local, hid_t file_type,
              hid_t mem_type, std::size_t elem, const std::function<void(int, int, void*)>& fill,
              const std::string& unit, const std::string& description) {
  const hsize_t dims[3] = {static_cast<hsize_t>(g.nz()), static_cast<hsize_t>(g.ny()), static_cast<hsize_t>(g.nx())};
  const hsize_t nxl = static_cast<hsize_t>(nx_local), x0 = static_cast<hsize_t>(x.x0);
  const std::array<hsize_t, 3> chunk = field_chunk(g);
  H space(H5Screate_simple(3, dims, nullptr), H5Sclose, "dataspace");
  H dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
  check(H5Pset_chunk(dcpl, 3, chunk.data()), "set chunk");
  check(H5Pset_shuffle(dcpl), "set shuffle");
  check(H5Pset_deflate(dcpl, 4), "set deflate");
  H ds(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, "dataset create");
  std::vector<unsigned char> buf(static_cast<std::size_t>(chunk[0] * dims[1] * nxl) * elem);
  for (hsize_t k0 = 0; k0 < dims[0]; k0 += chunk[0]) {
    const hsize_t nk = std::min(chunk[0], dims[0] - k0);
    fill(static_cast<int>(k0), static_cast<int>(k0 + nk), buf.data());
    const hsize_t start[3] = {k0, 0, x0}, count[3] = {nk, dims[1], nxl};
    check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr), "slab select");
    H mem(H5Screate_simple(3, count, nullptr), H5Sclose, "dataspace");
    check(H5Dwrite(ds, mem_type, mem, space, x.dxpl, buf.data()), "dataset write");
  }
  describe(ds, unit, description);
}

// Links the unlinked object `obj` as `parent`/`name`, replacing an existing link of that name.
void link_replacing(hid_t parent, const std::string& name, hid_t obj) {
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0) check(H5Ldelete(parent, name.c_str(), H5P_DEFAULT), "unlink");
  check(H5Olink(obj, parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT), "link");
}

std::vector<double> faces(const Axis& a) {
  std::vector<double> f(static_cast<std::size_t>(a.n()) + 1);
  for (int i = 0; i <= a.n(); ++i) f[static_cast<std::size_t>(i)] = a.face(i);
  return f;
}
std::vector<double> centres(const Axis& a) {
  std::vector<double> c(static_cast<std::size_t>(a.n()));
  for (int i = 0; i < a.n(); ++i) c[static_cast<std::size_t>(i)] = a.centre(i);
  return c;
}

// The shortest text that reads back as exactly v (std::to_chars): exact like %.17g, shorter,
// and some 20 times faster, which matters at one CSV row per model step.
void append_number(std::string& out, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  out.append(b, r.ptr);
}

void write_all(int fd, const std::string& text, const std::string& path) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    p += w;
    left -= static_cast<std::size_t>(w);
  }
}

// Copies every attribute of `src` onto `dst` (replacing those of the same name).
void copy_attributes(hid_t src, hid_t dst) {
  auto copy = [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
    const hid_t to = *static_cast<hid_t*>(data);
    const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) return -1;
    const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<unsigned char> buf(H5Tget_size(type) * static_cast<std::size_t>(std::max<hssize_t>(n, 1)));
    herr_t r = H5Aread(a, type, buf.data());
    if (r >= 0 && H5Aexists(to, name) > 0) r = H5Adelete(to, name);
    if (r >= 0) {
      const hid_t b = H5Acreate2(to, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
      r = b < 0 ? -1 : H5Awrite(b, type, buf.data());
      if (b >= 0) H5Aclose(b);
    }
    if (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0) H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf.data());
    H5Sclose(space);
    H5Tclose(type);
    H5Aclose(a);
    return r < 0 ? -1 : 0;
  };
  hid_t to = dst;
  check(H5Aiterate2(src, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, copy, &to), "attribute copy");
}

// Rows [start, start + count) of the 1D float64 dataset ds from or into v.
void write_rows(const Xfer& x, hid_t ds, hsize_t start, hsize_t count, const double* v) {
  H fspace(H5Dget_space(ds), H5Sclose, "dataspace");
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, nullptr, &count, nullptr), "select");
  H mspace(H5Screate_simple(1, &count, nullptr), H5Sclose, "dataspace");
  write_by_root(x, ds, H5T_NATIVE_DOUBLE, mspace, fspace, v, "time-series write");
}
void read_rows(hid_t ds, hsize_t start, hsize_t count, double* v) {
  H fspace(H5Dget_space(ds), H5Sclose, "dataspace");
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, nullptr, &count, nullptr), "select");
  H mspace(H5Screate_simple(1, &count, nullptr), H5Sclose, "dataspace");
  check(H5Dread(ds, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, v), "time-series read");
}

// An unlinked /timeseries group: one extendible float64 dataset per column, with unit,
// description and position, chunked by `capacity` rows. With a group `like`, each column first
// takes the first `like_rows` rows of like's column of its name (copied kCopyRows at a time) and
// the attributes like and its columns have (what write_attribute put there); then `rows` follow.
hid_t build_timeseries_group(const Xfer& x, hid_t file, const std::vector<Column>& columns, hsize_t capacity, hid_t like,
                             hsize_t like_rows, const std::vector<std::vector<double>>& rows) {
  H gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "property list");
  std::size_t names_size = 64;
  for (const auto& c : columns) names_size += c.name.size() + 8;
  check(H5Pset_local_heap_size_hint(gcpl, names_size), "heap size hint");
  const hid_t ts = check_id(H5Gcreate_anon(file, gcpl, H5P_DEFAULT), "group create");
  try {
    string_attribute(ts, "description",
                     "the time series: one extendible float64 dataset per column, all of the same length (one entry "
                     "per sample); attribute column = its position in the CSV copy");
    if (like >= 0) copy_attributes(like, ts);
    if (like < 0) like_rows = 0;
    const hsize_t add = rows.size(), n = like_rows + add, unlimited = H5S_UNLIMITED;
    std::vector<double> col(std::max<hsize_t>(add, std::min(like_rows, kCopyRows)));
    for (std::size_t c = 0; c < columns.size(); ++c) {
      H space(H5Screate_simple(1, &n, &unlimited), H5Sclose, "dataspace");
      H dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
      check(H5Pset_chunk(dcpl, 1, &capacity), "set chunk");
      // no fill values: every row within the extent is written, and a new chunk would otherwise
      // be zero-filled in a chunk-sized buffer and written twice
      check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "fill time");
      H ds(H5Dcreate2(ts, columns[c].name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
           "time-series dataset create");
      if (like >= 0) {
        H old(H5Dopen2(like, columns[c].name.c_str(), H5P_DEFAULT), H5Dclose, "dataset open");
        for (hsize_t r0 = 0; r0 < like_rows; r0 += kCopyRows) {
          const hsize_t m = std::min(kCopyRows, like_rows - r0);
          read_rows(old, r0, m, col.data());
          write_rows(x, ds, r0, m, col.data());
        }
      }
      for (std::size_t r = 0; r < rows.size(); ++r) col[r] = rows[r][c];
      if (add > 0) write_rows(x, ds, like_rows, add, col.data());
      i64_attribute(ds, "column", static_cast<long long>(c));
      describe(ds, columns[c].unit.empty() ? "unknown" : columns[c].unit,
               columns[c].description.empty() ? "time-series column " + columns[c].name : columns[c].description);
      if (like >= 0) {
        H old(H5Dopen2(like, columns[c].name.c_str(), H5P_DEFAULT), H5Dclose, "dataset open");
        copy_attributes(old, ds);
      }
    }
  } catch (...) {
    H5Gclose(ts);
    throw;
  }
  return ts;
}

// One line: line breaks and tabs become spaces.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return s;
}

// Units and descriptions of the snapshot fields the models write.
static_assert(kGeomF == 0 && kGeomB == 1 && kGeomX == 2, "the geometry label description lists the codes");
static_assert(kCellE == 0 && kCellS == 1 && kCellF == 2 && kCellX == 3, "the surface label description lists the codes");
std::pair<std::string, std::string> builtin_field_doc(const std::string& name) {
  const std::string geometry =
      "geometry label of the cell (codes): 0 = F (fluid cell, F_b >= 1/2), 1 = B (F_b < 1/2 with a face-neighbour "
      "F), 2 = X (other cells: inside the solid)";
  const std::string average = ", cell-centred: the mean of the cell's two faces";
  if (name == "p") return {"Pa", "pressure at the cell centre"};
  if (name == "u") return {"m/s", "velocity component along x" + average};
  if (name == "v") return {"m/s", "velocity component along y" + average};
  if (name == "w") return {"m/s", "velocity component along z" + average};
  if (name == "F_s") return {"1", "fluid (water) volume fraction of the cell, 0 <= F_s <= F_b (VOF)"};
  if (name == "F_b")
    return {"1", "open (non-solid) fraction of the cell volume: 1 in water or air, 0 inside the hull or the canal "
                 "walls, in between in cut cells"};
  if (name == "labels" || name == "geometry_labels") return {"1", geometry};
  if (name == "surface_labels")
    return {"1", "free-surface label of the cell (codes): 0 = E (empty), 1 = S (surface), 2 = F (full), 3 = X "
                 "(closed: F_b = 0)"};
  return {"unknown", "snapshot field " + name + " (no unit or description given by the writer)"};
}

}  // namespace

std::string step_name(long step) {
  char b[32];
  std::snprintf(b, sizeof b, "%06ld", step);
  return b;
}

template <class T>
void cell_centred_planes(const BasicField<T>& f, int k0, int k1, T* out) {
  const Grid& g = f.grid();
  const int nx = g.nx(), ny = g.ny();
  // (di, dj, dk): the offset of the cell's lower face in the face family (u(i) is the x-face i+1).
  const int di = f.where() == Where::FaceX ? 1 : 0, dj = f.where() == Where::FaceY ? 1 : 0,
            dk = f.where() == Where::FaceZ ? 1 : 0;
  const bool face = f.where() != Where::Cell;
#pragma omp parallel for
  for (int k = k0; k < k1; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t o = static_cast<std::size_t>(i) +
                              static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(k - k0));
        out[o] = face ? static_cast<T>(0.5 * (f(i - di, j - dj, k - dk) + f(i, j, k))) : f(i, j, k);
      }
}
template void cell_centred_planes(const Field&, int, int, double*);
template void cell_centred_planes(const LabelField&, int, int, std::uint8_t*);

std::vector<double> cell_centred(const Field& f) {
  std::vector<double> out(f.grid().cells());
  cell_centred_planes(f, 0, f.grid().nz(), out.data());
  return out;
}

RunOutput::RunOutput(const std::string& dir, const std::string& stem, const Grid& g)
    : g_(&g), local_(&g), t_end_(std::numeric_limits<double>::quiet_NaN()), opened_(std::chrono::steady_clock::now()),
      last_sample_write_(opened_) {
  open(dir, stem);
}

RunOutput::RunOutput(const std::string& dir, const std::string& stem, const Grid& whole, const Comm& comm)
    : g_(&whole), local_(&comm.grid()), comm_(&comm), parallel_(comm.size() > 1), root_(comm.rank() == 0),
      t_end_(std::numeric_limits<double>::quiet_NaN()), opened_(std::chrono::steady_clock::now()),
      last_sample_write_(opened_) {
  const Grid& l = comm.grid();
  if (l.ny() != whole.ny() || l.nz() != whole.nz() || comm.nx_global() != whole.nx() ||
      comm.x_offset() + l.nx() > whole.nx())
    throw std::invalid_argument("RunOutput: the rank's grid (" + l.describe() + " from x plane " +
                                std::to_string(comm.x_offset()) + ") is not a slab of the whole grid (" +
                                whole.describe() + ")");
#ifndef SIDELAUNCH_PARALLEL_HDF5
  if (parallel_)
    throw std::logic_error("RunOutput: a file shared by " + std::to_string(comm.size()) +
                           " ranks needs HDF5 built with MPI (an MPI build with libhdf5-openmpi-dev)");
#endif
  open(dir, stem);
}

template <class Fn>
void RunOutput::on_root(Fn&& fn, const char* what) const {
  if (comm_ != nullptr)
    comm_->on_root(std::forward<Fn>(fn), what);
  else
    fn();
}

Xfer RunOutput::xfer() const {
  return Xfer{parallel_, root_, parallel_ ? static_cast<hid_t>(dxpl_) : H5P_DEFAULT, comm_ != nullptr ? comm_->x_offset() : 0};
}

void RunOutput::open(const std::string& dir, const std::string& stem) {
  const Grid& g = *g_;
  const fs::path base = fs::path(dir) / stem;
  h5_ = base.string() + ".h5";
  xmf_ = base.string() + ".xmf";
  csv_ = base.string() + ".csv";
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) throw std::runtime_error("HDF5: the deflate filter is not available");
  on_root([&] {
    fs::create_directories(dir);
    // A run replaces the previous results of the same stem: exactly these names, nothing else.
    for (const char* suffix : {".h5", ".xmf", ".csv", ".events.csv", ".summary.csv", ".h5.tmp", ".xmf.tmp", ".csv.tmp",
                               ".summary.csv.tmp", ".h5.part", ".xmf.part", ".csv.part", ".events.csv.part"}) {
      const fs::path p = base.string() + suffix;
      std::error_code ec;
      const fs::file_status st = fs::symlink_status(p, ec);
      if (ec || !fs::exists(st)) continue;
      if (fs::is_directory(st)) throw std::runtime_error("cannot replace " + p.string() + ": it is a directory");
      if (!fs::remove(p, ec) && ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
    }
  }, "RunOutput: rank 0 could not prepare the output directory");
  // The file is built under a temporary name and renamed once its first state is on disk, so
  // <stem>.h5 never names a file that HDF5 cannot open. The handle stays valid across the rename.
  const std::string tmp = h5_ + ".tmp";
  H fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "property list");
#ifdef SIDELAUNCH_PARALLEL_HDF5
  if (parallel_) {
    check(H5Pset_fapl_mpio(fapl, comm_->mpi_comm(), MPI_INFO_NULL), "MPI-IO file access");
    // every process writes the file's metadata in one collective operation at a flush
    check(H5Pset_coll_metadata_write(fapl, true), "collective metadata writes");
    dxpl_ = check_id(H5Pcreate(H5P_DATASET_XFER), "property list");
    check(H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE), "collective transfers");
  }
#endif
#if H5_VERSION_GE(1, 10, 7)
  check(H5Pset_file_locking(fapl, 0, 1), "file locking off");
#endif
  // No raw-data chunk cache (HDF5 keeps 1 MiB per open dataset by default): the 3D fields are
  // written in whole chunks, which bypass it, and the time-series columns are opened, appended to
  // and closed once per batch. The cache held a column's last chunk (8 KiB) each from its write
  // to the next flush: 1 MB at the peak of a 40x100x40 run (heaptrack).
  check(H5Pset_cache(fapl, 0, 0, 0, 0.75), "chunk cache off");
  // An object's metadata leaves the cache when it is closed. Otherwise every dataset written
  // stays: a chunked dataset's B-tree node takes 17.7 KiB in memory (65 native keys sized for 32
  // dimensions) but counts as its 3 KiB on disk, so the cache (up to 32 MiB) keeps hundreds: a
  // run grew by 140 KiB per 8-field snapshot (the 3D draft test to 60 s, 121 snapshots: 58 MiB
  // at the peak for 99900 cells; 15 s of a 12825-cell grid with 61 snapshots: 34.3 -> 17.5 MiB).
  // The time-series columns, opened and closed once per batch, reread theirs from the file.
  // HDF5 built with MPI (an MPI build) does not offer it, not even for a serial file: its files
  // keep the metadata cache.
#ifndef H5_HAVE_PARALLEL
  check(H5Pset_evict_on_close(fapl, 1), "evict on close");
#endif
  // Symbol-table nodes of 128 entries instead of 8: /fields splits a node (a new allocation that
  // the flush references before it declares it, see the top of this file) every 64 snapshots
  // instead of every 4. Costs 5 KiB per group. The B-tree rank stays the default 16.
  H fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "property list");
  check(H5Pset_sym_k(fcpl, 16, 64), "symbol table node size");
  file_ = check_id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl, fapl), "file create");
  try {
    string_attribute(file_, "description",
                     "sidelaunch run output: /status (how far the run got and why it ended), /metadata, /case, "
                     "/grid, /fields/<step>, /timeseries, /events; every dataset has the attributes unit and "
                     "description");
    // /grid: face coordinates (what XDMF's VXVYVZ wants) and cell centres.
    {
      H grid(H5Gcreate2(file_, "grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
      const char* axis[3] = {"x", "y", "z"};
      const char* count[3] = {"nx", "ny", "nz"};
      for (int d = 0; d < 3; ++d) {
        const std::string a = axis[d];
        write_1d(xfer(), grid, a, faces(g.axis(d)), "m",
                 a + " coordinates of the " + count[d] + " + 1 cell faces (the XDMF VXVYVZ geometry)");
        write_1d(xfer(), grid, a + "_centre", centres(g.axis(d)), "m",
                 a + " coordinates of the " + count[d] + " cell centres");
        i64_attribute(grid, count[d], g.n(d));
      }
      string_attribute(grid, "layout", "datasets are (nz, ny, nx), x fastest; x, y, z are face coordinates");
    }
    {
      H gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "property list");
      check(H5Pset_local_heap_size_hint(gcpl, kFieldsHeapHint), "heap size hint");
      H fields(H5Gcreate2(file_, "fields", H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, "group create");
      string_attribute(fields, "description",
                       "one group per snapshot, named by its step (6 digits), attributes time [s] and step; "
                       "cell-centred (nz, ny, nx) datasets");
    }
    for (const char* name : {"metadata", "timeseries"})
      H(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
    {
      H status(H5Gcreate2(file_, "status", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
      string_attribute(status, "description",
                       "state of the run: running | completed | stopped (ended early by an event) | failed "
                       "(numerical failure or error) | interrupted (signal); a file still marked running after the "
                       "run's process is gone was killed at or after t_reached. reason: why the run ended");
      string_attribute(status, "units",
                       "t_reached, t_end: s (simulated time); wall_time_s: s (wall time since the output was opened)");
    }
    write_status_attributes();
    flush_file();
    on_root([&] { fs::rename(tmp, h5_); }, "RunOutput: rank 0 could not rename the new HDF5 file");
  } catch (...) {
    H5Fclose(file_);
    file_ = -1;
    if (dxpl_ >= 0) H5Pclose(static_cast<hid_t>(dxpl_));
    dxpl_ = -1;
    if (root_) {
      std::error_code ec;
      fs::remove(tmp, ec);
    }
    throw;
  }
}

RunOutput::~RunOutput() {
  if (closed_) return;
  // An exception is unwinding the run (close() was not reached): what was written stays under
  // the final names, marked failed unless the run already said how it ended.
  if (file_ >= 0) {
    try {
      write_pending_samples();
    } catch (...) {
    }
    try {
      if (state_ == "running") {
        state_ = "failed";
        reason_ = "aborted";
      }
      write_status_attributes();
      flush_file();
    } catch (...) {
    }
    H5Fclose(file_);
    file_ = -1;
  }
  if (dxpl_ >= 0) H5Pclose(static_cast<hid_t>(dxpl_));
  dxpl_ = -1;
  if (csv_fd_ >= 0) ::close(csv_fd_);
  csv_fd_ = -1;
}

void RunOutput::require_open(const char* what) const {
  if (closed_ || file_ < 0) throw std::logic_error(std::string("RunOutput: ") + what + " after close()");
}

void RunOutput::flush_file() { check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush"); }

void RunOutput::write_status_attributes() {
  H status(H5Gopen2(file_, "status", H5P_DEFAULT), H5Gclose, "group open");
  fixed_string_attribute(status, "state", state_, kStateCapacity);
  fixed_string_attribute(status, "reason", reason_, kReasonCapacity);
  f64_attribute(status, "t_reached", t_reached_);
  f64_attribute(status, "t_end", t_end_);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  if (parallel_) wall = comm_->broadcast(wall);  // every rank writes the same attribute value
  f64_attribute(status, "wall_time_s", wall);
}

void RunOutput::write_metadata(const std::vector<std::pair<std::string, std::string>>& kv) {
  require_open("write_metadata");
  for (const auto& [k, v] : kv) {
    auto it = std::find_if(metadata_.begin(), metadata_.end(), [&](const auto& e) { return e.first == k; });
    if (it != metadata_.end())
      it->second = v;
    else
      metadata_.emplace_back(k, v);
  }
  // A new group with every key, linked over the old one once it is on disk.
  H meta(H5Gcreate_anon(file_, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  for (const auto& [k, v] : metadata_) string_attribute(meta, k, v);
  publish("metadata", meta);
}

void RunOutput::write_case(const std::string& toml_text) {
  require_open("write_case");
  if (H5Lexists(file_, "case", H5P_DEFAULT) > 0) throw std::logic_error("RunOutput: write_case called twice");
  H type(string_type(toml_text.size()), H5Tclose, "string type");
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H ds(H5Dcreate_anon(file_, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "dataset create");
  write_by_root(xfer(), ds, type, H5S_ALL, H5S_ALL, toml_text.empty() ? " " : toml_text.c_str(), "case write");
  string_attribute(ds, "format", "TOML (sidelaunch case file, resolved)");
  describe(ds, "n/a", "the resolved case file (TOML text) this run was started with");
  publish("case", ds);
}

void RunOutput::set_timeseries_columns(const std::vector<std::string>& names) {
  std::vector<Column> cols;
  for (const auto& n : names) cols.push_back({n, "unknown", "time-series column " + n + " (no unit or description given by the writer)"});
  set_timeseries_columns(cols);
}

void RunOutput::set_timeseries_columns(const std::vector<Column>& columns) {
  require_open("set_timeseries_columns");
  if (!columns_.empty()) throw std::logic_error("RunOutput: time-series columns set twice");
  if (columns.empty()) throw std::invalid_argument("RunOutput: no time-series columns");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::string& n = columns[c].name;
    if (n.empty() || n == "." || n.find_first_of("/,\"\n") != std::string::npos)
      throw std::invalid_argument("RunOutput: time-series column name \"" + n + "\" is not a valid name");
    for (std::size_t d = 0; d < c; ++d)
      if (columns[d].name == n) throw std::invalid_argument("RunOutput: time-series column " + n + " given twice");
  }
  H ts(build_timeseries_group(xfer(), file_, columns, kSampleChunk, -1, 0, {}), H5Gclose, "time-series group");
  publish("timeseries", ts);
  columns_ = columns;
  t_column_ = -1;
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].name == "t") t_column_ = static_cast<int>(c);
  // The CSV appears under its final name with its header; rows are appended to the open file
  // (rank 0's).
  if (!root_) return;
  const std::string tmp = csv_ + ".tmp";
  csv_fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (csv_fd_ < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  std::string header;
  for (std::size_t c = 0; c < columns.size(); ++c) header += (c ? "," : "") + columns[c].name;
  header += "\n";
  write_all(csv_fd_, header, tmp);
  fs::rename(tmp, csv_);
}

void RunOutput::append_sample(const std::vector<double>& row) {
  if (columns_.empty()) throw std::logic_error("RunOutput: append_sample before set_timeseries_columns");
  if (row.size() != columns_.size())
    throw std::invalid_argument("RunOutput: sample has " + std::to_string(row.size()) + " values, expected " +
                                std::to_string(columns_.size()));
  require_open("append_sample");
  pending_.push_back(row);
  ++samples_;
  // Buffered: the hydrostatic model appends at every step, and a write with its flush costs far
  // more than a step. Reading the clock costs some 20 ns.
  bool due = pending_.size() >= kMaxPendingSamples ||
             std::chrono::duration<double>(std::chrono::steady_clock::now() - last_sample_write_).count() >=
                 kSampleWriteInterval_s;
  if (parallel_) due = comm_->broadcast(due ? 1 : 0) != 0;  // rank 0's clock decides for all (collective writes)
  if (due) {
    write_pending_samples();
    write_status_attributes();
    flush_file();
  }
}

void RunOutput::publish(const char* name, hid_t obj) {
  flush_file();
  link_replacing(file_, name, obj);
  flush_file();
}

void RunOutput::rebuild_timeseries(std::size_t rows_on_disk, const std::vector<std::vector<double>>& add,
                                   const std::function<void(hid_t)>& edit) {
  H ts(H5Gopen2(file_, "timeseries", H5P_DEFAULT), H5Gclose, "group open");
  H full(build_timeseries_group(xfer(), file_, columns_, sample_capacity(rows_on_disk + add.size()), ts, rows_on_disk, add),
         H5Gclose, "time-series group");
  if (edit) edit(full);
  // published while ts is open: closing the unlinked old group frees its space, which must not
  // be reused before the flush that stops referencing it
  publish("timeseries", full);
}

void RunOutput::write_pending_samples() {
  last_sample_write_ = std::chrono::steady_clock::now();
  if (pending_.empty()) return;
  const hsize_t add = pending_.size(), new_n = samples_, old_n = new_n - add;
  // The columns' one chunk holds sample_capacity(old_n) rows, allocated once old_n > 0. The first
  // batch would allocate the chunks, and a batch past the capacity would add one: written into
  // the columns on disk, the flush would put their references out before the end address that
  // covers them. Instead the group is rebuilt with the rows so far and the batch.
  if (old_n == 0 || new_n > sample_capacity(old_n)) {
    rebuild_timeseries(old_n, pending_, nullptr);
  } else {
    // within every column's one chunk: the chunk and the extents are rewritten in place
    H ts(H5Gopen2(file_, "timeseries", H5P_DEFAULT), H5Gclose, "group open");
    std::vector<double> col(pending_.size());
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      H ds(H5Dopen2(ts, columns_[c].name.c_str(), H5P_DEFAULT), H5Dclose, "dataset open");
      check(H5Dset_extent(ds, &new_n), "set extent");
      for (std::size_t r = 0; r < pending_.size(); ++r) col[r] = pending_[r][c];
      write_rows(xfer(), ds, old_n, add, col.data());
    }
  }
  if (t_column_ >= 0) t_reached_ = std::max(t_reached_, pending_.back()[static_cast<std::size_t>(t_column_)]);
  std::string text;
  text.reserve(pending_.size() * columns_.size() * 24);
  for (const auto& row : pending_) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) text += ',';
      append_number(text, row[c]);
    }
    text += '\n';
  }
  pending_.clear();
  if (csv_fd_ >= 0) write_all(csv_fd_, text, csv_);
}

void RunOutput::describe_field(const std::string& name, const std::string& unit, const std::string& description) {
  field_docs_[name] = {unit.empty() ? "unknown" : unit, description.empty() ? "snapshot field " + name : description};
}

void RunOutput::write_snapshot(const Snapshot& s) {
  require_open("write_snapshot");
  const Grid& g = *g_;
  const std::string name = step_name(s.step);
  H fields(H5Gopen2(file_, "fields", H5P_DEFAULT), H5Gclose, "group open");
  if (H5Lexists(fields, name.c_str(), H5P_DEFAULT) > 0)
    throw std::invalid_argument("RunOutput: snapshot of step " + std::to_string(s.step) + " written twice");
  // The samples so far, in a flush of their own, so that a kill inside the snapshot's flushes
  // leaves the rows before it on disk.
  if (!pending_.empty()) {
    write_pending_samples();
    flush_file();
  }
  auto doc = [&](const std::string& n) {
    const auto it = field_docs_.find(n);
    return it != field_docs_.end() ? it->second : builtin_field_doc(n);
  };
  SnapInfo info{s.step, s.t, {}, {}, false};
  {
    // The snapshot is built unlinked, flushed, then linked: a flushed /fields never names a
    // group whose datasets are not on disk.
    H grp(H5Gcreate_anon(file_, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "snapshot group create");
    f64_attribute(grp, "time", s.t);
    i64_attribute(grp, "step", static_cast<long long>(s.step));
    string_attribute(grp, "time_unit", "s");
    // a field of this process' cells: the whole grid, or the rank's slab (a face field's ghost
    // faces at the slab's west end exchanged, as cell_centred_planes averages them)
    auto check_grid = [&](const Grid& fg, const std::string& fname) {
      if (&fg != local_ && (fg.nx() != local_->nx() || fg.ny() != local_->ny() || fg.nz() != local_->nz()))
        throw std::invalid_argument("RunOutput: field " + fname + " is on another grid");
    };
    const int nxl = local_->nx();
    for (const auto& [fname, f] : s.fields) {
      check_grid(f->grid(), fname);
      const auto [unit, description] = doc(fname);
      write_3d(
          xfer(), grp, fname, g, nxl, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double),
          [&](int k0, int k1, void* buf) { cell_centred_planes(*f, k0, k1, static_cast<double*>(buf)); }, unit,
          description);
      info.names.push_back(fname);
    }
    for (const auto& [lname, l] : s.labels) {
      check_grid(l->grid(), lname);
      const auto [unit, description] = doc(lname);
      write_3d(
          xfer(), grp, lname, g, nxl, H5T_STD_U8LE, H5T_NATIVE_UINT8, 1,
          [&](int k0, int k1, void* buf) { cell_centred_planes(*l, k0, k1, static_cast<std::uint8_t*>(buf)); }, unit,
          description);
      info.u8_names.push_back(lname);
    }
    flush_file();
    check(H5Olink(grp, fields, name.c_str(), H5P_DEFAULT, H5P_DEFAULT), "snapshot link");
  }
  t_reached_ = std::max(t_reached_, s.t);
  write_status_attributes();
  flush_file();
  // Adopted snapshots with the same datasets list them in this run's order (the XDMF then reads
  // as an uninterrupted run's).
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  for (SnapInfo& a : snaps_)
    if (a.adopted && sorted(a.names) == sorted(info.names) && sorted(a.u8_names) == sorted(info.u8_names)) {
      a.names = info.names;
      a.u8_names = info.u8_names;
      a.adopted = false;
    }
  snaps_.push_back(std::move(info));
  write_xdmf();
}

namespace {
herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}
}  // namespace

void RunOutput::adopt_snapshots(const std::string& old_h5, std::size_t count) {
  require_open("adopt_snapshots");
  if (parallel_) throw std::logic_error("RunOutput: continuing a previous output is not supported across MPI ranks yet");
  if (!snaps_.empty()) throw std::logic_error("RunOutput: adopt_snapshots after a snapshot was written");
  if (count == 0) return;
  const hid_t oid = H5Fopen(old_h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (oid < 0) throw std::runtime_error(old_h5 + ": cannot open the previous output to continue it");
  H old(oid, H5Fclose, "file open");
  H ofields(H5Gopen2(old, "fields", H5P_DEFAULT), H5Gclose, "previous /fields open");
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Literate(ofields, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link_name, &names), "previous /fields list");
  std::sort(names.begin(), names.end());
  if (names.size() < count)
    throw std::runtime_error(old_h5 + ": has " + std::to_string(names.size()) + " snapshots, the checkpoint counts " +
                             std::to_string(count));
  H fields(H5Gopen2(file_, "fields", H5P_DEFAULT), H5Gclose, "group open");
  for (std::size_t n = 0; n < count; ++n) {
    const std::string& name = names[n];
    check(H5Ocopy(ofields, name.c_str(), fields, name.c_str(), H5P_DEFAULT, H5P_DEFAULT), "snapshot copy");
    H grp(H5Gopen2(fields, name.c_str(), H5P_DEFAULT), H5Gclose, "snapshot open");
    SnapInfo info{0, 0.0, {}, {}, true};
    {
      H a(H5Aopen(grp, "time", H5P_DEFAULT), H5Aclose, "attribute open");
      check(H5Aread(a, H5T_NATIVE_DOUBLE, &info.t), "attribute read");
      long long step = 0;
      H b(H5Aopen(grp, "step", H5P_DEFAULT), H5Aclose, "attribute open");
      check(H5Aread(b, H5T_NATIVE_LLONG, &step), "attribute read");
      info.step = static_cast<long>(step);
    }
    std::vector<std::string> ds;
    idx = 0;
    check(H5Literate(grp, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link_name, &ds), "snapshot list");
    for (const auto& d : ds) {
      H set(H5Dopen2(grp, d.c_str(), H5P_DEFAULT), H5Dclose, "dataset open");
      H type(H5Dget_type(set), H5Tclose, "dataset type");
      (H5Tget_class(type) == H5T_FLOAT ? info.names : info.u8_names).push_back(d);
    }
    t_reached_ = std::max(t_reached_, info.t);
    snaps_.push_back(std::move(info));
  }
  write_status_attributes();
  flush_file();
  write_xdmf();
}

void RunOutput::adopt_samples(const std::string& old_h5, std::size_t count) {
  require_open("adopt_samples");
  if (parallel_) throw std::logic_error("RunOutput: continuing a previous output is not supported across MPI ranks yet");
  if (samples_ != 0) throw std::logic_error("RunOutput: adopt_samples after a sample was appended");
  if (count == 0) return;
  const hid_t oid = H5Fopen(old_h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (oid < 0) throw std::runtime_error(old_h5 + ": cannot open the previous output to continue it");
  H old(oid, H5Fclose, "file open");
  H ots(H5Gopen2(old, "timeseries", H5P_DEFAULT), H5Gclose, "previous /timeseries open");
  std::vector<std::vector<double>> cols(columns_.size(), std::vector<double>(count));
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const std::string& name = columns_[c].name;
    if (H5Lexists(ots, name.c_str(), H5P_DEFAULT) <= 0)
      throw std::runtime_error(old_h5 + ": /timeseries/" + name + " is missing: the previous output is not this run's");
    H ds(H5Dopen2(ots, name.c_str(), H5P_DEFAULT), H5Dclose, "previous time-series open");
    H fspace(H5Dget_space(ds), H5Sclose, "dataspace");
    hsize_t n = 0;
    if (H5Sget_simple_extent_ndims(fspace) != 1 || H5Sget_simple_extent_dims(fspace, &n, nullptr) < 0 || n < count)
      throw std::runtime_error(old_h5 + ": /timeseries/" + name + " has " + std::to_string(n) +
                               " samples, the checkpoint counts " + std::to_string(count));
    read_rows(ds, 0, count, cols[c].data());
  }
  std::vector<double> row(columns_.size());
  for (std::size_t r = 0; r < count; ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) row[c] = cols[c][r];
    append_sample(row);
  }
}

void RunOutput::write_attribute(const std::string& object_path, const std::string& name, const std::string& text) {
  require_open("write_attribute");
  // /metadata is rebuilt from its key list by every write_metadata: an attribute put there
  // directly would be lost, so it joins the list.
  if (object_path == "/metadata" || object_path == "metadata" || object_path == "/metadata/") {
    write_metadata({{name, text}});
    return;
  }
  // Walk the path link by link, so that a missing object is an error message, not an HDF5 trace.
  std::string path;
  std::stringstream parts(object_path);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.empty()) continue;
    if (!path.empty()) {
      H parent(H5Oopen(file_, path.c_str(), H5P_DEFAULT), H5Oclose, "object open");
      if (H5Iget_type(parent) != H5I_GROUP)
        throw std::invalid_argument("RunOutput: " + object_path + ": " + path + " is not a group");
    }
    path += "/" + part;
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0)
      throw std::invalid_argument("RunOutput: no object " + object_path + " in the output (for attribute " + name + ")");
  }
  // An attribute can grow an object header on disk into a new block, a reference to new space
  // (see the top of this file): /status (the run's verdict), /timeseries and its columns get
  // theirs in a rebuilt copy, linked once flushed. (Other objects keep the window; the models
  // write to none.)
  if (path == "/status") {
    H old(H5Gopen2(file_, "status", H5P_DEFAULT), H5Gclose, "group open");
    H grp(H5Gcreate_anon(file_, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
    copy_attributes(old, grp);  // the fixed-size state, reason and times stay rewritable in place
    string_attribute(grp, name, text);
    publish("status", grp);
    return;
  }
  if (path == "/timeseries" || path.rfind("/timeseries/", 0) == 0) {
    write_pending_samples();
    const std::string rel = path == "/timeseries" ? "." : path.substr(std::string("/timeseries/").size());
    rebuild_timeseries(samples_, {}, [&](hid_t full) {
      H obj(H5Oopen(full, rel.c_str(), H5P_DEFAULT), H5Oclose, "object open");
      string_attribute(obj, name, text);
    });
    return;
  }
  H obj(H5Oopen(file_, path.empty() ? "/" : path.c_str(), H5P_DEFAULT), H5Oclose, "object open");
  string_attribute(obj, name, text);
  flush_file();
}

void RunOutput::write_events(const std::vector<EventRow>& events) {
  require_open("write_events");
  std::vector<double> t, value;
  std::vector<std::string> kind, description;
  for (const auto& e : events) {
    t.push_back(e.t);
    value.push_back(e.value);
    kind.push_back(e.kind);
    description.push_back(one_line(e.description));
  }
  H grp(H5Gcreate_anon(file_, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  string_attribute(grp, "description", "the events of the run, one entry per event in time order");
  write_1d(xfer(), grp, "t", t, "s", "time of the event");
  write_strings(xfer(), grp, "kind", kind, "n/a", "kind of the event (a short keyword)");
  write_1d(xfer(), grp, "value", value, "see description", "a value of the event; its meaning and unit are stated in the event's description");
  write_strings(xfer(), grp, "description", description, "n/a", "what happened, in one line");
  publish("events", grp);
}

void RunOutput::set_t_end(double t_end) {
  require_open("set_t_end");
  t_end_ = t_end;
  write_status_attributes();
  flush_file();
}

void RunOutput::set_status(const std::string& state, double t_reached, const std::string& reason) {
  require_open("set_status");
  if (std::find(std::begin(kStates), std::end(kStates), state) == std::end(kStates))
    throw std::invalid_argument("RunOutput: unknown run state \"" + state +
                                "\" (running, completed, stopped, failed, interrupted)");
  write_pending_samples();
  state_ = state;
  if (t_reached >= 0.0) t_reached_ = t_reached;  // < 0 or NaN: not known, keep the last recorded
  reason_ = one_line(reason);
  write_status_attributes();
  flush_file();
}

std::string xdmf_text(const Grid& g, const std::string& h5_name, const std::vector<std::pair<long, double>>& steps_times,
                      const std::vector<std::vector<std::string>>& f64_names,
                      const std::vector<std::vector<std::string>>& u8_names) {
  std::ostringstream o;
  o.precision(17);
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  o << "    <Grid Name=\"sidelaunch\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t s = 0; s < steps_times.size(); ++s) {
    const std::string step = step_name(steps_times[s].first);
    o << "      <Grid Name=\"step_" << step << "\" GridType=\"Uniform\">\n";
    o << "        <Time Value=\"" << steps_times[s].second << "\"/>\n";
    o << "        <Topology TopologyType=\"3DRectMesh\" Dimensions=\"" << nz + 1 << " " << ny + 1 << " " << nx + 1 << "\"/>\n";
    o << "        <Geometry GeometryType=\"VXVYVZ\">\n";
    const int n[3] = {nx, ny, nz};
    const char* axes[3] = {"x", "y", "z"};
    for (int d = 0; d < 3; ++d)
      o << "          <DataItem Dimensions=\"" << n[d] + 1 << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << h5_name << ":/grid/" << axes[d] << "</DataItem>\n";
    o << "        </Geometry>\n";
    auto attr = [&](const std::string& name, const char* type, int prec) {
      o << "        <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
      o << "          <DataItem Dimensions=\"" << nz << " " << ny << " " << nx << "\" NumberType=\"" << type
        << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << h5_name << ":/fields/" << step << "/" << name
        << "</DataItem>\n";
      o << "        </Attribute>\n";
    };
    for (const auto& name : f64_names[s]) attr(name, "Float", 8);
    for (const auto& name : u8_names[s]) attr(name, "UChar", 1);
    o << "      </Grid>\n";
  }
  o << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return o.str();
}

void RunOutput::write_xdmf() const {
  if (snaps_.empty() || !root_) return;  // an XDMF without a time step makes ParaView crash; rank 0 writes it
  std::vector<std::pair<long, double>> st;
  std::vector<std::vector<std::string>> f64, u8;
  for (const auto& s : snaps_) {
    st.emplace_back(s.step, s.t);
    f64.push_back(s.names);
    u8.push_back(s.u8_names);
  }
  // Written beside and renamed over the old one: a reader sees the previous or the new XDMF.
  const std::string tmp = xmf_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << xdmf_text(*g_, fs::path(h5_).filename().string(), st, f64, u8);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, xmf_);
}

void RunOutput::close() {
  if (closed_) return;
  require_open("close");
  write_pending_samples();
  if (state_ == "running") state_ = "completed";
  write_status_attributes();
  flush_file();
  write_xdmf();
  const herr_t r = H5Fclose(file_);
  file_ = -1;
  if (dxpl_ >= 0) H5Pclose(static_cast<hid_t>(dxpl_));
  dxpl_ = -1;
  if (csv_fd_ >= 0) ::close(csv_fd_);
  csv_fd_ = -1;
  closed_ = true;
  check(r, "file close");
}

}  // namespace sl::io
