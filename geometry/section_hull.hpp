// A hull given by its transverse sections, the naval architect's way: at each station x_i a
// half-breadth polyline (z_ij, h_ij), j = 0 … n−1, from the keel (j = 0) up to the deck
// (j = n−1), symmetric about the centreline y = 0. Between two stations and two neighbouring
// points the surface is the two triangles of the quad (a, b, c), (a, c, d) on which the
// half-breadth h is linear in (x, z); over each triangle T of the (x, z) plane the hull is the
// convex piece {(x, z) ∈ T, |y| <= h_T(x, z)}. These pieces tile the hull with disjoint
// interiors, so the apertures, hydrostatic cuts and overlaps of geo::Hull are exact for the
// piecewise-linear surface and continuous as the hull moves (thesis 3.2.1). The planes two pieces
// share are marked interior (ConvexPiece::interior).
#pragma once
#include "geometry/hull.hpp"

#include <string>
#include <vector>

namespace sl::geo {

// Hull coordinates: x along the length (+ forward), y across (centreline 0), z up from the keel.
struct Sections {
  std::vector<double> x;               // stations, strictly increasing, m
  std::vector<std::vector<double>> z;  // z[i][j]: point j of station i, non-decreasing in j, m
  std::vector<std::vector<double>> h;  // h[i][j] >= 0: half-breadth there, m
};

// Where the sections are refused: "station 3: z decreases at point 5", or "" if they are valid
// (at least 2 stations, 2 points each, the same count at every station, finite values).
std::string check_sections(const Sections& s);

class SectionHull : public Hull {
 public:
  // G at hull coordinates g_hull; the body frame is the hull frame moved to G.
  SectionHull(std::string name, Sections s, const Vec3& g_hull);
  std::unique_ptr<Hull> clone() const override { return std::make_unique<SectionHull>(*this); }
  std::string name() const override { return name_; }
  const std::vector<ConvexPiece>& body_pieces() const override { return body_; }
  const Sections& sections() const { return s_; }
  const Vec3& g_hull() const { return g_; }
  // The lowest corners of the pieces (body frame).
  std::vector<Vec3> keel_points() const override;
  // In the section through G (x_body = 0, the sections interpolated linearly between the stations
  // around it): the point of its outline nearest the lower outboard corner (∓B_max/2 at the keel)
  // of the section's bounding rectangle — the chine of a box or a chined barge, the turn of the
  // bilge of a round-bilged form.
  Vec3 left_chine() const override { return chine(-1.0); }
  Vec3 right_chine() const override { return chine(1.0); }

 private:
  Vec3 chine(double side) const;
  std::string name_;
  Sections s_;
  Vec3 g_;
  std::vector<ConvexPiece> body_;
};

}  // namespace sl::geo
