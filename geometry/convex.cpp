// Exact clipping of convex polyhedra by half-spaces (Sutherland–Hodgman per face plus the cap
// polygon) and volumes/centroids by the divergence theorem; the cell and face intersections
// behind the apertures F_b, A_x, A_y, A_z (thesis 3.2.1, eqs. 3.9–3.10).
#include "geometry/convex.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace sl::geo {
namespace {

// Largest |coordinate| of the vertices: bounds the round-off of n·x.
double max_abs_coord(const std::vector<std::vector<Vec3>>& faces) {
  double m = 0.0;
  for (const auto& f : faces)
    for (const auto& v : f) m = std::max(m, v.cwiseAbs().maxCoeff());
  return m;
}

// Sutherland–Hodgman clip of one polygon by {s(x) <= 0}. Vertices with |s| <= eps count as on
// the plane (inside, not moved). Intersection points are always computed from the inside vertex
// toward the outside one, so the two faces sharing an edge get bitwise-identical points.
// Points on the plane (kept on-plane vertices and new intersections) go to *cap if given.
void clip_polygon(const std::vector<Vec3>& in, const Plane& p, double eps, std::vector<Vec3>& out,
                  std::vector<Vec3>* cap) {
  out.clear();
  const std::size_t m = in.size();
  if (m == 0) return;
  double s_prev = p.eval(in[m - 1]);
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& a = in[(i + m - 1) % m];
    const Vec3& b = in[i];
    const double sa = s_prev;
    const double sb = p.eval(b);
    s_prev = sb;
    const bool a_in = sa <= eps, b_in = sb <= eps;
    if (a_in && b_in) {
      out.push_back(b);
      if (cap && sb >= -eps) cap->push_back(b);
    } else if (a_in && !b_in) {
      if (sa < -eps) {
        const double t = sa / (sa - sb);
        out.push_back(a + t * (b - a));
        if (cap) cap->push_back(out.back());
      }
    } else if (!a_in && b_in) {
      if (sb < -eps) {
        const double t = sb / (sb - sa);
        out.push_back(b + t * (a - b));
        if (cap) cap->push_back(out.back());
      } else if (cap) {
        cap->push_back(b);
      }
      out.push_back(b);
    }
  }
}

// Area of a polygon lying in a plane x_axis = const (sign ignored).
double polygon_area_axis(const std::vector<Vec3>& poly, int axis) {
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const std::size_t m = poly.size();
  if (m < 3) return 0.0;
  double s = 0.0;
  const Vec3& o = poly[0];
  for (std::size_t i = 1; i + 1 < m; ++i) {
    const Vec3 e1 = poly[i] - o, e2 = poly[i + 1] - o;
    s += e1[a] * e2[b] - e1[b] * e2[a];
  }
  return 0.5 * std::abs(s);
}

// Plane expressed in coordinates relative to c.
Plane shifted(const Plane& p, const Vec3& c) { return Plane{p.n, p.d - p.n.dot(c)}; }

// Planes of `piece` that cut the box (centre c, half widths hw), shifted to local coordinates.
// Returns false if the box is entirely outside one plane (touching counts as outside).
// A box within `tol` (relative to its size) outside a plane counts as on it, i.e. inside: a grid
// face that lies on a solid's face up to the round-off of the grid coordinates is closed, as the
// exactly coincident one is, so that it agrees with the zero volume of the cell behind it.
bool cutting_planes(const Vec3& c, const Vec3& hw, const ConvexPiece& piece, std::vector<Plane>& cut,
                    double tol = 0.0) {
  cut.clear();
  const double size = tol > 0.0 ? hw.maxCoeff() : 0.0;
  for (const auto& p : piece.planes) {
    const double sc = p.eval(c);
    const double r = p.n.cwiseAbs().dot(hw);
    if (sc + r <= tol * size * p.n.norm()) continue;
    if (sc - r >= 0.0) return false;
    cut.push_back(shifted(p, c));
  }
  return true;
}

// Allocation-free clipping of a small polyhedron (a grid cell cut by a few planes), with fixed
// capacity; the same algorithm as Polyhedron::clip. Returns false if the capacity would be
// exceeded (the caller then falls back to Polyhedron).
struct SmallPoly {
  static constexpr int kFaces = 20, kVerts = 20;
  int nf = 0;
  std::array<int, kFaces> nv{};
  std::array<std::array<Vec3, kVerts>, kFaces> v;

