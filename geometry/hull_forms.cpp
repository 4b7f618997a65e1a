// Wigley, barge, ship and offset-table hull forms as sections (geometry/hull_forms.hpp).
#include "geometry/hull_forms.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sl::geo {

namespace {

std::vector<double> uniform(double a, double b, int n) {
  if (n < 2) return {a, b};
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = a + (b - a) * i / (n - 1);
  v.back() = b;
  return v;
}

// Uniform stations with the given kinks of the form added (each kept once).
std::vector<double> stations_with(double L, int n, std::vector<double> kinks) {
  std::vector<double> x = uniform(-0.5 * L, 0.5 * L, n);
  const double tol = 1e-9 * L;
  for (double k : kinks) {
    if (k <= -0.5 * L + tol || k >= 0.5 * L - tol) continue;
    bool have = false;
    for (double s : x) have = have || std::abs(s - k) < tol;
    if (!have) x.push_back(k);
  }
  std::sort(x.begin(), x.end());
  return x;
}

void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// A natural cubic spline through (t_k, v_k), evaluated at s.
class NaturalSpline {
 public:
  NaturalSpline(std::vector<double> t, std::vector<double> v) : t_(std::move(t)), v_(std::move(v)), m_(t_.size(), 0.0) {
    const std::size_t n = t_.size();
    if (n < 3) return;  // linear
    // second derivatives m: tridiagonal system (Thomas), m_0 = m_{n−1} = 0
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
      const double r = (v_[i + 1] - v_[i]) / h1 - (v_[i] - v_[i - 1]) / h0;
      const double den = b - a * c[i - 1];
      c[i] = cc / den;
      d[i] = (r - a * d[i - 1]) / den;
    }
    for (std::size_t i = n - 2; i >= 1; --i) m_[i] = d[i] - c[i] * m_[i + 1];
  }
  double operator()(double s) const {
    std::size_t i = 0;
    while (i + 2 < t_.size() && s > t_[i + 1]) ++i;
    const double h = t_[i + 1] - t_[i], a = (t_[i + 1] - s) / h, b = (s - t_[i]) / h;
    return a * v_[i] + b * v_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6.0;
  }

 private:
  std::vector<double> t_, v_, m_;
};

std::vector<double> refined(const std::vector<double>& t, int refine) {
  std::vector<double> r;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    for (int k = 0; k < refine; ++k) r.push_back(t[i] + (t[i + 1] - t[i]) * k / refine);
  r.push_back(t.back());
  return r;
}

}  // namespace

double wigley_half_breadth(const WigleyParams& p, double x, double z) {
  const double ex = 1.0 - std::pow(2.0 * x / p.L, 2);
  const double zeta = std::min(z, p.T) - p.T;
  return std::max(0.0, 0.5 * p.B * ex * (1.0 - std::pow(zeta / p.T, 2)));
}

Sections wigley_sections(const WigleyParams& p) {
  need(p.L > 0 && p.B > 0 && p.T > 0, "wigley: L, B and T must be > 0");
  need(p.D >= p.T, "wigley: the depth D = " + num(p.D) + " m is below the design draft T = " + num(p.T) + " m");
  need(p.stations >= 3 && p.waterlines >= 2, "wigley: at least 3 stations and 2 waterlines");
  Sections s;
  s.x = uniform(-0.5 * p.L, 0.5 * p.L, p.stations);
  std::vector<double> z = uniform(0.0, p.T, p.waterlines);
  if (p.D > p.T * (1.0 + 1e-12)) z.push_back(p.D);  // wall-sided to the deck
  for (double x : s.x) {
    s.z.push_back(z);
    std::vector<double> h;
    for (double zz : z) h.push_back(wigley_half_breadth(p, x, zz));
    s.h.push_back(std::move(h));
  }
  return s;
}

Sections barge_sections(const BargeParams& p) {
  need(p.L > 0 && p.B > 0 && p.D > 0, "barge: L, B and D must be > 0");
  need(p.bilge_radius >= 0 && p.bilge_radius <= 0.5 * p.B, "barge: the bilge radius must lie in [0, B/2]");
  need(p.rake_length >= 0 && p.rake_length <= 0.5 * p.L, "barge: the rake length must lie in [0, L/2]");
  need(p.rake_height >= 0 && p.rake_height + p.bilge_radius < p.D,
       "barge: the rake height plus the bilge radius must stay below the depth D = " + num(p.D) + " m");
  need(p.stations >= 2 && p.arc_points >= 2, "barge: at least 2 stations and 2 bilge points");
  const double x_rake = 0.5 * p.L - p.rake_length;
  Sections s;
  s.x = p.rake_length > 0 ? stations_with(p.L, p.stations, {-x_rake, x_rake}) : uniform(-0.5 * p.L, 0.5 * p.L, p.stations);
  const double r = p.bilge_radius;
  for (double x : s.x) {
    const double zk = p.rake_length > 0 ? p.rake_height * std::clamp((std::abs(x) - x_rake) / p.rake_length, 0.0, 1.0) : 0.0;
    std::vector<double> z, h;
    if (r > 0.0) {
      for (int k = 0; k < p.arc_points; ++k) {
        const double th = 0.5 * std::numbers::pi * k / (p.arc_points - 1);
        z.push_back(zk + r - r * std::cos(th));
        h.push_back(0.5 * p.B - r + r * std::sin(th));
      }
    } else {
      z.push_back(zk);
      h.push_back(0.5 * p.B);
    }
    z.push_back(p.D);
    h.push_back(0.5 * p.B);
    s.z.push_back(std::move(z));
    s.h.push_back(std::move(h));
  }
  return s;
}

