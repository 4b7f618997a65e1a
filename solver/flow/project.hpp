// Projection of the tentative velocity (thesis 3.2.3, (3.15)–(3.18)): the pressure operator
// D_h^F G_h over cut cells with c_f = A_f S_f / Δc_f, its right-hand side b = −(ρ/δt) D_h ũ
// (+ sources), and the correction uⁿ⁺¹ = ũ − (δt/ρ) G_h pⁿ⁺¹ (3.17).
#pragma once
#include "solver/apertures.hpp"
#include "solver/flow/flow_state.hpp"
#include "solver/pressure/poisson_operator.hpp"

namespace sl {

// Face coefficients c_f = A_f S_f / Δc_f between cells that both have F_b > 0 (Neumann at walls
// and closed faces); active = cells with F_b > 0 and at least one open face (every open cell is
// an unknown, so every open face is corrected and D_h uⁿ⁺¹ = 0 in every open cell, including
// B cells and X cells with F_b > 0; cells without open volume are not in the system). No
// Dirichlet coefficients (filled domain; pressure_assembly.hpp). A must be constructed on (g, comm).
void assemble_pressure_operator(const Grid& g, const Comm& comm, const Apertures& ap, PoissonOperator& A);

// b_c = −(ρ/δt) Σ_f ±A_f S_f ũ_f (the net outflow of ũ through the open faces of active cell c)
// + source_c (optional, e.g. the moving-body term); 0 in inactive cells.
void build_pressure_rhs(const PoissonOperator& A, const Apertures& ap, const FlowState& star, double dt, double rho,
                        Field& b, const Field* source = nullptr);

// uⁿ⁺¹_f = ũ_f − (δt/ρ)(p_nb − p_c)/Δc_f on masked faces whose coefficient is non-zero;
// uⁿ⁺¹_f = ũ_f elsewhere (every stored value of s.u, s.v, s.w is rewritten, ghosts included). Periodic ghosts of the result are refreshed; wall ghosts are not
// (apply_velocity_bc).
void correct_velocity(const PoissonOperator& A, const FaceMask& mask, Field& p, double dt, double rho,
                      const FlowState& star, FlowState& s);

// Largest |D_h u| = |net outflow| / (F_b V) over active cells (1/s).
double max_divergence(const PoissonOperator& A, const Apertures& ap, const FlowState& s);

// Hydrostatic pressure ρ g·(x_c − x_ref) at every cell centre (ghosts included).
void hydrostatic_pressure(const Grid& g, double rho, const Vec3& gvec, const Vec3& x_ref, Field& p);

}  // namespace sl
