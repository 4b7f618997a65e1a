// Closed triangle meshes for the mesh-hull tests (geometry and solver): a box, a torus, a hull
// with a tapering tunnel in its bottom, and the Wigley hull; outward counter-clockwise triangles.
#pragma once
#include "geometry/mesh_hull.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace sl::geo::fixtures {

inline void add_tri(TriMesh& m, int a, int b, int c) {
  if (a == b || b == c || a == c) return;  // two coincident vertices: no triangle
  m.t.push_back({a, b, c});
  m.stl_index.push_back(static_cast<int>(m.t.size()) - 1);
}

inline TriMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriMesh m;
  for (int k = 0; k < 8; ++k) m.v.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  const int q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : q) {
    add_tri(m, f[0], f[1], f[2]);
    add_tri(m, f[0], f[2], f[3]);
  }
  return m;
}

// Axis z through `c`, tube radius r around the circle of radius R; nu × nv quads.
inline TriMesh torus_mesh(const Vec3& c, double R, double r, int nu, int nv) {
  TriMesh m;
  const double pi = std::numbers::pi;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
      m.v.push_back(c + Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
    }
  auto id = [&](int i, int j) { return ((i % nu) * nv) + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      add_tri(m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
      add_tri(m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

// A hull L × B × D (x from −L/2, y centred, keel at z = 0) with a tunnel w wide in its bottom,
// h_aft high at the stern tapering to h_fore at the bow. Volume L (B D − w (h_aft + h_fore)/2).
inline TriMesh tunnel_mesh(double L, double B, double D, double w, double h_aft, double h_fore) {
  TriMesh m;
  for (int s = 0; s < 2; ++s) {
    const double x = s == 0 ? -0.5 * L : 0.5 * L, hn = s == 0 ? h_aft : h_fore;
    const double yz[8][2] = {{-B / 2, 0}, {-w / 2, 0}, {-w / 2, hn}, {w / 2, hn}, {w / 2, 0}, {B / 2, 0}, {B / 2, D}, {-B / 2, D}};
    for (const auto& p : yz) m.v.emplace_back(x, p[0], p[1]);
  }
  for (int k = 0; k < 8; ++k) {  // sides: the section's edge k from aft (k) to fore (8 + k)
    const int a = k, b = (k + 1) % 8;
    add_tri(m, a, b, 8 + b);
    add_tri(m, a, 8 + b, 8 + a);
  }
  const int cap[6][3] = {{0, 1, 7}, {1, 2, 7}, {2, 3, 7}, {3, 6, 7}, {3, 5, 6}, {3, 4, 5}};  // counter-clockwise in (y, z)
  for (const auto& t : cap) {
    add_tri(m, 8 + t[0], 8 + t[1], 8 + t[2]);  // bow: normal +x
    add_tri(m, t[0], t[2], t[1]);              // stern: normal −x
  }
  return m;
}

// The Wigley hull (y = ±B/2 (1 − (2x/L)²)(1 − ((z − T)/T)²) below T, wall-sided to D) on
// `stations` × (`waterlines` + 1) points; port and starboard share the points of zero breadth.
inline TriMesh wigley_mesh(double L, double B, double T, double D, int stations, int waterlines) {
  TriMesh m;
  std::vector<double> z;
  for (int j = 0; j < waterlines; ++j) z.push_back(T * j / (waterlines - 1));
  z.push_back(D);
  const int nz = static_cast<int>(z.size());
  std::vector<int> port(static_cast<std::size_t>(stations * nz)), stbd(port.size());
  for (int i = 0; i < stations; ++i)
    for (int j = 0; j < nz; ++j) {
      const double x = -0.5 * L + L * i / (stations - 1);
      const double zz = std::min(z[static_cast<std::size_t>(j)], T) - T;
      const double h = 0.5 * B * (1 - std::pow(2 * x / L, 2)) * (1 - std::pow(zz / T, 2));
      const std::size_t k = static_cast<std::size_t>(i * nz + j);
      const double hh = (i == 0 || i == stations - 1 || j == 0) ? 0.0 : h;
      stbd[k] = static_cast<int>(m.v.size());
      m.v.emplace_back(x, hh, z[static_cast<std::size_t>(j)]);
      if (hh > 0.0) {
        port[k] = static_cast<int>(m.v.size());
        m.v.emplace_back(x, -hh, z[static_cast<std::size_t>(j)]);
      } else {
        port[k] = stbd[k];
      }
    }
  auto at = [&](const std::vector<int>& side, int i, int j) { return side[static_cast<std::size_t>(i * nz + j)]; };
  // a triangle of three centreline points would be both sides' at once (a fin of no thickness)
  auto side_tri = [&](int a, int b, int c) {
    if (m.v[static_cast<std::size_t>(a)].y() == 0.0 && m.v[static_cast<std::size_t>(b)].y() == 0.0 &&
        m.v[static_cast<std::size_t>(c)].y() == 0.0)
      return;
    add_tri(m, a, b, c);
  };
  for (int i = 0; i + 1 < stations; ++i) {
    for (int j = 0; j + 1 < nz; ++j) {
      const int a = at(stbd, i, j), b = at(stbd, i + 1, j), c = at(stbd, i + 1, j + 1), d = at(stbd, i, j + 1);
      side_tri(a, d, c);
      side_tri(a, c, b);
      const int pa = at(port, i, j), pb = at(port, i + 1, j), pc = at(port, i + 1, j + 1), pd = at(port, i, j + 1);
      side_tri(pa, pb, pc);
      side_tri(pa, pc, pd);
    }
    const int j = nz - 1;  // the deck
    add_tri(m, at(port, i, j), at(port, i + 1, j), at(stbd, i + 1, j));
    add_tri(m, at(port, i, j), at(stbd, i + 1, j), at(stbd, i, j));
  }
  return m;
}

}  // namespace sl::geo::fixtures
