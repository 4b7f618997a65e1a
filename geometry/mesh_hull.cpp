// Triangle-mesh hulls: STL input, the checks of a closed solid, and the exact convex decomposition
// by a solid BSP tree (geometry/mesh_hull.hpp).
#include "geometry/mesh_hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace sl::geo {

double TriMesh::volume() const {
  double v6 = 0.0;
  for (const auto& tr : t) v6 += v[static_cast<std::size_t>(tr[0])].dot(v[static_cast<std::size_t>(tr[1])].cross(v[static_cast<std::size_t>(tr[2])]));
  return v6 / 6.0;
}

Aabb TriMesh::bounds() const {
  Aabb b;
  for (const Vec3& p : v) b.expand(p);
  return b;
}

// ---------------------------------------------------------------------------------------- STL I/O

namespace {

struct Welder {
  std::map<std::array<double, 3>, int> id;
  TriMesh* m;
  int add(const Vec3& p) {
    const std::array<double, 3> k{p.x(), p.y(), p.z()};
    const auto [it, fresh] = id.try_emplace(k, static_cast<int>(m->v.size()));
    if (fresh) m->v.push_back(p);
    return it->second;
  }
};

void add_triangle(TriMesh& m, Welder& w, const std::array<Vec3, 3>& p, int index) {
  m.t.push_back({w.add(p[0]), w.add(p[1]), w.add(p[2])});
  m.stl_index.push_back(index);
}

}  // namespace

TriMesh read_stl(const std::string& path, double scale) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the STL file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  if (size > 0) in.read(data.data(), size);
  if (!in) throw std::runtime_error(path + ": cannot read the STL file");
  TriMesh m;
  Welder w{{}, &m};
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  // Binary: 80-byte header, uint32 count, 50 bytes per triangle; its size decides (an ASCII file
  // starts with "solid" too, but some binary exporters write that into the header).
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * n) {
      for (std::uint32_t k = 0; k < n; ++k) {
        std::array<Vec3, 3> p;
        for (int c = 0; c < 3; ++c) {
          float f[3];
          std::memcpy(f, data.data() + 84 + 50ull * k + 12 + 12 * c, 12);
          p[static_cast<std::size_t>(c)] = scale * Vec3(f[0], f[1], f[2]);
          if (!p[static_cast<std::size_t>(c)].allFinite()) fail("triangle " + std::to_string(k) + " has a non-finite vertex");
        }
        add_triangle(m, w, p, static_cast<int>(k));
      }
      if (m.t.empty()) fail("no triangles");
      return m;
    }
  }
  // ASCII
  std::istringstream s(data);
  std::string word;
  if (!(s >> word) || word != "solid") fail("neither a binary STL (its size does not match its triangle count) nor an ASCII one");
  std::array<Vec3, 3> p;
  int nv = 0, k = 0;
  while (s >> word) {
    if (word == "vertex") {
      double x, y, z;
      if (!(s >> x >> y >> z)) fail("triangle " + std::to_string(k) + ": a vertex without three numbers");
      if (nv >= 3) fail("triangle " + std::to_string(k) + ": more than three vertices");
      p[static_cast<std::size_t>(nv++)] = scale * Vec3(x, y, z);
    } else if (word == "endfacet") {
      if (nv != 3) fail("triangle " + std::to_string(k) + ": " + std::to_string(nv) + " vertices");
      add_triangle(m, w, p, k++);
      nv = 0;
    }
  }
  if (m.t.empty()) fail("no triangles");
  return m;
}

void write_stl(const std::string& path, const TriMesh& m) {
  std::ofstream o(path, std::ios::binary);
  char header[80] = "sidelaunch binary STL";
  o.write(header, 80);
  const auto n = static_cast<std::uint32_t>(m.t.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& tr : m.t) {
    const Vec3 nn = (m.v[static_cast<std::size_t>(tr[1])] - m.v[static_cast<std::size_t>(tr[0])])
                        .cross(m.v[static_cast<std::size_t>(tr[2])] - m.v[static_cast<std::size_t>(tr[0])])
                        .normalized();
    float f[12];
    for (int a = 0; a < 3; ++a) f[a] = static_cast<float>(nn[a]);
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) f[3 + 3 * c + a] = static_cast<float>(m.v[static_cast<std::size_t>(tr[static_cast<std::size_t>(c)])][a]);
    o.write(reinterpret_cast<const char*>(f), 48);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
  if (!o) throw std::runtime_error(path + ": cannot write the STL file");
}