  void box(const Vec3& hw) {
    const double x0 = -hw.x(), y0 = -hw.y(), z0 = -hw.z(), x1 = hw.x(), y1 = hw.y(), z1 = hw.z();
    const Vec3 f[6][4] = {
        {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}}, {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}},
        {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, {{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}},
        {{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}}, {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}}};
    nf = 6;
    for (int a = 0; a < 6; ++a) {
      nv[static_cast<std::size_t>(a)] = 4;
      for (int b = 0; b < 4; ++b) v[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = f[a][b];
    }
  }

  // Returns false on capacity overflow (state then undefined).
  bool clip(const Plane& p, double scale) {
    if (nf == 0) return true;
    const double nn = p.n.norm();
    const double eps = 1e-14 * nn * scale;
    bool any_out = false, any_in = false;
    for (int f = 0; f < nf; ++f)
      for (int i = 0; i < nv[static_cast<std::size_t>(f)]; ++i) {
        const double sv = p.eval(v[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)]);
        any_out |= sv > eps;
        any_in |= sv < -eps;
      }
    if (!any_out) return true;
    if (!any_in) { nf = 0; return true; }
    std::array<Vec3, kFaces * 2> cap;
    int ncap = 0;
    int out_f = 0;
    std::array<Vec3, kVerts> tmp;
    for (int f = 0; f < nf; ++f) {
      const auto& in = v[static_cast<std::size_t>(f)];
      const int m = nv[static_cast<std::size_t>(f)];
      int no = 0;
      double s_prev = p.eval(in[static_cast<std::size_t>(m - 1)]);
      for (int i = 0; i < m; ++i) {
        const Vec3& a = in[static_cast<std::size_t>((i + m - 1) % m)];
        const Vec3& b = in[static_cast<std::size_t>(i)];
        const double sa = s_prev, sb = p.eval(b);
        s_prev = sb;
        const bool a_in = sa <= eps, b_in = sb <= eps;
        auto emit = [&](const Vec3& q, bool on_plane) {
          if (no >= kVerts) return false;
          tmp[static_cast<std::size_t>(no++)] = q;
          if (on_plane) {
            if (ncap >= kFaces * 2) return false;
            cap[static_cast<std::size_t>(ncap++)] = q;
          }
          return true;
        };
        if (a_in && b_in) {
          if (!emit(b, sb >= -eps)) return false;
        } else if (a_in && !b_in) {
          if (sa < -eps && !emit(a + (sa / (sa - sb)) * (b - a), true)) return false;
        } else if (!a_in && b_in) {
          if (sb < -eps) {
            if (!emit(b + (sb / (sb - sa)) * (a - b), true)) return false;
            if (!emit(b, false)) return false;
          } else if (!emit(b, true)) {
            return false;
          }
        }
      }
      if (no >= 3) {
        auto& dst = v[static_cast<std::size_t>(out_f)];
        for (int i = 0; i < no; ++i) dst[static_cast<std::size_t>(i)] = tmp[static_cast<std::size_t>(i)];
        nv[static_cast<std::size_t>(out_f)] = no;
        ++out_f;
      }
    }
    nf = out_f;
    // Cap: unique on-plane points sorted counter-clockwise about n.
    const double tol2 = (1e-12 * scale) * (1e-12 * scale);
    std::array<Vec3, kFaces * 2> uq;
    int nu = 0;
    for (int i = 0; i < ncap; ++i) {
      bool dup = false;
      for (int j = 0; j < nu && !dup; ++j) dup = (uq[static_cast<std::size_t>(j)] - cap[static_cast<std::size_t>(i)]).squaredNorm() <= tol2;
      if (!dup) uq[static_cast<std::size_t>(nu++)] = cap[static_cast<std::size_t>(i)];
    }
    if (nu >= 3) {
      if (nf >= kFaces || nu > kVerts) return false;
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < nu; ++i) c += uq[static_cast<std::size_t>(i)];
      c /= nu;
      const Vec3 nh = p.n / nn;
      const Vec3 u = nh.unitOrthogonal(), w = nh.cross(u);
      std::array<double, kFaces * 2> ang;
      for (int i = 0; i < nu; ++i) {
        const Vec3 d = uq[static_cast<std::size_t>(i)] - c;
        ang[static_cast<std::size_t>(i)] = std::atan2(d.dot(w), d.dot(u));
      }
      for (int i = 1; i < nu; ++i)  // insertion sort by angle
        for (int j = i; j > 0 && ang[static_cast<std::size_t>(j)] < ang[static_cast<std::size_t>(j - 1)]; --j) {
          std::swap(ang[static_cast<std::size_t>(j)], ang[static_cast<std::size_t>(j - 1)]);
          std::swap(uq[static_cast<std::size_t>(j)], uq[static_cast<std::size_t>(j - 1)]);
        }
      auto& dst = v[static_cast<std::size_t>(nf)];
      for (int i = 0; i < nu; ++i) dst[static_cast<std::size_t>(i)] = uq[static_cast<std::size_t>(i)];
      nv[static_cast<std::size_t>(nf)] = nu;
      ++nf;
    }
    return true;
  }

  double volume() const {  // Σ over fan tetrahedra from the origin (the cell centre)
    double v6 = 0.0;
    for (int f = 0; f < nf; ++f) {
      const auto& poly = v[static_cast<std::size_t>(f)];
      for (int i = 1; i + 1 < nv[static_cast<std::size_t>(f)]; ++i)
        v6 += poly[0].dot(poly[static_cast<std::size_t>(i)].cross(poly[static_cast<std::size_t>(i + 1)]));
    }
    return v6 / 6.0;
  }
};

}  // namespace

