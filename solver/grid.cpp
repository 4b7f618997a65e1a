// Construction of uniform and stretched axes and the staggered grid's storage layout.
#include "solver/grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sl {

Axis Axis::from_faces(std::vector<double> faces, bool periodic) {
  if (faces.size() < 2) throw std::invalid_argument("Axis: need at least one cell");
  for (std::size_t i = 1; i < faces.size(); ++i)
    if (!(faces[i] > faces[i - 1])) throw std::invalid_argument("Axis: faces must increase strictly");
  Axis a;
  a.n_ = static_cast<int>(faces.size()) - 1;
  a.periodic_ = periodic;
  a.f_.assign(faces.size() + 2 * ng, 0.0);
  for (std::size_t i = 0; i < faces.size(); ++i) a.f_[i + ng] = faces[i];
  // Ghost widths: wrap the cells at the other end (periodic) or mirror the boundary cells,
  // with indices taken modulo / clamped to n so that a single-cell axis (2D runs) works.
  const int n = a.n_;
  auto width = [&](int i) {
    const auto u = static_cast<std::size_t>(i);
    return faces[u + 1] - faces[u];
  };
  for (int g = 1; g <= ng; ++g) {
    const std::size_t lo = static_cast<std::size_t>(ng - g), hi = static_cast<std::size_t>(ng + n + g);
    const double w_lo = periodic ? width(((n - g) % n + n) % n) : width(std::min(g - 1, n - 1));
    const double w_hi = periodic ? width((g - 1) % n) : width(std::max(n - g, 0));
    a.f_[lo] = a.f_[lo + 1] - w_lo;
    a.f_[hi] = a.f_[hi - 1] + w_hi;
  }
  return a;
}

Axis Axis::slab(const Axis& whole, int i0, int i1, bool periodic) {
  if (i0 < 0 || i1 > whole.n() || i1 <= i0) throw std::invalid_argument("Axis::slab: need 0 <= i0 < i1 <= n");
  Axis a;
  a.n_ = i1 - i0;
  a.periodic_ = periodic;
  a.f_.resize(static_cast<std::size_t>(a.n_ + 1 + 2 * ng));
  for (int i = -ng; i <= a.n_ + ng; ++i) a.f_[static_cast<std::size_t>(i + ng)] = whole.face(i0 + i);
  return a;
}

Axis Axis::uniform(int n, double lo, double hi, bool periodic) {
  if (n < 1 || !(hi > lo)) throw std::invalid_argument("Axis::uniform: need n >= 1 and hi > lo");
  std::vector<double> f(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) f[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / n;
  f.back() = hi;
  return from_faces(std::move(f), periodic);
}

Axis Axis::stretched(int n, double lo, double hi, double ratio, bool periodic) {
  if (n < 1 || !(hi > lo) || !(ratio > 0)) throw std::invalid_argument("Axis::stretched: bad arguments");
  if (std::abs(ratio - 1.0) < 1e-14) return uniform(n, lo, hi, periodic);
  // widths h0 * ratio^i summing to hi - lo
  const double h0 = (hi - lo) * (ratio - 1.0) / (std::pow(ratio, n) - 1.0);
  std::vector<double> f(static_cast<std::size_t>(n) + 1);
  f[0] = lo;
  double h = h0;
  for (int i = 1; i <= n; ++i, h *= ratio) f[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(i - 1)] + h;
  f.back() = hi;
  return from_faces(std::move(f), periodic);
}

double Axis::min_h() const {
  double m = 1e300;
  for (int i = 0; i < n_; ++i) m = std::min(m, h(i));
  return m;
}
double Axis::max_h() const {
  double m = 0;
  for (int i = 0; i < n_; ++i) m = std::max(m, h(i));
  return m;
}
int Axis::locate(double x) const {
  const auto b = f_.begin() + ng, e = f_.begin() + ng + n_ + 1;
  int i = static_cast<int>(std::upper_bound(b, e, x) - b) - 1;
  return std::clamp(i, 0, n_ - 1);
}

Grid::Grid(Axis x, Axis y, Axis z) : ax_{std::move(x), std::move(y), std::move(z)} {
  sx_ = static_cast<std::size_t>(nx() + 2 * ng);
  sy_ = static_cast<std::size_t>(ny() + 2 * ng);
  size_ = sx_ * sy_ * static_cast<std::size_t>(nz() + 2 * ng);
}

std::string Grid::describe() const {
  std::ostringstream s;
  s << nx() << " x " << ny() << " x " << nz() << " cells, domain [" << x().lo() << ", " << x().hi() << "] x ["
    << y().lo() << ", " << y().hi() << "] x [" << z().lo() << ", " << z().hi() << "] m";
  return s.str();
}

}  // namespace sl
