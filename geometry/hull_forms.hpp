// Hull forms beyond the box, as sections for geo::SectionHull (hull coordinates: x forward from
// midship, y across, z up from the keel), each with its exact half-breadth h(x, z) where one
// exists, for the hydrostatics of the form itself (geometry/hydrostatics.hpp):
//  - wigley: y = ±B/2 (1 − (2x/L)²)(1 − (ζ/T)²), ζ = z − T ∈ [−T, 0] below the design waterline,
//    wall-sided above it to the deck (Wigley 1934; the ITTC's standard mathematical hull);
//  - barge: a box section with a bilge radius (0: chined) and a straight rake at both ends, the
//    bottom rising linearly over the rake length to the rake height;
//  - ship: a coaster-like form from its form parameters — the classical construction of the
//    sectional-area curve from the prismatic coefficient C_P = C_B / C_M, the length of parallel
//    middle body and the LCB (Lackenby 1950; Harvald, "Resistance and Propulsion of Ships", 1983,
//    ch. 4), with power-law entrance and run A(ξ)/A_M = 1 − ξ^n of prismatic coefficient
//    n/(n + 1) each, and the midship section of a flat bottom and side joined by the bilge radius
//    r = sqrt(2 B T (1 − C_M) / (4 − π)) that gives C_M; every section is the midship section
//    scaled in breadth by A(x)/A_M, wall-sided from the design draft T to the deck;
//  - offsets: a table of half-breadths at stations × waterlines, refined by natural cubic
//    splines along the waterlines and the stations (the table's values kept exactly).
#pragma once
#include "geometry/section_hull.hpp"

#include <functional>
#include <string>
#include <vector>

namespace sl::geo {

struct WigleyParams {
  double L = 2.0, B = 0.2, T = 0.125, D = 0.2;  // length, beam, design draft, depth (keel to deck), m
  int stations = 41, waterlines = 21;           // section points: waterlines below T (+ the deck)
};
Sections wigley_sections(const WigleyParams& p);
double wigley_half_breadth(const WigleyParams& p, double x, double z);

struct BargeParams {
  double L = 2.85, B = 0.472, D = 0.228;
  double bilge_radius = 0.0;  // m; 0: a chined (square) bilge
  double rake_length = 0.0;   // m, along x at each end; 0: no rake
  double rake_height = 0.0;   // m, the bottom's rise at the ends
  int stations = 41, arc_points = 9;
};
Sections barge_sections(const BargeParams& p);

struct ShipParams {
  double L = 2.85, B = 0.472, D = 0.228, T = 0.15;
  double C_B = 0.70, C_M = 0.97;
  double midbody = 0.3;  // length of parallel middle body / L
  double lcb = 0.0;      // LCB forward of midship / L
  int stations = 61, arc_points = 9;
};
// The ship form's entrance and run: their prismatic coefficients and power-law exponents.
struct ShipEnds {
  double C_PE = 0.0, C_PR = 0.0;  // of the entrance (forebody) and the run (afterbody)
  double n_e = 0.0, n_r = 0.0;    // A/A_M = 1 − ξ^n
  double r_bilge = 0.0;           // m
};
// Refusals name the parameter ("C_B / C_M = 1.05: the prismatic coefficient must be < 1").
ShipEnds ship_ends(const ShipParams& p);
Sections ship_sections(const ShipParams& p);
double ship_half_breadth(const ShipParams& p, double x, double z);
double ship_half_breadth(const ShipParams& p, const ShipEnds& e, double x, double z);  // with ship_ends(p)

// A table of offsets: half-breadths y[i][j] at stations x[i] (from aft, any origin) and
// waterlines z[j] (above the keel); refined `refine` times in each direction by natural cubic
// splines (values clamped at >= 0), then given as sections with the hull's midship at x = 0.
struct OffsetTable {
  std::vector<double> x, z;
  std::vector<std::vector<double>> y;
};
Sections offset_sections(const OffsetTable& t, int refine);
// Read an offsets CSV: '#' comments; a header "x, <z_0>, <z_1>, …" naming the waterlines (m above
// the keel); then one line per station: x, then the half-breadths. Throws std::runtime_error
// naming the file, line and what is wrong.
OffsetTable read_offsets_csv(const std::string& path);

}  // namespace sl::geo
