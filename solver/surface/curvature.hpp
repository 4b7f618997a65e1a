// Interface curvature by height functions (for the surface-tension term of the free-surface
// pressure condition (2.50), p = p0 + σκ at the interface): in every interface cell, columns of
// 7 cells along the dominant direction of the PLIC normal give heights H (m) at the cell and its
// transverse neighbours (3 columns in 2D, 3×3 in 3D); κ = ∇·n (n out of the water, so κ = 1/R
// for a 2D drop of radius R and 2/R for a sphere) from second-order differences of H:
//   2D: κ = −H''/(1 + H'²)^{3/2}
//   3D: κ = −(H_aa(1 + H_b²) + H_bb(1 + H_a²) − 2 H_ab H_a H_b)/(1 + H_a² + H_b²)^{3/2}
// (invariant under the reflection that makes "water below" of "water above"). Walls act as
// mirrors (90° contact angle). Cells whose columns are incomplete (a closed cell, or no full and
// no empty end) take the mean of the height-function values in their 3×3(×3) neighbourhood
// (failing that, of the interface values so found around them); full cells next to an
// interface cell get that mean too, so every pressure cell with a Dirichlet face has a κ. |κ| is capped at 1/h_min of the cell.
#pragma once
#include "solver/apertures.hpp"
#include "solver/surface/vof.hpp"

namespace sl {

struct CurvatureStats {
  int height_function = 0;  // interface cells with complete columns
  int averaged = 0;         // cells given the mean of neighbouring height-function values
  int none = 0;             // interface cells without any height-function value nearby (κ = 0)
};

// κ (1/m) in interface cells and their neighbours, 0 elsewhere. Needs the PLIC normals of
// `vof` (reconstruct) for the column direction. `scratch` is a cell work field; after the call it holds
// nothing of use.
CurvatureStats interface_curvature(const Grid& g, const Apertures& ap, const Vof& vof, Field& kappa, Field& scratch);

}  // namespace sl
