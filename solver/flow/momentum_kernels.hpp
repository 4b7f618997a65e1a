// Pointwise momentum formulas of the flow core (thesis 3.2.2, R in (3.9) and (3.13)): the
// convective flux (first-order upwind, second-order central, or the blend β·upwind + (1−β)·central)
// and the central diffusive flux through the six faces of a velocity control volume, in
// conservative form on stretched grids with cut-cell apertures:
//   V_f R_f = − Σ_faces m_F q_F + ν Σ_faces a_F S_F (q_nb − q_f)/Δ_F ,
// V_f the open part of the control volume (½ F_b h of each of the two cells the face joins),
// m_F the volume flux through a control-volume face (aperture-weighted, half from each cell, so
// that Σ m_F = ½ (D_c0 + D_c1): a divergence-free field transports momentum conservatively).
#pragma once
#include <cstddef>
#include <cstdint>

namespace sl::flow {

// The viscous term at the solid inside the domain (closed faces, A = 0, and the closed part
// 1 − a of cut control-volume faces); domain sides follow FlowBoundary through the ghosts.
//   ClosedFree: the closed part carries no shear; the open part of a control-volume face couples
//               to the stored velocity of the face across it, closed or not (a closed face holds
//               what the flow stores there: 0, or a moving wall's velocity).
//   NoSlip:     ClosedFree + the closed part of each transverse control-volume face is a wall at
//               h_e/2 moving with the stored velocity of the face across it if that face is closed
//               (0 if it is open: a cut face holds a fluid velocity, not the wall's).
//   FreeSlip:   zero shear at the solid (thesis (2.49)): no coupling to closed faces at all (zero
//               gradient into the solid), no wall term; a uniform flow along a wall is steady.
enum class SolidShear : std::uint8_t { ClosedFree, NoSlip, FreeSlip };

// Raw views of the fields a momentum kernel reads.
struct MomentumView {
  const double* q[3];     // u, v, w (ghosts set)
  const double* A[3];     // A_x, A_y, A_z
  const double* Fb;       // F_b
  std::ptrdiff_t s[3];    // index strides of x, y, z
  // Lower bound of the open control volume as a fraction of the full one (MomentumOptions::
  // min_cv_fraction); the guard 1e-12 keeps an open face between open cells finite.
  double min_cv = 1e-12;
};

// Geometry of the control volume of one face of family d (between cells c0 and c1 = c0 + e_d).
struct FaceGeom {
  double h0, h1;          // widths of c0 and c1 along d
  double h[3];            // widths along the transverse axes (h[d] unused)
  double dm[3], dp[3];    // centre distances to the − and + neighbour face along the transverse axes
  bool wall_m[3], wall_p[3];  // the −/+ control-volume face along e lies on a walled domain edge
  bool end_m = false, end_p = false;  // the neighbour face f ∓ e_d along d is a walled domain edge
};

// Convected value at a control-volume face with volume flux m between upstream-left value qa
// and right value qb: β upwind + (1 − β) central.
inline double face_value(double m, double qa, double qb, double beta) {
  const double central = 0.5 * (qa + qb);
  const double upwind = m >= 0.0 ? qa : qb;
  return beta * upwind + (1.0 - beta) * central;
}

// A face of family d at flat index n is closed (part of the solid) if its aperture is 0.
inline bool closed_face(const double* Ad, std::ptrdiff_t n) { return !(Ad[n] > 0.0); }

// R_f without the body force: (−convection + ν·diffusion) / V_open at face index f of family d,
// the solid treated as `solid` says (SolidShear). NoSlip: the closed part (1 − a) of each
// transverse control-volume face is a wall on that face, shear ν (q − q_wall) / (h_e/2) over
// the closed area.
template <int d>
inline double momentum_rhs_d(const MomentumView& m, std::ptrdiff_t f, const FaceGeom& G, double nu, double beta,
                             bool convect, SolidShear solid) {
  const bool free_slip = solid == SolidShear::FreeSlip;
  constexpr int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  const std::ptrdiff_t sd = m.s[d];
  const double* q = m.q[d];
  const double* Ad = m.A[d];
  const double qf = q[f];
  double conv = 0.0, diff = 0.0;

  // along d: control-volume faces at the centres of c1 (+) and c0 (−)
  {
    const double S = G.h[e1] * G.h[e2];
    if (convect) {
      const double mp = S * 0.5 * (Ad[f] * qf + Ad[f + sd] * q[f + sd]);
      const double mm = S * 0.5 * (Ad[f - sd] * q[f - sd] + Ad[f] * qf);
      conv += mp * face_value(mp, qf, q[f + sd], beta) - mm * face_value(mm, q[f - sd], qf, beta);
    }
    // the open fraction of a control-volume face through a cell centre: that cell's F_b
    if (!free_slip) {
      diff += S * (m.Fb[f + sd] * (q[f + sd] - qf) / G.h1 - m.Fb[f] * (qf - q[f - sd]) / G.h0);
    } else {  // no flux toward a closed neighbour (not a domain wall's normal face)
      const double bp = !G.end_p && closed_face(Ad, f + sd) ? 0.0 : m.Fb[f + sd];
      const double bm = !G.end_m && closed_face(Ad, f - sd) ? 0.0 : m.Fb[f];
      diff += S * (bp * (q[f + sd] - qf) / G.h1 - bm * (qf - q[f - sd]) / G.h0);
    }
  }
  // transverse directions e: control-volume faces on the e-faces of c0 and c1
  for (int t = 0; t < 2; ++t) {
    const int e = t == 0 ? e1 : e2, o = t == 0 ? e2 : e1;
    const std::ptrdiff_t se = m.s[e];
    const double* qe = m.q[e];
    const double* Ae = m.A[e];
    const double ho = G.h[o];
    if (convect) {
      const double mp = ho * 0.5 * (G.h0 * Ae[f] * qe[f] + G.h1 * Ae[f + sd] * qe[f + sd]);
      const double mm = ho * 0.5 * (G.h0 * Ae[f - se] * qe[f - se] + G.h1 * Ae[f + sd - se] * qe[f + sd - se]);
      conv += mp * face_value(mp, qf, q[f + se], beta) - mm * face_value(mm, q[f - se], qf, beta);
    }
    const double area = ho * 0.5 * (G.h0 + G.h1);
    const double wsum = 1.0 / (G.h0 + G.h1);
    double ap = G.wall_p[e] ? Ad[f] : (G.h0 * Ae[f] + G.h1 * Ae[f + sd]) * wsum;
    double am = G.wall_m[e] ? Ad[f] : (G.h0 * Ae[f - se] + G.h1 * Ae[f + sd - se]) * wsum;
    const bool shut_p = !G.wall_p[e] && closed_face(Ad, f + se), shut_m = !G.wall_m[e] && closed_face(Ad, f - se);
    if (free_slip) {
      if (shut_p) ap = 0.0;
      if (shut_m) am = 0.0;
    }
    diff += area * (ap * (q[f + se] - qf) / G.dp[e] - am * (qf - q[f - se]) / G.dm[e]);
    if (solid == SolidShear::NoSlip) {
      const double cp = G.wall_p[e] ? 0.0 : 1.0 - ap, cm = G.wall_m[e] ? 0.0 : 1.0 - am;
      const double closed = cp + cm;
      // the wall moves with the stored velocity of the closed face across it (0 if none)
      const double moving = (shut_p ? cp * q[f + se] : 0.0) + (shut_m ? cm * q[f - se] : 0.0);
      diff -= (area * closed * qf - area * moving) / (0.5 * G.h[e]);
    }
  }
  const double vfull = 0.5 * (G.h0 + G.h1) * G.h[e1] * G.h[e2];
  double V = 0.5 * (m.Fb[f] * G.h0 + m.Fb[f + sd] * G.h1) * G.h[e1] * G.h[e2];
  if (V < m.min_cv * vfull) V = m.min_cv * vfull;  // a sliver control volume (MomentumView::min_cv)
  return (-conv + nu * diff) / V;
}

inline double momentum_rhs(const MomentumView& m, int d, std::ptrdiff_t f, const FaceGeom& G, double nu, double beta,
                           bool convect, SolidShear solid) {
  if (d == 0) return momentum_rhs_d<0>(m, f, G, nu, beta, convect, solid);
  if (d == 1) return momentum_rhs_d<1>(m, f, G, nu, beta, convect, solid);
  return momentum_rhs_d<2>(m, f, G, nu, beta, convect, solid);
}

// The rate ν Σ_F a_F S_F / (Δ_F V) of the diffusion operator at face f (1/s), cut-wall shear
// included at half weight (it has no off-diagonal): every Gershgorin disc of the operator lies
// in [−2 rate, 0], so forward Euler is stable for δt ≤ 1/max_f rate. Small cut cells raise it.
inline double diffusion_rate(const MomentumView& m, int d, std::ptrdiff_t f, const FaceGeom& G, double nu,
                             SolidShear solid) {
  const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  const std::ptrdiff_t sd = m.s[d];
  const double* Ad = m.A[d];
  const bool free_slip = solid == SolidShear::FreeSlip;
  double c;
  if (!free_slip) {
    c = G.h[e1] * G.h[e2] * (m.Fb[f + sd] / G.h1 + m.Fb[f] / G.h0);
  } else {
    const double bp = !G.end_p && closed_face(Ad, f + sd) ? 0.0 : m.Fb[f + sd];
    const double bm = !G.end_m && closed_face(Ad, f - sd) ? 0.0 : m.Fb[f];
    c = G.h[e1] * G.h[e2] * (bp / G.h1 + bm / G.h0);
  }
  for (int t = 0; t < 2; ++t) {
    const int e = t == 0 ? e1 : e2, o = t == 0 ? e2 : e1;
    const std::ptrdiff_t se = m.s[e];
    const double* Ae = m.A[e];
    const double area = G.h[o] * 0.5 * (G.h0 + G.h1);
    const double wsum = 1.0 / (G.h0 + G.h1);
    double ap = G.wall_p[e] ? Ad[f] : (G.h0 * Ae[f] + G.h1 * Ae[f + sd]) * wsum;
    double am = G.wall_m[e] ? Ad[f] : (G.h0 * Ae[f - se] + G.h1 * Ae[f + sd - se]) * wsum;
    if (free_slip) {
      if (!G.wall_p[e] && closed_face(Ad, f + se)) ap = 0.0;
      if (!G.wall_m[e] && closed_face(Ad, f - se)) am = 0.0;
    }
    c += area * (ap / G.dp[e] + am / G.dm[e]);
    // a wall term has no neighbour coupling: half weight, as a mirrored-ghost domain wall
    if (solid == SolidShear::NoSlip)
      c += area * ((G.wall_p[e] ? 0.0 : 1.0 - ap) + (G.wall_m[e] ? 0.0 : 1.0 - am)) / G.h[e];
  }
  const double vfull = 0.5 * (G.h0 + G.h1) * G.h[e1] * G.h[e2];
  double V = 0.5 * (m.Fb[f] * G.h0 + m.Fb[f + sd] * G.h1) * G.h[e1] * G.h[e2];
  if (V < 1e-12 * vfull) V = 1e-12 * vfull;
  return nu * c / V;
}

// Net volume outflow of cell c through its open faces, Σ_d S_d (A_d q_d |_{c} − A_d q_d |_{c−e_d}) (m³/s):
// the discrete divergence D_h of (3.12) times the cell volume.
inline double net_outflow(const double* const q[3], const double* const A[3], const std::ptrdiff_t s[3], std::ptrdiff_t c,
                          double Sx, double Sy, double Sz) {
  return Sx * (A[0][c] * q[0][c] - A[0][c - s[0]] * q[0][c - s[0]]) +
         Sy * (A[1][c] * q[1][c] - A[1][c - s[1]] * q[1][c - s[1]]) +
         Sz * (A[2][c] * q[2][c] - A[2][c - s[2]] * q[2][c - s[2]]);
}

}  // namespace sl::flow