// ------------------------------------------------------------------------------------- the checks

std::string MeshProblem::format() const {
  std::string s = what + ": triangle" + (triangles.size() == 1 ? " " : "s ");
  for (std::size_t i = 0; i < triangles.size(); ++i) s += (i ? ", " : "") + std::to_string(triangles[i]);
  return s;
}

namespace {

// Does segment pq cross the interior of triangle abc (not merely touch its edges)?
bool segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double eps) {
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.norm();
  if (nn == 0.0) return false;
  const double sp = n.dot(p - a) / nn, sq = n.dot(q - a) / nn;
  if ((sp > -eps && sq > -eps) || (sp < eps && sq < eps)) return false;  // one side, or touching
  const Vec3 x = p + (sp / (sp - sq)) * (q - p);
  // strictly inside abc: the three sub-areas positive beyond the tolerance
  const double e = eps * nn;
  return n.dot((b - a).cross(x - a)) > e && n.dot((c - b).cross(x - b)) > e && n.dot((a - c).cross(x - c)) > e;
}

}  // namespace

std::vector<MeshProblem> check_mesh(const TriMesh& m) {
  std::vector<MeshProblem> out;
  auto report = [&](const std::string& what, std::vector<int> tris) {
    if (tris.empty()) return;
    std::sort(tris.begin(), tris.end());
    tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
    if (tris.size() > 10) tris.resize(10);
    out.push_back({what, std::move(tris)});
  };
  const Aabb b = m.bounds();
  const double size = std::max(1e-300, (b.hi - b.lo).maxCoeff());
  auto P = [&](int i) -> const Vec3& { return m.v[static_cast<std::size_t>(i)]; };
  std::vector<int> degenerate;
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    const auto& tr = m.t[k];
    if ((P(tr[1]) - P(tr[0])).cross(P(tr[2]) - P(tr[0])).norm() <= 1e-24 * size * size) degenerate.push_back(m.stl_index[k]);
  }
  report("degenerate triangles (no area)", degenerate);
  // every edge in exactly two triangles, once in each direction
  std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges;  // (lo, hi) -> (triangle, lo->hi)
  for (std::size_t k = 0; k < m.t.size(); ++k)
    for (int e = 0; e < 3; ++e) {
      const int a = m.t[k][static_cast<std::size_t>(e)], c = m.t[k][static_cast<std::size_t>((e + 1) % 3)];
      edges[{std::min(a, c), std::max(a, c)}].push_back({static_cast<int>(k), a < c});
    }
  std::vector<int> open, many, flipped;
  int n_open = 0, n_many = 0, n_flip = 0;
  for (const auto& [e, uses] : edges) {
    if (uses.size() == 1) {
      ++n_open;
      open.push_back(m.stl_index[static_cast<std::size_t>(uses[0].first)]);
    } else if (uses.size() > 2) {
      ++n_many;
      for (const auto& u : uses) many.push_back(m.stl_index[static_cast<std::size_t>(u.first)]);
    } else if (uses[0].second == uses[1].second) {
      ++n_flip;
      flipped.push_back(m.stl_index[static_cast<std::size_t>(uses[0].first)]);
      flipped.push_back(m.stl_index[static_cast<std::size_t>(uses[1].first)]);
    }
  }
  report("the mesh is not closed: open edges (" + std::to_string(n_open) + " edges)", open);
  report("edges shared by more than two triangles (" + std::to_string(n_many) + " edges)", many);
  report("inconsistent normals: neighbours of opposite orientation (" + std::to_string(n_flip) + " edges)", flipped);
  if (out.empty() && !(m.volume() > 0.0)) {
    std::vector<int> all;
    for (std::size_t k = 0; k < std::min<std::size_t>(m.t.size(), 10); ++k) all.push_back(m.stl_index[k]);
    report("the normals point inward (volume " + std::to_string(m.volume()) + " m3 <= 0)", all);
  }
  // self-intersection: an edge of one triangle through another's interior (triangles sharing a
  // vertex excluded); candidates by a sweep along x over the triangles' bounds
  const double eps = 1e-10 * size;
  std::vector<std::pair<double, int>> order;
  std::vector<Aabb> tb(m.t.size());
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    for (int c = 0; c < 3; ++c) tb[k].expand(P(m.t[k][static_cast<std::size_t>(c)]));
    order.push_back({tb[k].lo.x(), static_cast<int>(k)});
  }
  std::sort(order.begin(), order.end());
  std::vector<int> crossing;
  int n_cross = 0;
  for (std::size_t i = 0; i < order.size() && n_cross < 1000; ++i) {
    const auto k = static_cast<std::size_t>(order[i].second);
    for (std::size_t j = i + 1; j < order.size() && order[j].first <= tb[k].hi.x(); ++j) {
      const auto l = static_cast<std::size_t>(order[j].second);
      if (!tb[k].overlaps(tb[l])) continue;
      const auto& A = m.t[k];
      const auto& B = m.t[l];
      bool shared = false;
      for (int a : A)
        for (int c : B) shared = shared || a == c;
      if (shared) continue;
      bool x = false;
      for (int e = 0; e < 3 && !x; ++e) {
        x = segment_crosses(P(A[static_cast<std::size_t>(e)]), P(A[static_cast<std::size_t>((e + 1) % 3)]), P(B[0]), P(B[1]), P(B[2]), eps) ||
            segment_crosses(P(B[static_cast<std::size_t>(e)]), P(B[static_cast<std::size_t>((e + 1) % 3)]), P(A[0]), P(A[1]), P(A[2]), eps);
      }
      if (x) {
        ++n_cross;
        crossing.push_back(m.stl_index[k]);
        crossing.push_back(m.stl_index[l]);
      }
    }
  }
  report("the surface intersects itself (" + std::to_string(n_cross) + (n_cross >= 1000 ? "+" : "") + " crossing pairs)", crossing);
  return out;
}

