// A hull from its sections as convex pieces over the triangles of the (x, z) plane
// (geometry/section_hull.hpp).
#include "geometry/section_hull.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace sl::geo {

std::string check_sections(const Sections& s) {
  const std::size_t m = s.x.size();
  if (m < 2) return "needs at least 2 stations";
  if (s.z.size() != m || s.h.size() != m) return "needs z and h at every station";
  const std::size_t n = s.z[0].size();
  if (n < 2) return "needs at least 2 points per station";
  for (std::size_t i = 0; i < m; ++i) {
    const std::string at = "station " + std::to_string(i) + " (x = " + std::to_string(s.x[i]) + " m): ";
    if (!std::isfinite(s.x[i])) return at + "x is not finite";
    if (i > 0 && !(s.x[i] > s.x[i - 1])) return at + "x does not increase";
    if (s.z[i].size() != n || s.h[i].size() != n) return at + "not the same number of points as station 0";
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(s.z[i][j]) || !std::isfinite(s.h[i][j])) return at + "point " + std::to_string(j) + " is not finite";
      if (s.h[i][j] < 0.0) return at + "negative half-breadth at point " + std::to_string(j);
      if (j > 0 && !(s.z[i][j] > s.z[i][j - 1])) return at + "z does not increase at point " + std::to_string(j);
    }
  }
  return "";
}

namespace {

struct Vertex {
  double x, z, h;
};

// The piece over the triangle (p[0], p[1], p[2]) of the (x, z) plane, in hull coordinates;
// ext[e] says whether edge e (from p[e] to p[e+1]) lies on the hull's surface. False if the
// half-breadth is zero over the whole triangle (no volume).
bool triangle_piece(std::array<Vertex, 3> p, std::array<bool, 3> ext, const Vec3& g, ConvexPiece& out) {
  double cr = (p[1].x - p[0].x) * (p[2].z - p[0].z) - (p[1].z - p[0].z) * (p[2].x - p[0].x);
  if (cr < 0.0) {  // make it counter-clockwise in (x, z): reverse, and the edges with it
    std::swap(p[1], p[2]);
    ext = {ext[2], ext[1], ext[0]};
    cr = -cr;
  }
  if (!(cr > 0.0)) return false;
  if (std::max({p[0].h, p[1].h, p[2].h}) <= 0.0) return false;
  // h = α + β x + γ z through the three points (Cramer)
  const double dx1 = p[1].x - p[0].x, dz1 = p[1].z - p[0].z, dh1 = p[1].h - p[0].h;
  const double dx2 = p[2].x - p[0].x, dz2 = p[2].z - p[0].z, dh2 = p[2].h - p[0].h;
  const double beta = (dh1 * dz2 - dh2 * dz1) / cr;
  const double gamma = (dx1 * dh2 - dx2 * dh1) / cr;
  const double alpha = p[0].h - beta * p[0].x - gamma * p[0].z;
  ConvexPiece c;
  auto add = [&](const Vec3& n, double d, bool interior) {
    if (interior) c.interior |= std::uint64_t{1} << c.planes.size();
    c.planes.push_back({n, d - n.dot(g)});  // n·x_hull <= d  ⇔  n·x_body <= d − n·G
  };
  add(Vec3(-beta, 1.0, -gamma), alpha, false);   // y <= h(x, z): the starboard (+y) surface
  add(Vec3(-beta, -1.0, -gamma), alpha, false);  // −y <= h(x, z): the port (−y) surface
  for (int e = 0; e < 3; ++e) {
    const Vertex& a = p[static_cast<std::size_t>(e)];
    const Vertex& b = p[static_cast<std::size_t>((e + 1) % 3)];
    const Vec3 n(b.z - a.z, 0.0, -(b.x - a.x));  // outward in (x, z) for a counter-clockwise triangle
    add(n, n.dot(Vec3(a.x, 0.0, a.z)), !ext[static_cast<std::size_t>(e)]);
  }
  const double hmax = std::max({p[0].h, p[1].h, p[2].h});
  for (const Vertex& v : p) {
    c.bounds.expand(Vec3(v.x, -hmax, v.z) - g);
    c.bounds.expand(Vec3(v.x, hmax, v.z) - g);
  }
  out = std::move(c);
  return true;
}

}  // namespace

SectionHull::SectionHull(std::string name, Sections s, const Vec3& g_hull)
    : name_(std::move(name)), s_(std::move(s)), g_(g_hull) {
  if (const std::string why = check_sections(s_); !why.empty()) throw std::invalid_argument("hull sections: " + why);
  const std::size_t m = s_.x.size(), n = s_.z[0].size();
  auto V = [&](std::size_t i, std::size_t j) { return Vertex{s_.x[i], s_.z[i][j], s_.h[i][j]}; };
  for (std::size_t i = 0; i + 1 < m; ++i)
    for (std::size_t j = 0; j + 1 < n; ++j) {
      const Vertex a = V(i, j), b = V(i + 1, j), c = V(i + 1, j + 1), d = V(i, j + 1);
      const bool keel = j == 0, deck = j + 2 == n, aft = i == 0, fore = i + 2 == m;
      ConvexPiece p;
      // (a, b, c): edges ab (waterline j), bc (station i+1), ca (the diagonal)
      if (triangle_piece({a, b, c}, {keel, fore, false}, g_, p)) body_.push_back(std::move(p));
      // (a, c, d): edges ac (the diagonal), cd (waterline j+1), da (station i)
      if (triangle_piece({a, c, d}, {false, deck, aft}, g_, p)) body_.push_back(std::move(p));
    }
  if (body_.empty()) throw std::invalid_argument("hull sections: every half-breadth is zero (no volume)");
  finish_pieces();
}

std::vector<Vec3> SectionHull::keel_points() const {
  const std::vector<Vec3> all = body_vertices();
  double scale = 1.0;
  for (const Vec3& v : all) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  return lowest_points(all, 1e-12 * scale);
}

Vec3 SectionHull::chine(double side) const {
  const std::size_t m = s_.x.size(), n = s_.z.front().size();
  if (m < 2 || n < 2) return Vec3(0.0, -g_.y(), -g_.z());  // refused by the constructor
  const double xg = std::clamp(g_.x(), s_.x.front(), s_.x.back());
  std::size_t i = 0;
  while (i + 2 < m && s_.x[i + 1] < xg) ++i;
  const double t = (xg - s_.x[i]) / (s_.x[i + 1] - s_.x[i]);
  std::vector<double> z(n), h(n);
  double hmax = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    z[j] = (1.0 - t) * s_.z[i][j] + t * s_.z[i + 1][j];
    h[j] = (1.0 - t) * s_.h[i][j] + t * s_.h[i + 1][j];
    hmax = std::max(hmax, h[j]);
  }
  // nearest point of the outline's segments to the corner (hmax, z0)
  const double z0 = (1.0 - t) * s_.z[i].front() + t * s_.z[i + 1].front();
  double best = 1e300, bz = z0, bh = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double ez = z[j + 1] - z[j], eh = h[j + 1] - h[j];
    const double L2 = ez * ez + eh * eh;
    const double u = L2 > 0.0 ? std::clamp(((z0 - z[j]) * ez + (hmax - h[j]) * eh) / L2, 0.0, 1.0) : 0.0;
    const double pz = z[j] + u * ez, ph = h[j] + u * eh;
    const double d2 = (pz - z0) * (pz - z0) + (ph - hmax) * (ph - hmax);
    if (d2 < best) { best = d2; bz = pz; bh = ph; }
  }
  return Vec3(xg - g_.x(), side * bh - g_.y(), bz - g_.z());
}

}  // namespace sl::geo
