// vessel.hull → geo::Hull (config/hull_case.hpp).
#include "config/hull_case.hpp"

#include "geometry/box_hull.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/mesh_hull.hpp"
#include "geometry/section_hull.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

namespace sl::config {

bool hull_reads(const HullKey& k, std::string_view hull) {
  std::string_view f = k.forms;
  while (!f.empty()) {
    const auto comma = f.find(',');
    const std::string_view w = f.substr(0, comma);
    if (w == hull) return true;
    if (comma == std::string_view::npos) break;
    f = f.substr(comma + 2);  // ", "
  }
  return false;
}

namespace {
geo::WigleyParams wigley_params(const Case& c) {
  geo::WigleyParams p;
  p.L = c.f("vessel.l_v");
  p.B = c.f("vessel.b_v");
  p.D = c.f("vessel.h_v");
  p.T = c.f("vessel.T");
  p.stations = static_cast<int>(c.i("vessel.stations"));
  p.waterlines = static_cast<int>(c.i("vessel.section_points"));
  return p;
}
geo::ShipParams ship_params(const Case& c) {
  geo::ShipParams p;
  p.L = c.f("vessel.l_v");
  p.B = c.f("vessel.b_v");
  p.D = c.f("vessel.h_v");
  p.T = c.f("vessel.T");
  p.C_B = c.f("vessel.C_B");
  p.C_M = c.f("vessel.C_M");
  p.midbody = c.f("vessel.midbody");
  p.lcb = c.f("vessel.lcb");
  p.stations = static_cast<int>(c.i("vessel.stations"));
  p.arc_points = static_cast<int>(c.i("vessel.section_points"));
  return p;
}
}  // namespace

namespace {
std::unique_ptr<geo::Hull> build_hull(const Case& c);

// What the hull depends on: its keys' values, and a file's size and time for offsets and stl.
std::string hull_key(const Case& c) {
  std::string k = c.s("vessel.hull");
  auto num = [&](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "|%.17g", v);
    k += b;
  };
  for (const char* f : {"vessel.l_v", "vessel.b_v", "vessel.h_v", "vessel.IG", "vessel.JG", "vessel.KG"}) num(c.f(f));
  for (const HullKey& h : kHullFormKeys) {
    if (!hull_reads(h, c.s("vessel.hull"))) continue;
    const KeyDecl* d = find_decl(h.key);
    if (!d) continue;
    if (d->type == Type::Float) {
      num(c.f(h.key));
    } else if (d->type == Type::Int) {
      num(static_cast<double>(c.i(h.key)));
    } else {
      const std::string& v = c.s(h.key);
      k.push_back('|');
      k.append(v);
      if (h.key == std::string_view("vessel.offsets") || h.key == std::string_view("vessel.stl")) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(v, ec);
        num(ec ? 0.0 : static_cast<double>(size));
        const auto time = std::filesystem::last_write_time(v, ec);
        num(ec ? 0.0 : static_cast<double>(time.time_since_epoch().count()));
      }
    }
  }
  return k;
}
}  // namespace

std::unique_ptr<geo::Hull> hull_from_case(const Case& c) {
  // The checks, the derived defaults and the run each ask for the hull of a case: the last one
  // built (per thread) is kept and copied while its keys are unchanged.
  thread_local std::string last_key;
  thread_local std::unique_ptr<geo::Hull> last;
  const std::string key = hull_key(c);
  if (!last || key != last_key) {
    last.reset();
    last = build_hull(c);
    last_key = key;
  }
  return last->clone();
}

namespace {
std::unique_ptr<geo::Hull> build_hull(const Case& c) {
  const std::string& form = c.s("vessel.hull");
  const double L = c.f("vessel.l_v"), B = c.f("vessel.b_v"), D = c.f("vessel.h_v");
  const Vec3 G(c.f("vessel.IG"), c.f("vessel.JG"), c.f("vessel.KG"));
  const int stations = static_cast<int>(c.i("vessel.stations"));
  const int points = static_cast<int>(c.i("vessel.section_points"));
  if (form == "box") {
    geo::BoxHullParams h;
    h.l_v = L;
    h.b_v = B;
    h.h_v = D;
    h.KG = G.z();
    h.IG = G.x();
    h.JG = G.y();
    return std::make_unique<geo::BoxHull>(h);
  }
  geo::Sections s;
  if (form == "wigley") {
    s = geo::wigley_sections(wigley_params(c));
  } else if (form == "barge") {
    geo::BargeParams p;
    p.L = L;
    p.B = B;
    p.D = D;
    p.bilge_radius = c.f("vessel.bilge_radius");
    p.rake_length = c.f("vessel.rake_length");
    p.rake_height = c.f("vessel.rake_height");
    p.stations = stations;
    p.arc_points = points;
    s = geo::barge_sections(p);
  } else if (form == "ship") {
    s = geo::ship_sections(ship_params(c));
  } else if (form == "offsets") {
    s = geo::offset_sections(geo::read_offsets_csv(c.s("vessel.offsets")), static_cast<int>(c.i("vessel.refine")));
  } else if (form == "stl") {
    const std::string& u = c.s("vessel.stl_units");
    const double scale = u == "mm" ? 1e-3 : u == "cm" ? 1e-2 : u == "in" ? 0.0254 : u == "ft" ? 0.3048 : 1.0;
    geo::TriMesh m = geo::read_stl(c.s("vessel.stl"), scale);
    if (c.s("vessel.stl_origin") == "auto") {
      const geo::Aabb b = m.bounds();
      const Vec3 o(0.5 * (b.lo.x() + b.hi.x()), 0.5 * (b.lo.y() + b.hi.y()), b.lo.z());
      for (Vec3& v : m.v) v -= o;
    }
    return std::make_unique<geo::MeshHull>("stl", std::move(m), G);
  } else {
    throw std::invalid_argument("vessel.hull = \"" + form + "\" is not a hull form");
  }
  return std::make_unique<geo::SectionHull>(form, std::move(s), G);
}

}  // namespace

HullForm hull_form(const Case& c) {
  HullForm f;
  const std::string& form = c.s("vessel.hull");
  const double L = c.f("vessel.l_v");
  f.x_lo = -0.5 * L;
  f.x_hi = 0.5 * L;
  if (form == "wigley") {
    const geo::WigleyParams p = wigley_params(c);
    f.h = [p](double x, double z) { return geo::wigley_half_breadth(p, x, z); };
    f.z_breaks = {p.T};
  } else if (form == "ship") {
    const geo::ShipParams p = ship_params(c);
    const geo::ShipEnds e = geo::ship_ends(p);
    f.h = [p, e](double x, double z) { return geo::ship_half_breadth(p, e, x, z); };
    f.x_breaks = {-0.5 * p.midbody * L, 0.5 * p.midbody * L};
    f.z_breaks = {e.r_bilge, p.T};
  }
  return f;
}

}  // namespace sl::config
