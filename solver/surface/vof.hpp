// Volume of fluid on the cut-cell grid (thesis 3.2.1): the fluid fraction F_s ∈ [0, F_b] of each
// cell, its PLIC reconstruction (height-function normals where they exist, Youngs elsewhere),
// free-surface labels E/S/F and velocity labels FF…EB, and geometric conservative advection
// (Weymouth & Yue 2010 operator splitting) of (2.52).
// Cut cells: the open volume is F_b·V and fluxes pass the open part A_f·S_f of each face; the
// reconstruction works on the uncut cube with an equivalent fraction c (the height fraction of the
// level that holds F_s in the cell's open part, computed from the exact clipped volumes), so a level
// surface through quay, talus and slope cells stays exactly level; the swept-slab fraction of the
// donor's plane is applied to the open face. Violations of [0, F_b] that this approximation (or the
// small-cell CFL) creates are redistributed to neighbours conservatively.
#pragma once
#include "geometry/convex.hpp"
#include "solver/apertures.hpp"
#include "solver/comm.hpp"
#include "solver/field.hpp"
#include "solver/surface/plic_kernels.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace sl {

// Free-surface cell labels (thesis 3.2.1). kCellX: closed cell (F_b = 0), no fluid possible.
enum SurfaceCellLabel : std::uint8_t { kCellE = 0, kCellS = 1, kCellF = 2, kCellX = 3 };
// Free-surface velocity labels (thesis 3.2.1): the pair of cell labels on either side of a face,
// B meaning a closed side (solid or X cell, wall, or a face with aperture 0).
enum SurfaceFaceLabel : std::uint8_t {
  kFaceFF = 0, kFaceFS, kFaceSS, kFaceSE, kFaceEE, kFaceFB, kFaceSB, kFaceEB, kFaceBB
};
const char* face_label_name(SurfaceFaceLabel l);

struct VofOptions {
  // A cell is E (empty) when F_s <= empty_tol · F_b (relative to its open volume).
  double empty_tol = 1e-10;
  // Cells whose normalised fraction lies within this of 0 or 1 have no interface plane.
  double plane_tol = 1e-12;
  // Violations of [0, F_b] larger than this (absolute, in F_s units) are redistributed to the
  // face neighbours after each step, conserving Σ F_s V exactly (round-off).
  double clamp_tol = 1e-14;
  // Use height-function normals where a 7-cell column exists (else only Youngs).
  bool height_functions = true;
  // Cells holding within this fraction of their open volume count as full (and within it of
  // nothing as empty) for the reconstruction, F_s itself untouched. 0 for a fixed solid; a moving
  // hull's flow sets 1e-6: the water a hull squeezes or draws leaves deficits of that order in
  // cells under water, and in a cut cell under the hull's bottom a nearly full cell would get the
  // level of its open part, low in the uncut cube, and a dry centre (no pressure under the hull).
  double full_tol = 0.0;
  // Minimum open fraction of a cell taking part in advection (smaller cells count as closed).
  double min_Fb = 1e-12;
};

struct VofStats {
  int redistributed_cells = 0;    // cells whose bound violation was redistributed in the last step
  double max_violation = 0.0;     // largest violation before redistribution (F_s units)
  double residual_violation = 0.0;  // largest violation left after redistribution
  int hf_normals = 0, youngs_normals = 0;  // normals of the last reconstruction by method
};

// The VOF state. F_s is the fluid volume fraction of the whole cell (0 <= F_s <= F_b); c the
// normalised fraction used by the reconstruction (F_s/F_b in uncut cells; in cut cells the
// fraction an uncut cell would have with the same water level, see equivalent_fraction); the
// plane of each interface cell in cell-index coordinates.
struct Vof {
  Field Fs;
  Field c;
  // PLIC planes n·ξ <= alpha of the interface cells (open, plane_tol < c < 1 − plane_tol), stored
  // only for them (the interface is a surface: 4 B per cell instead of 32): plane_id is the
  // index into planes, −1 for the other cells. Read them through plane().
  BasicField<std::int32_t> plane_id;
  std::vector<vof::PlicPlane> planes;
  std::vector<std::int64_t> row_offset;  // reconstruct's scratch: first plane of each (j, k) row
  LabelField cell_label;  // the face (velocity) labels follow from it: face_label()
  VofOptions opt;
  VofStats stats;
  int step_parity = 0;  // alternates the sweep order
  // Solid pieces (optional): when set, c of cut interface cells is computed solid-aware.
  const std::vector<geo::ConvexPiece>* pieces = nullptr;
  // True when c and the planes match F_s (set by advect and by FreeSurfaceFlow::initialise,
  // cleared by fill_water_*); advect then skips its first reconstruction. Clear it after
  // changing F_s by hand.
  bool planes_current = false;
  // Scratch of advect: three cell-sized fields of the grid whose values the owner does not need
  // during advect (FreeSurfaceFlow lends its predicted velocity), else the Vof's own (allocated
  // at the first advect, kept). A copy of a Vof shares the loan: clear lent_scratch in a copy
  // that advects on its own.
  std::array<Field*, 3> lent_scratch{};
  std::array<Field, 3> own_scratch;
  LabelField c0;  // advect's scratch: [c > 1/2] at the start of the step

  Vof() = default;
  explicit Vof(const Grid& g)
      : Fs(g, Where::Cell, "F_s"), c(g, Where::Cell, "c"), plane_id(g, Where::Cell, "plic_plane", -1),
        cell_label(g, Where::Cell, "surface_label", kCellE) {}