Polyhedron Polyhedron::box(const Aabb& b) {
  Polyhedron P;
  if (b.empty()) return P;
  const double x0 = b.lo.x(), y0 = b.lo.y(), z0 = b.lo.z();
  const double x1 = b.hi.x(), y1 = b.hi.y(), z1 = b.hi.z();
  P.faces = {
      {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}},  // x lo, normal -x
      {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}},  // x hi
      {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}},  // y lo
      {{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}},  // y hi
      {{x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0}},  // z lo
      {{x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}},  // z hi
  };
  P.tags = {-1, -2, -3, -4, -5, -6};
  return P;
}

void Polyhedron::clip(const Plane& p, int tag) {
  if (faces.empty()) return;
  const double nn = p.n.norm();
  if (nn == 0.0) {
    if (p.d < 0.0) { faces.clear(); tags.clear(); }
    return;
  }
  const double eps = 1e-14 * nn * std::max(max_abs_coord(faces), std::abs(p.d) / nn);
  // Quick classification of all vertices.
  bool any_out = false, any_strict_in = false;
  for (const auto& f : faces)
    for (const auto& v : f) {
      const double s = p.eval(v);
      if (s > eps) any_out = true;
      if (s < -eps) any_strict_in = true;
    }
  if (!any_out) return;                                   // entirely inside: unchanged
  if (!any_strict_in) { faces.clear(); tags.clear(); return; }  // outside or touching

  std::vector<std::vector<Vec3>> nf;
  std::vector<int> nt;
  nf.reserve(faces.size() + 1);
  nt.reserve(faces.size() + 1);
  std::vector<Vec3> cap, out;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    clip_polygon(faces[f], p, eps, out, &cap);
    if (out.size() >= 3) { nf.push_back(out); nt.push_back(tags[f]); }
  }
  // Cap polygon: unique on-plane points sorted counter-clockwise about the outward normal n.
  const double tol2 = std::pow(1e-12 * std::max(1.0, max_abs_coord(faces)), 2);
  std::vector<Vec3> uniq;
  for (const auto& q : cap) {
    bool dup = false;
    for (const auto& u : uniq)
      if ((u - q).squaredNorm() <= tol2) { dup = true; break; }
    if (!dup) uniq.push_back(q);
  }
  if (uniq.size() >= 3) {
    Vec3 c = Vec3::Zero();
    for (const auto& u : uniq) c += u;
    c /= static_cast<double>(uniq.size());
    const Vec3 nh = p.n / nn;
    Vec3 u = nh.unitOrthogonal();
    Vec3 v = nh.cross(u);
    std::vector<std::pair<double, Vec3>> ang;
    ang.reserve(uniq.size());
    for (const auto& q : uniq) ang.emplace_back(std::atan2((q - c).dot(v), (q - c).dot(u)), q);
    std::sort(ang.begin(), ang.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Vec3> poly;
    poly.reserve(ang.size());
    for (const auto& a : ang) poly.push_back(a.second);
    nf.push_back(std::move(poly));
    nt.push_back(tag);
  }
  faces = std::move(nf);
  tags = std::move(nt);
}

