// The box-shaped vessel of Van Hooren's experiments (thesis Appendix A, Figure A.1): length l_v
// along x, beam b_v along y, height h_v along z; body frame origin at the CoG G, which lies KG
// above the keel and IG, JG (along x, y) from the box's centre.
#pragma once
#include "geometry/hull.hpp"

namespace sl::geo {

struct BoxHullParams {
  double l_v = 1.76;   // m, length (x)
  double b_v = 0.47;   // m, beam (y)
  double h_v = 0.228;  // m, height keel to deck (z)
  double KG = 0.162;   // m, G above the keel
  double IG = 0.0;     // m, G's x-offset from the box centre
  double JG = 0.0;     // m, G's y-offset from the box centre (+ toward the water)
};

class BoxHull : public Hull {
 public:
  explicit BoxHull(const BoxHullParams& p);
  const BoxHullParams& params() const { return p_; }
  std::unique_ptr<Hull> clone() const override { return std::make_unique<BoxHull>(*this); }
  std::string name() const override { return "box"; }
  const std::vector<ConvexPiece>& body_pieces() const override { return body_; }
  // The box at the pose (G at x_cog, body-to-internal rotation q).
  ConvexPiece piece_at(const Vec3& x_cog, const Quat& q) const;
  // Body-frame corners; keel = the four bottom corners.
  std::vector<Vec3> keel_points() const override;
  Vec3 left_chine() const override { return Vec3(0.0, lo_.y(), lo_.z()); }
  Vec3 right_chine() const override { return Vec3(0.0, hi_.y(), lo_.z()); }
  Vec3 body_lo() const { return lo_; }  // box corners in the body frame
  Vec3 body_hi() const { return hi_; }

 private:
  BoxHullParams p_;
  Vec3 lo_, hi_;
  std::vector<ConvexPiece> body_;
};

}  // namespace sl::geo
