// Hydrostatics of any hull (geo::Hull, exact for its pieces): the upright properties at a draft,
// the floating draft and trim at a mass and centre of gravity, and the GZ curve at that
// displacement. Hull coordinates as geo::SectionHull's (x forward, y across, z up from the keel);
// the water is at z = T in the upright hull frame, density rho.
#pragma once
#include "geometry/hull.hpp"

#include <functional>
#include <vector>

namespace sl::geo {

struct Upright {
  double T = 0.0;               // draft (keel to waterline), m
  double volume = 0.0;          // ∇, m³
  Vec3 B = Vec3::Zero();        // centre of buoyancy (LCB = B.x, KB = B.z), hull coordinates
  double waterplane_area = 0.0; // A_wp, m²
  double LCF = 0.0;             // x of the waterplane's centroid, m
  double I_T = 0.0, I_L = 0.0;  // waterplane second moments about its centroid's x and y axes, m⁴
  double BM_T() const { return volume > 0 ? I_T / volume : 0.0; }
  double BM_L() const { return volume > 0 ? I_L / volume : 0.0; }
};

// The hull's body frame is its hull frame moved to G (g_hull); these place the hull in the
// water by that offset (identity rotation: upright, even keel).
Upright upright_at(const Hull& hull, const Vec3& g_hull, double T);

// The draft at which the upright, even-keel hull displaces `volume` (bisection to round-off).
double draft_for_volume(const Hull& hull, const Vec3& g_hull, double volume);

// Floating position at displacement ∇ = m/ρ with G at g_hull: free in heave and pitch (Newton on
// the volume and the longitudinal moment), upright.
struct Floating {
  double z_G = 0.0;         // height of G above the water plane, m (negative: G below it)
  double trim = 0.0;        // pitch angle, rad (+: bow down)
  double T_mid = 0.0, T_aft = 0.0, T_fore = 0.0;  // drafts at midship and the hull's ends, m
  int iterations = 0;
  bool converged = false;
};
Floating float_at(const Hull& hull, const Vec3& g_hull, double volume);

// The righting lever GZ(φ) at heel φ (rad, about the x axis, +: starboard up), at the
// displacement `volume` and the trim held at `trim`: the hull sinks until it displaces `volume`,
// GZ is the horizontal distance from G to the centre of buoyancy (+: righting).
struct GzPoint {
  double phi = 0.0, GZ = 0.0, z_G = 0.0;
};
GzPoint gz_at(const Hull& hull, double volume, double trim, double phi);

// The wall-sided formula GZ = sin φ (GM + ½ BM_T tan² φ), exact for a wall-sided hull until the
// deck edge immerses or the bilge emerges.
inline double gz_wall_sided(double GM, double BM_T, double phi) {
  const double t = std::tan(phi);
  return std::sin(phi) * (GM + 0.5 * BM_T * t * t);
}

// Upright properties of an analytic half-breadth h(x, z) on x ∈ [x_lo, x_hi], z ∈ [0, T], by
// Gauss–Legendre quadrature, 16 points on each of `panels` panels between consecutive breaks
// of each direction (the form's kinks: the ends of a parallel middle body, a bilge radius):
// exact for polynomial forms such as the Wigley hull.
Upright upright_form(const std::function<double(double, double)>& h, double x_lo, double x_hi, double T,
                     std::vector<double> x_breaks = {}, std::vector<double> z_breaks = {}, int panels = 8);

}  // namespace sl::geo