Vec3 Polyhedron::area_vector(std::size_t f) const {
  const auto& poly = faces[f];
  Vec3 a = Vec3::Zero();
  if (poly.size() < 3) return a;
  const Vec3& o = poly[0];
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) a += (poly[i] - o).cross(poly[i + 1] - o);
  return 0.5 * a;
}

Vec3 Polyhedron::tagged_area_vector(int tag) const {
  Vec3 a = Vec3::Zero();
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (tags[f] == tag) a += area_vector(f);
  return a;
}

double Polyhedron::surface_area() const {
  double s = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) s += area_vector(f).norm();
  return s;
}

double Polyhedron::volume() const {
  if (faces.empty()) return 0.0;
  const Vec3 p0 = faces[0][0];
  double v6 = 0.0;
  for (const auto& poly : faces) {
    const Vec3 a = poly[0] - p0;
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) v6 += a.dot((poly[i] - p0).cross(poly[i + 1] - p0));
  }
  return v6 / 6.0;
}

Vec3 Polyhedron::centroid() const {
  if (faces.empty()) return Vec3::Zero();
  const Vec3 p0 = faces[0][0];
  double v6 = 0.0;
  Vec3 m = Vec3::Zero();
  for (const auto& poly : faces) {
    const Vec3 a = poly[0] - p0;
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
      const Vec3 b = poly[i] - p0, c = poly[i + 1] - p0;
      const double t = a.dot(b.cross(c));
      v6 += t;
      m += t * (a + b + c);  // tet (0, a, b, c): centroid (a+b+c)/4 relative to p0
    }
  }
  if (v6 == 0.0) return p0;
  return p0 + m / (4.0 * v6);
}

double Polyhedron::projected_area(const Vec3& dir) const {
  const Vec3 d = dir.normalized();
  double s = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) s += std::abs(area_vector(f).dot(d));
  return 0.5 * s;
}

Aabb Polyhedron::bounds() const {
  Aabb b;
  for (const auto& f : faces)
    for (const auto& v : f) b.expand(v);
  return b;
}

int face_plane(const ConvexPiece& piece, int tag, const std::vector<Vec3>& face) {
  const int np = static_cast<int>(piece.planes.size());
  if (tag >= 0) return tag < np ? tag : -1;
  if (face.size() < 3) return -1;
  Vec3 a = Vec3::Zero();
  for (std::size_t i = 1; i + 1 < face.size(); ++i) a += (face[i] - face[0]).cross(face[i + 1] - face[0]);
  const double scale = std::max(1.0, max_abs_coord({face}));
  for (int i = 0; i < np; ++i) {
    const Plane& p = piece.planes[static_cast<std::size_t>(i)];
    const double nn = p.n.norm();
    if (nn == 0.0 || p.n.dot(a) <= 0.0) continue;
    bool on = true;
    for (const Vec3& v : face)
      if (std::abs(p.eval(v)) > 1e-12 * nn * scale) { on = false; break; }
    if (on) return i;
  }
  return -1;
}

HalfSpaceCut cut_by_plane(const Polyhedron& P, const Vec3& x, const Mat3& R, const Plane& p) {
  HalfSpaceCut c;
  const double nn = p.n.norm();
  if (nn == 0.0 || P.faces.empty()) return c;
  const Vec3 o = p.n * (p.d / (nn * nn));  // a point of the plane: the fans' apex
  double scale = std::abs(p.d) / nn;
  for (const auto& f : P.faces)
    for (const Vec3& v : f) scale = std::max(scale, (x + R * v).cwiseAbs().maxCoeff());
  const double eps = 1e-14 * nn * scale;
  constexpr std::size_t kMax = 64;
  std::array<Vec3, kMax> w, q;
  std::array<double, kMax> sv;
  Vec3 area = Vec3::Zero();  // Σ of the kept faces' area vectors (not those on p)
  double v6 = 0.0;
  Vec3 m24 = Vec3::Zero();
  for (const auto& f : P.faces) {
    const std::size_t n = std::min(f.size(), kMax);
    bool on = true;
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = x + R * f[i];
      sv[i] = p.eval(w[i]);
      on = on && std::abs(sv[i]) <= eps;
    }
    if (on) continue;  // on the plane: part of the cap (if outward along n) or outside it
    // Sutherland–Hodgman against n·x <= d
    std::size_t nq = 0;
    for (std::size_t i = 0; i < n && nq + 2 < kMax; ++i) {
      const std::size_t j = (i + 1) % n;
      const bool in_i = sv[i] <= eps, in_j = sv[j] <= eps;
      if (in_i) q[nq++] = w[i];
      if (in_i != in_j && std::abs(sv[i]) > eps && std::abs(sv[j]) > eps) {
        const double t = sv[i] / (sv[i] - sv[j]);
        q[nq++] = w[i] + t * (w[j] - w[i]);
      }
    }
    if (nq < 3) continue;
    for (std::size_t i = 1; i + 1 < nq; ++i) {
      const Vec3 a = q[0] - o, b = q[i] - o, d = q[i + 1] - o;
      const double t6 = a.dot(b.cross(d));
      v6 += t6;
      m24 += t6 * (a + b + d);  // 6V (centroid − o)·4, the apex o at the origin of a, b, d
      area += 0.5 * (q[i] - q[0]).cross(q[i + 1] - q[0]);
    }
  }
  c.volume = v6 / 6.0;
  c.moment = c.volume * o + m24 / 24.0;
  c.cap_area = c.volume > 0.0 ? area.norm() : 0.0;
  return c;
}