ShipEnds ship_ends(const ShipParams& p) {
  need(p.L > 0 && p.B > 0 && p.T > 0 && p.D >= p.T, "ship: L, B, T > 0 and the depth D >= the design draft T");
  need(p.C_M > 0 && p.C_M <= 1, "ship: the midship coefficient C_M must lie in (0, 1]");
  need(p.C_B > 0 && p.C_B <= p.C_M, "ship: the block coefficient C_B must lie in (0, C_M]");
  need(p.midbody >= 0 && p.midbody < 1, "ship: the parallel middle body must lie in [0, 1) of L");
  ShipEnds e;
  e.r_bilge = std::sqrt(2.0 * p.B * p.T * (1.0 - p.C_M) / (4.0 - std::numbers::pi));
  need(e.r_bilge <= std::min(p.T, 0.5 * p.B),
       "ship: C_M = " + num(p.C_M) + " needs a bilge radius " + num(e.r_bilge) + " m larger than the draft or half the beam");
  const double C_P = p.C_B / p.C_M;
  const double c = (C_P - p.midbody) / (1.0 - p.midbody);  // mean prismatic coefficient of the ends
  need(c > 0.05 && c < 0.95, "ship: C_P = C_B/C_M = " + num(C_P) + " with a parallel middle body of " + num(p.midbody) +
                                 " L leaves the ends a prismatic coefficient of " + num(c) + " (must lie in (0.05, 0.95))");
  const double Le = 0.5 * (1.0 - p.midbody) * p.L, xf = 0.5 * p.midbody * p.L;
  // LCB / L of the sectional-area curve for end prismatics (c + δ forward, c − δ aft)
  auto lcb_of = [&](double d) {
    const double ce = c + d, cr = c - d;
    const double ne = ce / (1.0 - ce), nr = cr / (1.0 - cr);
    const double mom = Le * (xf * ce + Le * (0.5 - 1.0 / (ne + 2.0))) - Le * (xf * cr + Le * (0.5 - 1.0 / (nr + 2.0)));
    const double area = p.midbody * p.L + Le * (ce + cr);
    return mom / area / p.L;
  };
  const double dmax = std::min(c - 0.02, 0.98 - c);
  const double lo_lcb = lcb_of(-dmax), hi_lcb = lcb_of(dmax);
  need(p.lcb >= lo_lcb && p.lcb <= hi_lcb, "ship: the LCB " + num(p.lcb) + " L is out of reach of this form (" +
                                               num(lo_lcb) + " … " + num(hi_lcb) + " L)");
  double a = -dmax, b = dmax;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    (lcb_of(m) < p.lcb ? a : b) = m;
  }
  const double d = 0.5 * (a + b);
  e.C_PE = c + d;
  e.C_PR = c - d;
  e.n_e = e.C_PE / (1.0 - e.C_PE);
  e.n_r = e.C_PR / (1.0 - e.C_PR);
  return e;
}

namespace {
// A(x)/A_M of the ship form.
double ship_area_ratio(const ShipParams& p, const ShipEnds& e, double x) {
  const double Le = 0.5 * (1.0 - p.midbody) * p.L, xf = 0.5 * p.midbody * p.L;
  const double ax = std::abs(x);
  if (ax <= xf) return 1.0;
  const double xi = std::min(1.0, (ax - xf) / Le);
  return 1.0 - std::pow(xi, x > 0 ? e.n_e : e.n_r);
}
double midship_half_breadth(const ShipParams& p, double r, double z) {
  z = std::clamp(z, 0.0, p.T);
  if (z >= r) return 0.5 * p.B;
  return 0.5 * p.B - r + std::sqrt(std::max(0.0, r * r - (r - z) * (r - z)));
}
}  // namespace

double ship_half_breadth(const ShipParams& p, const ShipEnds& e, double x, double z) {
  return ship_area_ratio(p, e, x) * midship_half_breadth(p, e.r_bilge, z);
}
double ship_half_breadth(const ShipParams& p, double x, double z) { return ship_half_breadth(p, ship_ends(p), x, z); }

