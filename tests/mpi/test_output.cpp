// The run output across MPI ranks (io/h5_output.hpp): one HDF5 file written collectively, each
// rank its hyperslab of x planes, holds the same datasets, attributes and values as the serial
// writer's file of the whole grid; the XDMF sidecar and the CSV are the same text. The files stay
// in mpi_output/np<N>/ for the ParaView check (Mpi.ParallelOutputOpensInParaView).
#include "io/h5_output.hpp"
#include "tests/mpi/slabs.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

namespace sl::mpitest {
namespace {

namespace fs = std::filesystem;

// The values of a dataset or attribute as text: numbers with 17 digits, strings as their text
// (variable- or fixed-length alike).
std::string values_text(hid_t type, hid_t space, const std::function<herr_t(hid_t, void*)>& read) {
  const hssize_t n = std::max<hssize_t>(H5Sget_simple_extent_npoints(space), 1);
  std::ostringstream o;
  o.precision(17);
  const H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
    std::vector<double> v(static_cast<std::size_t>(n));
    if (read(H5T_NATIVE_DOUBLE, v.data()) < 0) return "<read failed>";
    for (double x : v) o << x << ' ';
  } else if (cls == H5T_STRING && H5Tis_variable_str(type) > 0) {
    std::vector<char*> v(static_cast<std::size_t>(n), nullptr);
    const hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(type));
    if (read(mt, v.data()) < 0) return "<read failed>";
    for (char* c : v) o << '"' << (c ? c : "") << "\" ";
    H5Dvlen_reclaim(mt, space, H5P_DEFAULT, v.data());
    H5Tclose(mt);
  } else if (cls == H5T_STRING) {
    const std::size_t size = H5Tget_size(type);
    std::vector<char> v(size * static_cast<std::size_t>(n));
    if (read(type, v.data()) < 0) return "<read failed>";
    for (hssize_t i = 0; i < n; ++i) {
      std::string t(v.data() + static_cast<std::size_t>(i) * size, size);
      t.erase(t.find_last_not_of('\0') + 1);
      o << '"' << t << "\" ";
    }
  } else {
    o << "<type class " << static_cast<int>(cls) << ">";
  }
  return o.str();
}

std::string dims_text(hid_t space) {
  hsize_t d[8] = {};
  const int r = H5Sget_simple_extent_ndims(space);
  H5Sget_simple_extent_dims(space, d, nullptr);
  std::string s = "(";
  for (int i = 0; i < r; ++i) s += std::to_string(d[i]) + (i + 1 < r ? "," : "");
  return s + ")";
}

using Dump = std::map<std::string, std::string>;

// Every object of the file (path -> kind and dimensions), every dataset's values and every
// attribute's (path@name -> value); /status' wall time, which no two runs share, left out.
Dump dump(const std::string& path) {
  Dump out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    out["<open>"] = "cannot open " + path;
    return out;
  }
  struct Ctx {
    Dump* out;
  } ctx{&out};
  auto visit = [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    Dump& d = *static_cast<Ctx*>(data)->out;
    const std::string p = std::string("/") + (std::string(name) == "." ? "" : name);
    const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
    if (info->type == H5O_TYPE_DATASET) {
      const hid_t type = H5Dget_type(obj), space = H5Dget_space(obj);
      d[p] = "dataset " + dims_text(space) + " " +
             values_text(type, space, [&](hid_t mt, void* buf) { return H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
      H5Sclose(space);
      H5Tclose(type);
    } else {
      d[p] = "group";
    }
    auto attr = [](hid_t loc, const char* an, const H5A_info_t*, void* dd) -> herr_t {
      auto* pair = static_cast<std::pair<Dump*, std::string>*>(dd);
      if (pair->second == "/status" && std::string(an) == "wall_time_s") return 0;
      const hid_t a = H5Aopen(loc, an, H5P_DEFAULT);
      const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
      (*pair->first)[pair->second + "@" + an] =
          dims_text(space) + " " + values_text(type, space, [&](hid_t mt, void* buf) { return H5Aread(a, mt, buf); });
      H5Sclose(space);
      H5Tclose(type);
      H5Aclose(a);
      return 0;
    };
    std::pair<Dump*, std::string> pd{&d, p == "/" ? "/" : p};
    H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr, attr, &pd);
    H5Oclose(obj);
    return 0;
  };
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &ctx);
  H5Fclose(f);
  return out;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The same calls on a writer: metadata, case, columns, samples, two snapshots, events, an