double area_on_plane(const Polyhedron& P, const Plane& p, int cap_tag) {
  double a = 0.0;
  const double nn = p.n.norm();
  for (std::size_t f = 0; f < P.faces.size(); ++f) {
    const Vec3 av = P.area_vector(f);
    if (P.tags[f] == cap_tag) {
      a += av.norm();
      continue;
    }
    if (av.dot(p.n) <= 0.0) continue;
    const double tol = 1e-12 * nn * std::max(1.0, max_abs_coord({P.faces[f]}));
    bool on = true;
    for (const Vec3& v : P.faces[f]) on = on && std::abs(p.eval(v)) <= tol;
    if (on) a += av.norm();
  }
  return a;
}

Polyhedron clip(const ConvexPiece& piece, const std::vector<Plane>& extra_planes) {
  Polyhedron P = Polyhedron::box(piece.bounds);
  for (std::size_t i = 0; i < piece.planes.size() && !P.empty(); ++i) P.clip(piece.planes[i], static_cast<int>(i));
  for (std::size_t j = 0; j < extra_planes.size() && !P.empty(); ++j)
    P.clip(extra_planes[j], static_cast<int>(piece.planes.size() + j));
  return P;
}

Polyhedron clip_box(const Aabb& box, const ConvexPiece& piece) {
  Polyhedron P = Polyhedron::box(box);
  for (std::size_t i = 0; i < piece.planes.size() && !P.empty(); ++i) P.clip(piece.planes[i], static_cast<int>(i));
  return P;
}

double clipped_volume(const Aabb& cell, const ConvexPiece& piece) {
  if (cell.empty() || !cell.overlaps(piece.bounds)) return 0.0;
  const Vec3 c = 0.5 * (cell.lo + cell.hi);
  const Vec3 hw = 0.5 * (cell.hi - cell.lo);
  const double vbox = 8.0 * hw.prod();
  thread_local std::vector<Plane> cut;
  if (!cutting_planes(c, hw, piece, cut)) return 0.0;
  if (cut.empty()) return vbox;
  if (cut.size() == 1) {
    // One plane: V = (1/3) ∮ x·n dS over the clipped box faces (x·n = hw_a on face a) and the
    // cap, on which x·n̂ = d/|n| and whose area vector is minus the sum of the faces' ones.
    const Plane& p = cut[0];
    thread_local std::vector<Vec3> rect, out;
    double sum_faces = 0.0;
    Vec3 acap = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, e = (a + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const double sg = side == 0 ? -1.0 : 1.0;
        Vec3 v0 = Vec3::Zero();
        v0[a] = sg * hw[a];
        rect.assign(4, v0);
        rect[0][b] = -hw[b]; rect[0][e] = -hw[e];
        rect[1][b] = hw[b];  rect[1][e] = -hw[e];
        rect[2][b] = hw[b];  rect[2][e] = hw[e];
        rect[3][b] = -hw[b]; rect[3][e] = hw[e];
        const double eps = 1e-14 * p.n.norm() * hw.maxCoeff();
        clip_polygon(rect, p, eps, out, nullptr);
        const double af = polygon_area_axis(out, a);
        sum_faces += hw[a] * af;
        acap[a] -= sg * af;
      }
    }
    const double v = (sum_faces + p.d * p.n.dot(acap) / p.n.squaredNorm()) / 3.0;
    return std::clamp(v, 0.0, vbox);
  }
  thread_local SmallPoly sp;
  sp.box(hw);
  const double scale = hw.maxCoeff();
  bool ok = true;
  for (std::size_t i = 0; i < cut.size() && ok && sp.nf > 0; ++i) ok = sp.clip(cut[i], scale);
  if (ok) return std::clamp(sp.volume(), 0.0, vbox);
  Polyhedron P = Polyhedron::box(Aabb{-hw, hw});  // capacity exceeded: general path
  for (std::size_t i = 0; i < cut.size() && !P.empty(); ++i) P.clip(cut[i], static_cast<int>(i));
  return std::clamp(P.volume(), 0.0, vbox);
}

