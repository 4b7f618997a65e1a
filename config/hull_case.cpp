// vessel.hull → geo::Hull (config/hull_case.hpp).
#include "config/hull_case.hpp"

#include "geometry/box_hull.hpp"
#include "geometry/hull_forms.hpp"
#include "geometry/mesh_hull.hpp"
#include "geometry/section_hull.hpp"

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

std::unique_ptr<geo::Hull> hull_from_case(const Case& c) {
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
