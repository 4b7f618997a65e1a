// Checkpoint files (io/checkpoint.hpp).
#include "io/checkpoint.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace sl::io {

namespace {

// The format's version is the magic's last word: raise it whenever what a model or the run loop
// saves changes (2: the run loop keeps the time-series rows' count and only the rows not yet in
// the output, b90a687; the launch its running extrema), so that a checkpoint of another version
// is refused by name instead of failing on a state of the wrong size.
constexpr const char* kMagicPrefix = "sidelaunch checkpoint ";
constexpr int kFormat = 2;
const std::string kMagic = kMagicPrefix + std::to_string(kFormat);

struct Handle {
  hid_t id;
  herr_t (*closer)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), closer(c) {
    if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  ~Handle() {
    if (id >= 0) closer(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id; }
};

void check(herr_t r, const std::string& what) {
  if (r < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

template <class T>
void write_1d(hid_t group, const std::string& name, const std::vector<T>& v, hid_t file_type, hid_t mem_type) {
  const hsize_t n = v.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace " + name);
  Handle d(H5Dcreate2(group, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
           "dataset create " + name);
  if (n > 0) check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "dataset write " + name);
}

template <class T>
std::vector<T> read_1d(hid_t group, const std::string& name, hid_t mem_type) {
  Handle d(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "dataset open " + name);
  Handle space(H5Dget_space(d), H5Sclose, "dataspace " + name);
  if (H5Sget_simple_extent_ndims(space) != 1) throw std::runtime_error("checkpoint: " + name + " is not 1D");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<T> v(n);
  if (n > 0) check(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "dataset read " + name);
  return v;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

std::vector<std::string> names(hid_t group) {
  std::vector<std::string> out;
  hsize_t idx = 0;
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_name, &out), "group iterate");
  return out;
}

}  // namespace

void write_checkpoint(const std::string& path, const Archive& a) {
  const std::string tmp = path + ".tmp";
  try {
    {
      Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create " + tmp);
      {
        const std::string& m = kMagic;
        write_1d(f, "magic", std::vector<std::uint8_t>(m.begin(), m.end()), H5T_STD_U8LE, H5T_NATIVE_UINT8);
      }
      Handle gn(H5Gcreate2(f, "num", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group num");
      for (const auto& [k, v] : a.num) write_1d(gn, k, v, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
      Handle gi(H5Gcreate2(f, "ints", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group ints");
      for (const auto& [k, v] : a.ints) write_1d(gi, k, v, H5T_STD_I64LE, H5T_NATIVE_INT64);
      Handle gb(H5Gcreate2(f, "bytes", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group bytes");
      for (const auto& [k, v] : a.bytes) write_1d(gb, k, v, H5T_STD_U8LE, H5T_NATIVE_UINT8);
      Handle gt(H5Gcreate2(f, "text", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group text");
      for (const auto& [k, v] : a.text)
        write_1d(gt, k, std::vector<std::uint8_t>(v.begin(), v.end()), H5T_STD_U8LE, H5T_NATIVE_UINT8);
      check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush " + tmp);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

Archive read_checkpoint(const std::string& path) {
  Archive a;
  const hid_t fid = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fid < 0) throw std::runtime_error(path + ": cannot open the checkpoint (HDF5)");
  Handle f(fid, H5Fclose, "open " + path);
  std::string magic;
  try {
    const std::vector<std::uint8_t> m = read_1d<std::uint8_t>(f, "magic", H5T_NATIVE_UINT8);
    magic.assign(m.begin(), m.end());
  } catch (const std::exception&) {
    throw std::runtime_error(path + ": not a sidelaunch checkpoint (no /magic)");
  }
  if (magic.rfind(kMagicPrefix, 0) != 0) throw std::runtime_error(path + ": not a sidelaunch checkpoint");
  if (magic != kMagic)
    throw std::runtime_error(path + ": a checkpoint of format " + magic.substr(std::string(kMagicPrefix).size()) +
                             ", written by another sidelaunch version; this one reads format " +
                             std::to_string(kFormat) + ": restart it with the version that wrote it, or run the case again");
  Handle gn(H5Gopen2(f, "num", H5P_DEFAULT), H5Gclose, "group num");
  for (const auto& k : names(gn)) a.num[k] = read_1d<double>(gn, k, H5T_NATIVE_DOUBLE);
  Handle gi(H5Gopen2(f, "ints", H5P_DEFAULT), H5Gclose, "group ints");
  for (const auto& k : names(gi)) a.ints[k] = read_1d<std::int64_t>(gi, k, H5T_NATIVE_INT64);
  Handle gb(H5Gopen2(f, "bytes", H5P_DEFAULT), H5Gclose, "group bytes");
  for (const auto& k : names(gb)) a.bytes[k] = read_1d<std::uint8_t>(gb, k, H5T_NATIVE_UINT8);
  Handle gt(H5Gopen2(f, "text", H5P_DEFAULT), H5Gclose, "group text");
  for (const auto& k : names(gt)) {
    const std::vector<std::uint8_t> b = read_1d<std::uint8_t>(gt, k, H5T_NATIVE_UINT8);
    a.text[k] = std::string(b.begin(), b.end());
  }
  return a;
}

}  // namespace sl::io