// ------------------------------------------------------------------------ the convex decomposition

namespace {

struct BspPoly {
  std::vector<Vec3> v;
  int plane;  // index into Bsp::planes
};

class Bsp {
 public:
  Bsp(const TriMesh& m, int max_planes) : m_(m), max_planes_(max_planes) {
    const Aabb b = m.bounds();
    size_ = std::max(1e-300, (b.hi - b.lo).maxCoeff());
    eps_ = 1e-10 * size_;
    // one plane per set of coplanar triangles
    std::map<std::array<long long, 4>, int> ids;
    std::vector<BspPoly> polys;
    for (std::size_t k = 0; k < m.t.size(); ++k) {
      const Vec3 &a = m.v[static_cast<std::size_t>(m.t[k][0])], &bb = m.v[static_cast<std::size_t>(m.t[k][1])],
                 &c = m.v[static_cast<std::size_t>(m.t[k][2])];
      const Vec3 n = (bb - a).cross(c - a).normalized();
      const double d = n.dot(a);
      const std::array<long long, 4> key{std::llround(n.x() * 1e9), std::llround(n.y() * 1e9), std::llround(n.z() * 1e9),
                                         std::llround(d / size_ * 1e9)};
      const auto [it, fresh] = ids.try_emplace(key, static_cast<int>(planes_.size()));
      if (fresh) {
        planes_.push_back({n, d});
        on_plane_.emplace_back();
      }
      on_plane_[static_cast<std::size_t>(it->second)].push_back(static_cast<int>(k));
      polys.push_back({{a, bb, c}, it->second});
    }
    Aabb box = b;
    box.lo -= Vec3::Constant(0.01 * size_);
    box.hi += Vec3::Constant(0.01 * size_);
    std::vector<int> path;
    build(std::move(polys), Polyhedron::box(box), path);
  }
  std::vector<ConvexPiece> pieces;

