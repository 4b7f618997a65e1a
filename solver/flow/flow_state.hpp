// State of the incompressible flow core on the MAC grid (thesis 3.2.2): face velocities u, v, w,
// cell pressure p, the boundary description of the six domain sides (no-slip, free-slip,
// periodic, moving lid) and the fluid properties. Ghost velocities are set by apply_velocity_bc.
#pragma once
#include "geometry/vec.hpp"
#include "solver/apertures.hpp"
#include "solver/comm.hpp"
#include "solver/field.hpp"

#include <array>
#include <cstdint>

namespace sl {

// Sides in the order x-, x+, y-, y+, z-, z+ (side = 2 d + hi).
enum class SideKind : std::uint8_t { NoSlip, FreeSlip, Periodic, MovingLid };

struct SideBc {
  SideKind kind = SideKind::NoSlip;
  Vec3 wall_velocity = Vec3::Zero();  // MovingLid: tangential wall velocity (m/s); normal part ignored
};

struct FlowBoundary {
  std::array<SideBc, 6> side{};
  const SideBc& at(int d, int hi) const { return side[static_cast<std::size_t>(2 * d + hi)]; }
  SideBc& at(int d, int hi) { return side[static_cast<std::size_t>(2 * d + hi)]; }
  // Every side no-slip except the periodic axes of `g`, which become Periodic; in 2D (one cell
  // in x) the x sides are free-slip (the x direction carries no shear).
  static FlowBoundary walls(const Grid& g);
  // The same for the whole grid a comm's slab belongs to (its x axis periodic when the whole is,
  // 2D when the whole has one x cell).
  static FlowBoundary walls(const Comm& comm);
};

struct FluidProps {
  double rho = 1000.0;                   // density (kg/m³)
  double nu = 1.0e-6;                    // kinematic viscosity (m²/s)
  Vec3 g = Vec3(0.0, 0.0, -9.81);        // gravity (m/s²)
};

struct FlowState {
  Field u, v, w;  // face velocities (m/s): u on x-faces, v on y-faces, w on z-faces
  Field p;        // cell-centred pressure (Pa)
  double t = 0.0;
  FlowState() = default;
  explicit FlowState(const Grid& g)
      : u(g, Where::FaceX, "u"), v(g, Where::FaceY, "v"), w(g, Where::FaceZ, "w"), p(g, Where::Cell, "p") {}
  Field& vel(int d) { return d == 0 ? u : (d == 1 ? v : w); }
  const Field& vel(int d) const { return d == 0 ? u : (d == 1 ? v : w); }
};

// Faces on which the momentum equation is solved (1) or the velocity is held (0).
struct FaceMask {
  LabelField x, y, z;
  FaceMask() = default;
  explicit FaceMask(const Grid& g)
      : x(g, Where::FaceX, "mask_x", 0), y(g, Where::FaceY, "mask_y", 0), z(g, Where::FaceZ, "mask_z", 0) {}
  LabelField& at(int d) { return d == 0 ? x : (d == 1 ? y : z); }
  const LabelField& at(int d) const { return d == 0 ? x : (d == 1 ? y : z); }
};

// The default momentum mask: every face with aperture > 0 between two cells with F_b > 0
// (so every masked face is also a pressure-coupled face) that is not on a non-periodic domain
// edge (a wall).
FaceMask open_face_mask(const Grid& g, const Comm& comm, const Apertures& ap);

// Index range of the faces of family d that can be unknowns of this process: [0, n-1) when the
// high side is a domain wall (faces -1 and n-1 are walls), [0, n) otherwise: along a periodic axis
// face n-1 is the image of face -1, and a slab owns the face n-1 it shares with its east neighbour
// (whose face -1 is a ghost, filled by the exchange). Face -1 is never an unknown of this process.
inline int last_face(const Comm& comm, int d) {
  const int n = comm.grid().n(d);
  return comm.domain_edge(d, 1) ? n - 2 : n - 1;
}
// The lowest face index of family d that joins two cells (open or not): 0 at a domain wall, -1
// across a periodic wrap (as the image of face n-1) or a slab's west edge.
inline int first_joining_face(const Comm& comm, int d) { return comm.domain_edge(d, 0) ? 0 : -1; }

// Cell or face index i of an axis of n cells, wrapped into [0, n) when the axis is periodic
// (left as it is on a walled axis, where the caller tests the range).
inline int wrap_index(int i, int n, bool periodic) {
  if (!periodic) return i;
  i %= n;
  return i < 0 ? i + n : i;
}

// Ghost values of u, v, w: periodic wrap through the comm; at walls the normal velocity is 0 on
// the wall face and mirrored beyond it, the tangential ghosts give u_wall = U (no-slip / lid:
// u_g = 2U − u) or zero shear (free-slip: u_g = u).
void apply_velocity_bc(const Grid& g, const Comm& comm, const FlowBoundary& bc, Field& u, Field& v, Field& w);
inline void apply_velocity_bc(const Grid& g, const Comm& comm, const FlowBoundary& bc, FlowState& s) {
  apply_velocity_bc(g, comm, bc, s.u, s.v, s.w);
}

}  // namespace sl
