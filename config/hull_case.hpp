// The hull a case describes (vessel.hull and its keys), built for the run (app/case_setup.cpp)
// and for the checks of the case (config/case.cpp), so that both accept the same hulls.
#pragma once
#include "config/case.hpp"
#include "geometry/hull.hpp"

#include <array>
#include <functional>
#include <vector>
#include <memory>
#include <string_view>

namespace sl::config {

// The keys that shape one hull form, and the forms that read each.
struct HullKey {
  std::string_view key;
  std::string_view forms;  // e.g. "wigley, ship"
};
inline constexpr std::array<HullKey, 15> kHullFormKeys = {{
    {"vessel.stl", "stl"},
    {"vessel.stl_units", "stl"},
    {"vessel.stl_origin", "stl"},
    {"vessel.T", "wigley, ship"},
    {"vessel.C_B", "ship"},
    {"vessel.C_M", "ship"},
    {"vessel.midbody", "ship"},
    {"vessel.lcb", "ship"},
    {"vessel.bilge_radius", "barge"},
    {"vessel.rake_length", "barge"},
    {"vessel.rake_height", "barge"},
    {"vessel.offsets", "offsets"},
    {"vessel.refine", "offsets"},
    {"vessel.stations", "wigley, barge, ship"},
    {"vessel.section_points", "wigley, barge, ship"},
}};
// Does form `hull` read `key`?
bool hull_reads(const HullKey& k, std::string_view hull);

// The hull of vessel.hull with G at (vessel.IG, vessel.JG, vessel.KG) from midship, centreline and
// keel. vessel.offsets and vessel.stl must be absolute paths or relative to the working directory
// (the checks make them absolute). Throws std::invalid_argument (a form's parameters) or std::runtime_error (the
// offsets file) with the reason.
std::unique_ptr<geo::Hull> hull_from_case(const Case& c);

// The exact half-breadth h(x, z) of the form (hull coordinates, midship x = 0, keel z = 0) where
// it has one (wigley, ship), with the kinks the quadrature should split at; empty otherwise.
struct HullForm {
  std::function<double(double, double)> h;
  double x_lo = 0.0, x_hi = 0.0;
  std::vector<double> x_breaks, z_breaks;
};
HullForm hull_form(const Case& c);

// May the 2D flow models take a slice of this hull for the whole of it (strip theory)? A box's or a
// barge's midship section is its section over the slice; a fine-ended form's is not.
inline bool hull_is_prismatic(std::string_view hull) { return hull == "box" || hull == "barge"; }

}  // namespace sl::config