double clipped_area(int axis, const Aabb& face, const ConvexPiece& piece) {
  const int b = (axis + 1) % 3, e = (axis + 2) % 3;
  const Vec3 c = 0.5 * (face.lo + face.hi);
  Vec3 hw = 0.5 * (face.hi - face.lo);
  hw[axis] = 0.0;
  const double slack = kOnPlane * hw.maxCoeff();
  if (!Aabb{face.lo.array() - slack, face.hi.array() + slack}.overlaps(piece.bounds)) return 0.0;
  const double full = 4.0 * hw[b] * hw[e];
  if (full <= 0.0) return 0.0;
  thread_local std::vector<Plane> cut;
  if (!cutting_planes(c, hw, piece, cut, kOnPlane)) return 0.0;
  if (cut.empty()) return full;
  thread_local std::vector<Vec3> poly, out;
  poly.assign(4, Vec3::Zero());
  poly[0][b] = -hw[b]; poly[0][e] = -hw[e];
  poly[1][b] = hw[b];  poly[1][e] = -hw[e];
  poly[2][b] = hw[b];  poly[2][e] = hw[e];
  poly[3][b] = -hw[b]; poly[3][e] = hw[e];
  for (const auto& p : cut) {
    const double eps = 1e-14 * p.n.norm() * hw.maxCoeff();
    clip_polygon(poly, p, eps, out, nullptr);
    std::swap(poly, out);
    if (poly.size() < 3) return 0.0;
  }
  return std::clamp(polygon_area_axis(poly, axis), 0.0, full);
}

double intersection_volume(const ConvexPiece& a, const ConvexPiece& b) {
  if (!a.bounds.overlaps(b.bounds)) return 0.0;
  ConvexPiece both;
  both.planes = a.planes;
  both.planes.insert(both.planes.end(), b.planes.begin(), b.planes.end());
  both.bounds = Aabb{a.bounds.lo.cwiseMax(b.bounds.lo), a.bounds.hi.cwiseMin(b.bounds.hi)};
  return std::max(clip(both).volume(), 0.0);
}

double intersection_volume(const std::vector<ConvexPiece>& a, const std::vector<ConvexPiece>& b) {
  double v = 0.0;
  for (const auto& pa : a)
    for (const auto& pb : b) v += intersection_volume(pa, pb);
  return v;
}

namespace {
// Does a plane of `o` leave the whole box b on its outer side (then b ∩ o has no volume)?
bool separated(const Aabb& b, const ConvexPiece& o) {
  for (const Plane& p : o.planes) {
    // the box's corner deepest into the half-space n·x <= d
    Vec3 c;
    for (int a = 0; a < 3; ++a) c[a] = p.n[a] > 0.0 ? b.lo[a] : b.hi[a];
    if (p.eval(c) >= 0.0) return true;
  }
  return false;
}
}  // namespace

std::vector<Overlap> overlaps(const std::vector<ConvexPiece>& solid, const std::vector<ConvexPiece>& other,
                              double vol_tol) {
  std::vector<Overlap> out;
  for (const auto& o : other)
    for (const auto& p : solid) {
      if (!p.bounds.overlaps(o.bounds)) continue;
      if (separated(p.bounds, o)) continue;
      const Polyhedron P = clip(p, o.planes);
      const double v = P.volume();
      if (v > vol_tol) out.push_back({v, P.centroid()});
    }
  return out;
}

}  // namespace sl::geo