 private:
  // Plane i of the path: planes_[id] (back side, n·x <= d) for id >= 0, its reverse for ~id.
  Plane path_plane(int p) const {
    if (p >= 0) return planes_[static_cast<std::size_t>(p)];
    const Plane& q = planes_[static_cast<std::size_t>(~p)];
    return {-q.n, -q.d};
  }
  // How many of the polygon's vertices lie behind and in front of plane s (beyond the tolerance).
  void classify(const BspPoly& p, const Plane& s, int& back, int& front) const {
    back = front = 0;
    for (const Vec3& v : p.v) {
      const double e = s.eval(v);
      if (e < -eps_) ++back;
      if (e > eps_) ++front;
    }
  }
  int choose(const std::vector<BspPoly>& polys) const {
    // a few candidates spread over the list: fewest splits, then balance
    const std::size_t n = polys.size(), step = std::max<std::size_t>(1, n / 6);
    int best = polys[0].plane;
    double best_score = 1e300;
    for (std::size_t c = 0; c < n; c += step) {
      const Plane& s = planes_[static_cast<std::size_t>(polys[c].plane)];
      int nb = 0, nf = 0, ns = 0;
      for (const auto& p : polys) {
        if (p.plane == polys[c].plane) continue;
        int b = 0, f = 0;
        classify(p, s, b, f);
        if (b && f) ++ns;
        else if (b) ++nb;
        else if (f) ++nf;
      }
      const double score = 8.0 * ns + std::abs(nb - nf);
      if (score < best_score) {
        best_score = score;
        best = polys[c].plane;
      }
    }
    return best;
  }
  void split(const BspPoly& p, const Plane& s, std::vector<BspPoly>& back, std::vector<BspPoly>& front) const {
    BspPoly b{{}, p.plane}, f{{}, p.plane};
    const std::size_t n = p.v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& a = p.v[i];
      const Vec3& c = p.v[(i + 1) % n];
      const double ea = s.eval(a), ec = s.eval(c);
      if (ea <= eps_) b.v.push_back(a);
      if (ea >= -eps_) f.v.push_back(a);
      if ((ea < -eps_ && ec > eps_) || (ea > eps_ && ec < -eps_)) {
        const Vec3 x = a + (ea / (ea - ec)) * (c - a);
        b.v.push_back(x);
        f.v.push_back(x);
      }
    }
    if (b.v.size() >= 3) back.push_back(std::move(b));
    if (f.v.size() >= 3) front.push_back(std::move(f));
  }
  void build(std::vector<BspPoly> polys, const Polyhedron& cell, std::vector<int>& path) {
    const int s = choose(polys);
    const Plane& S = planes_[static_cast<std::size_t>(s)];
    std::vector<BspPoly> back, front;
    for (auto& p : polys) {
      if (p.plane == s) continue;  // on the splitter: consumed
      int b = 0, f = 0;
      classify(p, S, b, f);
      if (!b && !f) continue;  // coplanar within the tolerance
      if (b && f) split(p, S, back, front);
      else (b ? back : front).push_back(std::move(p));
    }
    polys.clear();
    polys.shrink_to_fit();
    for (int side = 0; side < 2; ++side) {
      const bool is_back = side == 0;
      Polyhedron child = cell;
      child.clip(is_back ? S : Plane{-S.n, -S.d}, static_cast<int>(path.size()));
      if (child.empty() || !(child.volume() > 1e-15 * size_ * size_ * size_)) continue;
      path.push_back(is_back ? s : ~s);
      std::vector<BspPoly>& list = is_back ? back : front;
      if (!list.empty())
        build(std::move(list), child, path);
      else if (is_back)
        leaf(child, path);  // behind the surface with no more of it: inside
      // (in front with none: outside)
      path.pop_back();
    }
  }
  // An inside cell: its faces' planes, split by axis planes while it has more than max_planes.
  void leaf(const Polyhedron& P, const std::vector<int>& path) {
    std::vector<Plane> extra;
    add_piece(P, path, extra);
  }
  // Area of the triangle (a, b, c) inside the convex polygon f, both in the plane of unit normal n.
  static double overlap_area(const std::vector<Vec3>& f, Vec3 a, Vec3 b, Vec3 c, const Vec3& n) {
    if ((b - a).cross(c - a).dot(n) < 0.0) std::swap(b, c);
    std::vector<Vec3> poly{a, b, c}, next;
    const bool ccw = [&] {
      Vec3 s = Vec3::Zero();
      for (std::size_t i = 1; i + 1 < f.size(); ++i) s += (f[i] - f[0]).cross(f[i + 1] - f[0]);
      return s.dot(n) > 0.0;
    }();
    for (std::size_t i = 0; i < f.size() && poly.size() >= 3; ++i) {
      const Vec3& p = f[i];
      const Vec3 e = ccw ? Vec3(f[(i + 1) % f.size()] - p) : Vec3(p - f[(i + 1) % f.size()]);
      auto side = [&](const Vec3& x) { return e.cross(x - p).dot(n); };  // >= 0: inside
      next.clear();
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const Vec3& u = poly[k];
        const Vec3& w = poly[(k + 1) % poly.size()];
        const double su = side(u), sw = side(w);
        if (su >= 0.0) next.push_back(u);
        if ((su >= 0.0) != (sw >= 0.0)) next.push_back(u + (su / (su - sw)) * (w - u));
      }
      poly.swap(next);
    }
    double a2 = 0.0;
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) a2 += (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).dot(n);
    return 0.5 * std::abs(a2);
  }

  // A piece of the tiling: its faces' planes, with the shared ones marked interior. Split by axis
  // planes while it has more than max_planes; split along an edge of the mesh's triangles where a
  // face on a mesh plane is covered by them only in part (a concave edge's plane extended inside
  // the hull), so that every face is wholly surface or wholly interior.
  void add_piece(const Polyhedron& P, const std::vector<int>& path, std::vector<Plane>& cuts, int depth = 0) {
    // distinct planes among the faces (tags: path index, or path.size() + j for cut plane j)
    std::vector<int> tags;
    for (int t : P.tags)
      if (std::find(tags.begin(), tags.end(), t) == tags.end()) tags.push_back(t);
    auto split = [&](const Plane& cut) {
      for (int side = 0; side < 2; ++side) {
        const Plane h = side == 0 ? cut : Plane{-cut.n, -cut.d};
        Polyhedron half = P;
        half.clip(h, static_cast<int>(path.size() + cuts.size()));
        if (half.empty() || !(half.volume() > 1e-15 * size_ * size_ * size_)) continue;
        cuts.push_back(h);
        add_piece(half, path, cuts, depth + 1);
        cuts.pop_back();
      }
    };
    if (static_cast<int>(tags.size()) > max_planes_) {
      const Aabb b = P.bounds();
      int a = 0;
      for (int k = 1; k < 3; ++k)
        if (b.hi[k] - b.lo[k] > b.hi[a] - b.lo[a]) a = k;
      split(Plane{Vec3::Unit(a), P.centroid()[a]});
      return;
    }
    ConvexPiece piece;
    for (int t : tags) {
      if (t < 0) continue;  // a face of the starting box: only for an open mesh, which check_mesh refuses
      const bool cut = t >= static_cast<int>(path.size());
      const Plane pl = cut ? cuts[static_cast<std::size_t>(t) - path.size()] : path_plane(path[static_cast<std::size_t>(t)]);
      bool surface = false;
      // A face on a mesh plane with the mesh behind it (a face on the reverse of one, or on a cut,
      // has the hull on both sides): surface where the plane's triangles cover it.
      if (!cut && path[static_cast<std::size_t>(t)] >= 0) {
        const int id = path[static_cast<std::size_t>(t)];
        const Vec3& n = planes_[static_cast<std::size_t>(id)].n;
        double area = 0.0, covered = 0.0;
        for (std::size_t f = 0; f < P.faces.size(); ++f) {
          if (P.tags[f] != t) continue;
          area += P.area_vector(f).norm();
          for (int k : on_plane_[static_cast<std::size_t>(id)]) {
            const auto& tr = m_.t[static_cast<std::size_t>(k)];
            covered += overlap_area(P.faces[f], m_.v[static_cast<std::size_t>(tr[0])], m_.v[static_cast<std::size_t>(tr[1])],
                                    m_.v[static_cast<std::size_t>(tr[2])], n);
          }
        }
        surface = covered > 0.5 * area;
        if (covered > 1e-9 * area && covered < (1.0 - 1e-9) * area && depth < 48) {
          // in part: cut along an edge of a covering triangle whose line crosses the face
          for (std::size_t f = 0; f < P.faces.size(); ++f) {
            if (P.tags[f] != t) continue;
            for (int k : on_plane_[static_cast<std::size_t>(id)]) {
              const auto& tr = m_.t[static_cast<std::size_t>(k)];
              for (int e = 0; e < 3; ++e) {
                const Vec3& p = m_.v[static_cast<std::size_t>(tr[static_cast<std::size_t>(e)])];
                const Vec3& q = m_.v[static_cast<std::size_t>(tr[static_cast<std::size_t>((e + 1) % 3)])];
                const Vec3 mn = (q - p).cross(n).normalized();
                double lo = 0.0, hi = 0.0;
                for (const Vec3& v : P.faces[f]) {
                  lo = std::min(lo, mn.dot(v - p));
                  hi = std::max(hi, mn.dot(v - p));
                }
                if (lo < -eps_ && hi > eps_) {
                  split(Plane{mn, mn.dot(p)});
                  return;
                }
              }
            }
          }
        }
      }
      if (!surface) piece.interior |= std::uint64_t{1} << piece.planes.size();
      piece.planes.push_back(pl);
    }
    piece.bounds = P.bounds();
    pieces.push_back(std::move(piece));
  }

  const TriMesh& m_;
  int max_planes_;
  double size_ = 1.0, eps_ = 0.0;
  std::vector<Plane> planes_;
  std::vector<std::vector<int>> on_plane_;
};

}  // namespace