Sections ship_sections(const ShipParams& p) {
  const ShipEnds e = ship_ends(p);
  need(p.stations >= 3 && p.arc_points >= 2, "ship: at least 3 stations and 2 bilge points");
  const double xf = 0.5 * p.midbody * p.L;
  Sections s;
  s.x = stations_with(p.L, p.stations, {-xf, xf});
  std::vector<double> z{0.0}, hm{0.5 * p.B - e.r_bilge};
  const double r = e.r_bilge;
  if (r > 0.0) {
    z.clear();
    hm.clear();
    for (int k = 0; k < p.arc_points; ++k) {
      const double th = 0.5 * std::numbers::pi * k / (p.arc_points - 1);
      z.push_back(r - r * std::cos(th));
      hm.push_back(0.5 * p.B - r + r * std::sin(th));
    }
  }
  if (p.T > z.back() * (1.0 + 1e-12)) { z.push_back(p.T); hm.push_back(0.5 * p.B); }
  if (p.D > z.back() * (1.0 + 1e-12)) { z.push_back(p.D); hm.push_back(0.5 * p.B); }
  for (double x : s.x) {
    const double g = ship_area_ratio(p, e, x);
    std::vector<double> h;
    for (double v : hm) h.push_back(g * v);
    s.z.push_back(z);
    s.h.push_back(std::move(h));
  }
  return s;
}

Sections offset_sections(const OffsetTable& t, int refine) {
  need(refine >= 1, "offsets: refine must be >= 1");
  need(t.x.size() >= 2 && t.z.size() >= 2, "offsets: at least 2 stations and 2 waterlines");
  const std::vector<double> xr = refined(t.x, refine), zr = refined(t.z, refine);
  // along the waterlines (z) at every table station, then along the stations (x)
  std::vector<std::vector<double>> by_z(t.x.size(), std::vector<double>(zr.size()));
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    const NaturalSpline sp(t.z, t.y[i]);
    for (std::size_t j = 0; j < zr.size(); ++j) by_z[i][j] = sp(zr[j]);
  }
  Sections s;
  const double mid = 0.5 * (t.x.front() + t.x.back());
  for (double x : xr) s.x.push_back(x - mid);
  s.z.assign(xr.size(), zr);
  s.h.assign(xr.size(), std::vector<double>(zr.size()));
  for (std::size_t j = 0; j < zr.size(); ++j) {
    std::vector<double> col(t.x.size());
    for (std::size_t i = 0; i < t.x.size(); ++i) col[i] = by_z[i][j];
    const NaturalSpline sp(t.x, col);
    for (std::size_t i = 0; i < xr.size(); ++i) s.h[i][j] = std::max(0.0, sp(xr[i]));
  }
  return s;
}

OffsetTable read_offsets_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the offsets file");
  OffsetTable t;
  std::string line;
  int ln = 0;
  bool header = false;
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ":" + std::to_string(ln) + ": " + what); };
  auto split = [&](const std::string& l) {
    std::vector<double> v;
    std::stringstream ss(l);
    std::string cell;
    bool first = true;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
      const std::string c = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
      if (!header && first) { first = false; continue; }  // the header's "x"
      first = false;
      std::size_t used = 0;
      double d = 0.0;
      try {
        d = std::stod(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != c.size() || !std::isfinite(d)) fail("'" + c + "' is not a number");
      v.push_back(d);
    }
    return v;
  };
  while (std::getline(in, line)) {
    ++ln;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    if (!header) {
      t.z = split(line);
      header = true;
      if (t.z.size() < 2) fail("the header needs x and at least 2 waterlines");
      for (std::size_t j = 1; j < t.z.size(); ++j)
        if (!(t.z[j] > t.z[j - 1])) fail("the waterlines must increase");
      if (t.z.front() != 0.0) fail("the first waterline must be the keel, z = 0 (the waterlines are heights above it)");
      continue;
    }
    std::vector<double> row = split(line);
    if (row.size() != t.z.size() + 1)
      fail(std::to_string(row.size()) + " values where the header has x and " + std::to_string(t.z.size()) + " waterlines");
    if (!t.x.empty() && !(row[0] > t.x.back())) fail("the stations x must increase");
    for (std::size_t j = 1; j < row.size(); ++j)
      if (row[j] < 0.0) fail("negative half-breadth " + num(row[j]));
    t.x.push_back(row[0]);
    t.y.emplace_back(row.begin() + 1, row.end());
  }
  ln = 0;
  if (!header) fail("no header line (x, z_0, z_1, ...)");
  if (t.x.size() < 2) fail("at least 2 stations are needed");
  return t;
}

}  // namespace sl::geo
