// HDF5 (C API) run output: grid face coordinates, cell-centred fields (face velocities averaged,
// chunked + shuffle + deflate), metadata and case text as strings, an extendible time series;
// the XDMF sidecar (3DRectMesh + VXVYVZ) and the CSV copy; .part files renamed at close.
#include "io/h5_output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace sl::io {

namespace {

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

hid_t string_type(std::size_t n) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(n, 1));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  H type(string_type(value.size()), H5Tclose, "string type");
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute create");
  check(H5Awrite(attr, type, value.empty() ? " " : value.c_str()), "attribute write");
}

template <class T>
void scalar_attribute(hid_t obj, const std::string& name, hid_t mem_type, T value) {
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H attr(H5Acreate2(obj, name.c_str(), mem_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute create");
  check(H5Awrite(attr, mem_type, &value), "attribute write");
}

void write_1d(hid_t loc, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  H space(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  H ds(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
       "dataset create");
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "dataset write");
}

// A 3D (nz, ny, nx) dataset, chunked and compressed.
void write_3d(hid_t loc, const std::string& name, const Grid& g, hid_t file_type, hid_t mem_type, const void* data) {
  const hsize_t dims[3] = {static_cast<hsize_t>(g.nz()), static_cast<hsize_t>(g.ny()), static_cast<hsize_t>(g.nx())};
  // Chunks of at most 32 x 32 x 64 cells (64 KiB of doubles at most per 32^2 slab row... ~0.5 MiB).
  const hsize_t chunk[3] = {std::min<hsize_t>(dims[0], 32), std::min<hsize_t>(dims[1], 32), std::min<hsize_t>(dims[2], 64)};
  H space(H5Screate_simple(3, dims, nullptr), H5Sclose, "dataspace");
  H dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
  check(H5Pset_chunk(dcpl, 3, chunk), "set chunk");
  check(H5Pset_shuffle(dcpl), "set shuffle");
  check(H5Pset_deflate(dcpl, 4), "set deflate");
  H ds(H5Dcreate2(loc, name.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, "dataset create");
  check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "dataset write");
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

std::string csv_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::string step_name(long step) {
  char b[32];
  std::snprintf(b, sizeof b, "%06ld", step);
  return b;
}

std::vector<double> cell_centred(const Field& f) {
  const Grid& g = f.grid();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  std::vector<double> out(g.cells());
  // (di, dj, dk): the offset of the cell's lower face in the face family (u(i) is the x-face i+1).
  const int di = f.where() == Where::FaceX ? 1 : 0, dj = f.where() == Where::FaceY ? 1 : 0,
            dk = f.where() == Where::FaceZ ? 1 : 0;
  const bool face = f.where() != Where::Cell;
#pragma omp parallel for
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t o = static_cast<std::size_t>(i) +
                              static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(k));
        out[o] = face ? 0.5 * (f(i - di, j - dj, k - dk) + f(i, j, k)) : f(i, j, k);
      }
  return out;
}

RunOutput::RunOutput(const std::string& dir, const std::string& stem, const Grid& g) : g_(&g) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const fs::path base = fs::path(dir) / stem;
  h5_ = base.string() + ".h5";
  xmf_ = base.string() + ".xmf";
  csv_ = base.string() + ".csv";
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) throw std::runtime_error("HDF5: the deflate filter is not available");
  file_ = check_id(H5Fcreate((h5_ + ".part").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file create");
  // /grid: face coordinates (what XDMF's VXVYVZ wants) and cell centres.
  H grid(H5Gcreate2(file_, "grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  write_1d(grid, "x", faces(g.x()));
  write_1d(grid, "y", faces(g.y()));
  write_1d(grid, "z", faces(g.z()));
  write_1d(grid, "x_centre", centres(g.x()));
  write_1d(grid, "y_centre", centres(g.y()));
  write_1d(grid, "z_centre", centres(g.z()));
  scalar_attribute<long long>(grid, "nx", H5T_NATIVE_LLONG, g.nx());
  scalar_attribute<long long>(grid, "ny", H5T_NATIVE_LLONG, g.ny());
  scalar_attribute<long long>(grid, "nz", H5T_NATIVE_LLONG, g.nz());
  string_attribute(grid, "layout", "datasets are (nz, ny, nx), x fastest; x, y, z are face coordinates");
  H fields(H5Gcreate2(file_, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  H meta(H5Gcreate2(file_, "metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  H ts(H5Gcreate2(file_, "timeseries", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group create");
  csv_out_.open(csv_ + ".part", std::ios::trunc);
  if (!csv_out_) throw std::runtime_error("cannot write " + csv_ + ".part");
}

RunOutput::~RunOutput() {
  if (!closed_ && file_ >= 0) {
    H5Fclose(file_);  // abort: leave the .part files, do not touch the final names
    file_ = -1;
  }
}

void RunOutput::write_metadata(const std::vector<std::pair<std::string, std::string>>& kv) {
  H meta(H5Gopen2(file_, "metadata", H5P_DEFAULT), H5Gclose, "group open");
  for (const auto& [k, v] : kv) string_attribute(meta, k, v);
}

void RunOutput::write_case(const std::string& toml_text) {
  H type(string_type(toml_text.size()), H5Tclose, "string type");
  H space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  H ds(H5Dcreate2(file_, "case", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "dataset create");
  check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, toml_text.empty() ? " " : toml_text.c_str()), "case write");
  string_attribute(ds, "format", "TOML (sidelaunch case file, resolved)");
}

void RunOutput::set_timeseries_columns(const std::vector<std::string>& names) {
  if (!columns_.empty()) throw std::logic_error("RunOutput: time-series columns set twice");
  if (names.empty()) throw std::invalid_argument("RunOutput: no time-series columns");
  columns_ = names;
  H ts(H5Gopen2(file_, "timeseries", H5P_DEFAULT), H5Gclose, "group open");
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
  for (std::size_t c = 0; c < names.size(); ++c) {
    H space(H5Screate_simple(1, &zero, &unlimited), H5Sclose, "dataspace");
    H dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
    check(H5Pset_chunk(dcpl, 1, &chunk), "set chunk");
    check(H5Pset_deflate(dcpl, 4), "set deflate");
    H ds(H5Dcreate2(ts, names[c].c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
         "time-series dataset create");
    scalar_attribute<long long>(ds, "column", H5T_NATIVE_LLONG, static_cast<long long>(c));
    csv_out_ << (c ? "," : "") << names[c];
  }
  csv_out_ << "\n";
}

void RunOutput::append_sample(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::invalid_argument("RunOutput: sample has " + std::to_string(row.size()) + " values, expected " +
                                std::to_string(columns_.size()));
  for (std::size_t c = 0; c < row.size(); ++c) csv_out_ << (c ? "," : "") << csv_number(row[c]);
  csv_out_ << "\n";
  pending_.push_back(row);
  ++samples_;
  if (pending_.size() >= 1024) flush_timeseries();
}

void RunOutput::flush_timeseries() {
  if (pending_.empty()) return;
  H ts(H5Gopen2(file_, "timeseries", H5P_DEFAULT), H5Gclose, "group open");
  const hsize_t old_n = samples_ - pending_.size(), add = pending_.size(), new_n = samples_;
  std::vector<double> col(pending_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    H ds(H5Dopen2(ts, columns_[c].c_str(), H5P_DEFAULT), H5Dclose, "dataset open");
    check(H5Dset_extent(ds, &new_n), "set extent");
    H fspace(H5Dget_space(ds), H5Sclose, "dataspace");
    check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &old_n, nullptr, &add, nullptr), "select");
    H mspace(H5Screate_simple(1, &add, nullptr), H5Sclose, "dataspace");
    for (std::size_t r = 0; r < pending_.size(); ++r) col[r] = pending_[r][c];
    check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, col.data()), "time-series write");
  }
  pending_.clear();
  csv_out_.flush();
}

void RunOutput::write_snapshot(const Snapshot& s) {
  const Grid& g = *g_;
  H fields(H5Gopen2(file_, "fields", H5P_DEFAULT), H5Gclose, "group open");
  H grp(H5Gcreate2(fields, step_name(s.step).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
        "snapshot group create (a step written twice?)");
  scalar_attribute<double>(grp, "time", H5T_NATIVE_DOUBLE, s.t);
  scalar_attribute<long long>(grp, "step", H5T_NATIVE_LLONG, static_cast<long long>(s.step));
  SnapInfo info{s.step, s.t, {}, {}};
  for (const auto& [name, f] : s.fields) {
    if (&f->grid() != g_ && f->grid().cells() != g.cells())
      throw std::invalid_argument("RunOutput: field " + name + " is on another grid");
    const std::vector<double> c = cell_centred(*f);
    write_3d(grp, name, g, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, c.data());
    info.names.push_back(name);
  }
  for (const auto& [name, l] : s.labels) {
    std::vector<std::uint8_t> c(g.cells());
    const int nx = g.nx(), ny = g.ny(), nz = g.nz();
#pragma omp parallel for
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          c[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(k))] =
              (*l)(i, j, k);
    write_3d(grp, name, g, H5T_STD_U8LE, H5T_NATIVE_UINT8, c.data());
    info.u8_names.push_back(name);
  }
  snaps_.push_back(std::move(info));
  flush_timeseries();
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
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

void RunOutput::write_xdmf(const std::string& path) const {
  std::vector<std::pair<long, double>> st;
  std::vector<std::vector<std::string>> f64, u8;
  for (const auto& s : snaps_) {
    st.emplace_back(s.step, s.t);
    f64.push_back(s.names);
    u8.push_back(s.u8_names);
  }
  std::ofstream out(path, std::ios::trunc);
  out << xdmf_text(*g_, std::filesystem::path(h5_).filename().string(), st, f64, u8);
  if (!out) throw std::runtime_error("cannot write " + path);
}

void RunOutput::close() {
  if (closed_) return;
  namespace fs = std::filesystem;
  flush_timeseries();
  check(H5Fclose(file_), "file close");
  file_ = -1;
  csv_out_.close();
  write_xdmf(xmf_ + ".part");
  // Rename onto the final names (atomic on POSIX); the HDF5 file last, since it is the record.
  fs::rename(csv_ + ".part", csv_);
  fs::rename(xmf_ + ".part", xmf_);
  fs::rename(h5_ + ".part", h5_);
  closed_ = true;
}

}  // namespace sl::io