std::vector<ConvexPiece> mesh_pieces(const TriMesh& m, int max_planes) {
  Bsp bsp(m, std::clamp(max_planes, 6, 63));
  return std::move(bsp.pieces);
}

// ------------------------------------------------------------------------------------ the hull

MeshHull::MeshHull(std::string name, TriMesh mesh, const Vec3& g_hull) : name_(std::move(name)), mesh_(std::move(mesh)), g_(g_hull) {
  const std::vector<MeshProblem> problems = check_mesh(mesh_);
  if (!problems.empty()) {
    std::string why;
    for (const auto& p : problems) why += (why.empty() ? "" : "; ") + p.format();
    throw std::invalid_argument("the mesh bounds no solid: " + why);
  }
  std::vector<ConvexPiece> hull_pieces = mesh_pieces(mesh_);
  for (ConvexPiece& p : hull_pieces) {  // to the body frame: x_body = x_hull − G
    for (Plane& pl : p.planes) pl.d -= pl.n.dot(g_);
    p.bounds.lo -= g_;
    p.bounds.hi -= g_;
  }
  body_ = std::move(hull_pieces);
  if (body_.empty()) throw std::invalid_argument("the mesh bounds no solid: no volume");
  finish_pieces();
}

std::vector<Vec3> MeshHull::keel_points() const {
  std::vector<Vec3> body;
  body.reserve(mesh_.v.size());
  for (const Vec3& v : mesh_.v) body.push_back(v - g_);
  return lowest_points(body, 1e-9 * std::max(1.0, (mesh_.bounds().hi - mesh_.bounds().lo).maxCoeff()));
}