  // The cell's plane; a cell without one (full, empty or closed) gets the horizontal plane that
  // holds all (c >= 1/2) or nothing.
  vof::PlicPlane plane(int i, int j, int k) const { return plane_at(plane_id.grid().idx(i, j, k)); }
  vof::PlicPlane plane_at(std::size_t cell) const {  // the same by storage index
    const std::int32_t p = plane_id[cell];
    if (p >= 0) return planes[static_cast<std::size_t>(p)];
    return vof::PlicPlane{{0.0, 0.0, 1.0}, c[cell] >= 0.5 ? 1.0 : 0.0};
  }
};

// Initial water: F_s = |cell ∩ water ∩ open| / |cell| for the union of axis-aligned `boxes`
// (exact: the box overlap minus its clipped intersection with every solid piece).
void fill_water_boxes(const Grid& g, const Apertures& ap, const std::vector<geo::Aabb>& boxes,
                      const std::vector<geo::ConvexPiece>& pieces, Vof& vof);
// Water below the level z = level (a box covering the whole domain below it).
void fill_water_level(const Grid& g, const Apertures& ap, double level, const std::vector<geo::ConvexPiece>& pieces,
                      Vof& vof);

// c from F_s: F_s/F_b in uncut cells; in cut interface cells (F_b < 1, 0 < F_s < F_b) with
// `vof.pieces` set, the height fraction (η − z_lo)/h_z of the level η at which the open part
// of the cell below η holds F_s·V (bisection on exact clipped volumes); 0 in closed cells.
void equivalent_fraction(const Grid& g, const Apertures& ap, Vof& vof);
// The same against an open fraction other than the apertures' (a moving solid's F_b of the
// step's start, see advect).
void equivalent_fraction(const Grid& g, const Field& open_fraction, Vof& vof);

// PLIC reconstruction of every interface cell from c (call equivalent_fraction first).
// On a slab of a grid split over ranks (comm with more than one rank) the stencils reach into the
// neighbouring slabs' planes of c and the open fraction (exchanged here; collective, at least 3
// planes a rank); the planes are this rank's cells' and, from the neighbours, its x ghost cells'.
void reconstruct(const Grid& g, const Apertures& ap, Vof& vof, const Comm* comm = nullptr);
void reconstruct(const Grid& g, const Field& open_fraction, Vof& vof, const Comm* comm = nullptr);
// On a slab: the x ghost cells' c and PLIC planes from the neighbours (reconstruct calls it), so
// that Vof::plane of a ghost cell is its owner's plane; ghosts beyond a domain wall get none.
// Collective.
void exchange_ghost_planes(const Grid& g, const Comm& comm, Vof& vof);

// Labels E/S/F (and X) per cell from F_s (thesis 3.2.1).
// On a slab (comm with more than one rank) the neighbours across its ends are the ghost cells: F_s'
// ghosts are exchanged first, the labels' after (collective).
void relabel(const Grid& g, const Apertures& ap, Vof& vof, const Comm* comm = nullptr);
// The velocity label FF…BB (thesis 3.2.1) of the face on the high side of cell (i, j, k) along
// d (index −1 along d: the domain's low edge) from the cell labels of the last relabel. Nothing
// in the solver reads them, so they are derived on demand instead of stored per face.
// With a slab's comm, a face at a slab end that is no wall joins the owned cell to the ghost cell
// (the labels exchanged by relabel).
SurfaceFaceLabel face_label(const Grid& g, const Apertures& ap, const Vof& vof, int d, int i, int j, int k,
                            const Comm* comm = nullptr);

// One conservative geometric advection step of F_s with the face velocities u, v, w (m/s) over
// δt (Weymouth & Yue 2010): directional sweeps (order alternating every step), fluxes from the
// PLIC of the current fraction through the open part A_f of each face, the dilation correction
// c₀ δt ∂u_d/∂x_d with c₀ = [c > 1/2] of the step's start, the last sweep's correction replaced by
// minus the sum of the others so that Σ F_s V changes by round-off only (whatever the discrete
// divergence), and bound violations redistributed conservatively to the neighbours.
// Requires δt · |u_d| / h_d <= 1/2 in every cell for boundedness.
void advect(const Grid& g, const Comm& comm, const Apertures& ap, const Field& u, const Field& v, const Field& w,
            double dt, Vof& vof);

// A solid that moved during the step: `ap` holds the apertures at tⁿ⁺¹ (the fluxes pass A_fⁿ⁺¹,
// the bounds are [0, F_bⁿ⁺¹]), `Fb_start` and `pieces_start` the open fraction and the solid at
// tⁿ. The reconstructions between sweeps use F_bⁿ: with the dilation correction a full cell stays
// full at its F_sⁿ through the sweeps, and its final F_sⁿ − Σ A S u δt / V equals F_bⁿ⁺¹ by the
// swept-volume continuity, while against F_bⁿ⁺¹ a growing full cell would look partly empty and
// grow a false interface. Cells the solid covered (F_bⁿ⁺¹ < min_Fb) hand their water to their
// open face-neighbours in proportion to their room.
struct MovingSolidStep {
  const Field* Fb_start = nullptr;
  const std::vector<geo::ConvexPiece>* pieces_start = nullptr;
};
void advect(const Grid& g, const Comm& comm, const Apertures& ap, const Field& u, const Field& v, const Field& w,
            double dt, Vof& vof, const MovingSolidStep& moving);

// Σ F_s · V over the owned cells (m³), deterministic.
double water_volume(const Grid& g, const Comm& comm, const Vof& vof);
// min over cells of F_s and max over cells of F_s − F_b (the bound violations; <= 0 when bounded).
double min_fraction(const Grid& g, const Comm& comm, const Vof& vof);
double max_excess(const Grid& g, const Comm& comm, const Apertures& ap, const Vof& vof);

}  // namespace sl