// attribute, the status, close.
void write_run(io::RunOutput& out, const Field& p, const Field& u, const LabelField& labels) {
  out.write_metadata({{"version", "test"}, {"grid", "13 x 6 x 5"}});
  out.write_case("[run]\nmodel = \"coupled\"\n");
  out.set_t_end(1.0);
  out.set_timeseries_columns({{"t", "s", "time"}, {"y_G", "m", "sway of G"}});
  for (int n = 0; n < 5; ++n) out.append_sample({0.1 * n, std::sin(0.1 * n)});
  io::Snapshot a;
  a.step = 0;
  a.t = 0.0;
  a.fields = {{"p", &p}, {"u", &u}};
  a.labels = {{"surface_labels", &labels}};
  out.write_snapshot(a);
  for (int n = 5; n < 9; ++n) out.append_sample({0.1 * n, std::sin(0.1 * n)});
  io::Snapshot b = a;
  b.step = 7;
  b.t = 0.8;
  out.write_snapshot(b);
  out.write_events({{0.51, "phase", 2.0, "contact lost: free motion"}, {0.8, "quay_contact", 0.01, "the chine struck the quay"}});
  out.write_attribute("/timeseries/y_G", "sign", "positive away from the quay");
  out.set_status("stopped", 0.85, "a quay contact ended the run");
  out.close();
}

TEST(MpiOutput, ParallelFileHoldsTheSerialFilesDatasetsAndValues) {
  const Grid whole(Axis::stretched(13, 0.0, 2.6, 1.05), Axis::uniform(6, -0.5, 0.7), Axis::stretched(5, -0.4, 0.1, 0.9));
  Slabs s{Grid(whole)};
  const fs::path dir = fs::current_path() / "mpi_output" / ("np" + std::to_string(world_size()));
  // the same values from the global index, ghosts included (the face average reads face -1)
  auto fill = [](const Grid& g, int x0, Field& p, Field& u, LabelField& l) {
    for (int k = -1; k <= g.nz(); ++k)
      for (int j = -1; j <= g.ny(); ++j)
        for (int i = -1; i <= g.nx(); ++i) {
          p(i, j, k) = 1e5 * hashed(i + x0, j, k, 21);
          u(i, j, k) = hashed(i + x0, j, k, 22) - 0.5;
          l(i, j, k) = static_cast<std::uint8_t>(4.0 * hashed(i + x0, j, k, 23));
        }
  };
  Field pw(s.whole, Where::Cell, "p"), uw(s.whole, Where::FaceX, "u"), pl(s.local, Where::Cell, "p"),
      ul(s.local, Where::FaceX, "u");
  LabelField lw(s.whole, Where::Cell, "l", 0), ll(s.local, Where::Cell, "l", 0);
  fill(s.whole, 0, pw, uw, lw);
  fill(s.local, s.x0(), pl, ul, ll);
  if (world_rank() == 0) {
    fs::remove_all(dir);
    io::RunOutput serial((dir / "serial").string(), "run", s.whole);
    write_run(serial, pw, uw, lw);
  }
  {
    io::RunOutput shared((dir / "shared").string(), "run", s.whole, s.comm);
    write_run(shared, pl, ul, ll);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() != 0) return;
  const Dump a = dump((dir / "serial" / "run.h5").string()), b = dump((dir / "shared" / "run.h5").string());
  EXPECT_GT(a.size(), 40u);  // groups, datasets and their attributes
  int differ = 0;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      if (++differ <= 5) ADD_FAILURE() << key << " is missing from the parallel file";
    } else if (it->second != value && ++differ <= 5) {
      ADD_FAILURE() << key << " differs:\n  serial   " << value.substr(0, 300) << "\n  parallel " << it->second.substr(0, 300);
    }
  }
  for (const auto& [key, value] : b)
    if (a.find(key) == a.end() && ++differ <= 5) ADD_FAILURE() << key << " is only in the parallel file";
  EXPECT_EQ(differ, 0);
  EXPECT_NE(a.at("/fields/000007/u").find("dataset (5,6,13)"), std::string::npos) << a.at("/fields/000007/u").substr(0, 80);
  EXPECT_EQ(file_text(dir / "shared" / "run.xmf"), file_text(dir / "serial" / "run.xmf"));
  EXPECT_EQ(file_text(dir / "shared" / "run.csv"), file_text(dir / "serial" / "run.csv"));
  std::printf("parallel output on %d ranks: %zu objects and attributes the same as the serial file's\n", world_size(),
              a.size());
}

}  // namespace
}  // namespace sl::mpitest
