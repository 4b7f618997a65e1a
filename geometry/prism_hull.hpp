// A hull made of one right prism along x of a regular polygon (geo::polygon_prism): a circular
// cylinder section for validation cases (e.g. the free heave decay, validation/free_decay). Body
// frame origin = G = the prism's axis at its mid-length.
#pragma once
#include "geometry/hull.hpp"

namespace sl::geo {

class PrismHull : public Hull {
 public:
  // `sides` sides (flats facing ±y and ±z when sides % 4 == 0), vertex radius R, |x| <= half_len.
  PrismHull(int sides, double R, double half_len);
  std::unique_ptr<Hull> clone() const override { return std::make_unique<PrismHull>(*this); }
  std::string name() const override { return "prism"; }
  const std::vector<ConvexPiece>& body_pieces() const override { return body_; }
  // The lowest corners (the bottom flat's, at both ends when sides % 4 == 0).
  std::vector<Vec3> keel_points() const override;
  // The widest points of the section x = 0, at mid-depth z = 0 (a circle has no chine; these
  // stand in for it in the quay-contact events): (0, ∓apothem, 0) for sides % 4 == 0.
  Vec3 left_chine() const override { return Vec3(0.0, -half_width_, 0.0); }
  Vec3 right_chine() const override { return Vec3(0.0, half_width_, 0.0); }

 private:
  std::vector<ConvexPiece> body_;
  std::vector<Vec3> corners_;
  double half_width_ = 0.0;
};

}  // namespace sl::geo