Vec3 MeshHull::chine(double side) const {
  // the section through G: the segments where the plane x = G.x cuts the triangles
  const double x0 = g_.x();
  std::vector<std::pair<Vec3, Vec3>> seg;
  double ymax = 0.0, zmin = 1e300;
  for (const auto& tr : mesh_.t) {
    std::vector<Vec3> pts;
    for (int e = 0; e < 3; ++e) {
      const Vec3& a = mesh_.v[static_cast<std::size_t>(tr[static_cast<std::size_t>(e)])];
      const Vec3& b = mesh_.v[static_cast<std::size_t>(tr[static_cast<std::size_t>((e + 1) % 3)])];
      if ((a.x() - x0) * (b.x() - x0) < 0.0 || (a.x() == x0 && b.x() != x0)) {
        const double t = a.x() == b.x() ? 0.0 : (x0 - a.x()) / (b.x() - a.x());
        pts.push_back(a + t * (b - a));
      }
    }
    if (pts.size() == 2) {
      seg.push_back({pts[0], pts[1]});
      for (const Vec3& p : pts) {
        ymax = std::max(ymax, side * (p.y() - g_.y()));
        zmin = std::min(zmin, p.z());
      }
    }
  }
  if (seg.empty()) return Vec3(0.0, -g_.y(), -g_.z());
  const Vec3 corner(x0, g_.y() + side * ymax, zmin);
  double best = 1e300;
  Vec3 bp = corner;
  for (const auto& [a, b] : seg) {
    const Vec3 e = b - a;
    const double L2 = e.squaredNorm();
    const double u = L2 > 0.0 ? std::clamp((corner - a).dot(e) / L2, 0.0, 1.0) : 0.0;
    const Vec3 p = a + u * e;
    if ((p - corner).squaredNorm() < best) {
      best = (p - corner).squaredNorm();
      bp = p;
    }
  }
  return bp - g_;
}

}  // namespace sl::geo
