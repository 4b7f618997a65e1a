// Names, units and descriptions of the run outputs (app/output_docs.hpp).
#include "app/output_docs.hpp"

namespace sl {

const char* const kPhaseCodes = "1 = slide down the slipway on the sleigh; 2 = tilt over the quay edge; 3 = free 6-DOF motion";
const char* const kHeelConvention =
    "phi_G_thesis is the heel of the thesis (B. Hak, chapter 2): rotation about the x axis (along the quay), positive "
    "when the vessel heels toward the water (the far side down), i.e. minus the rotation about the internal +x axis";
const char* const kGeometryLabelCodes =
    "0 = F (F_b >= 1/2, flow cell), 1 = B (F_b < 1/2 beside an F cell, boundary cell), 2 = X (solid)";
const char* const kSurfaceLabelCodes =
    "0 = E (empty, air), 1 = S (surface cell: fluid beside an E cell), 2 = F (full), 3 = X (closed, F_b = 0)";

std::vector<io::Column> launch_columns() {
  const std::string internal = " (internal frame: x along the quay edge, y across the canal toward the water from "
                               "the left quay edge, z up from the quay top)";
  std::vector<io::Column> c = {
      {"t", "s", "simulated time"},
      {"phase", "1", std::string("launch phase: ") + kPhaseCodes},
      {"x_G", "m", "x of the centre of gravity G" + internal},
      {"y", "m", "y of G" + internal},
      {"z", "m", "z of G" + internal},
      {"q_w", "1", "orientation quaternion body -> internal frame, scalar part"},
      {"q_x", "1", "orientation quaternion, x part"},
      {"q_y", "1", "orientation quaternion, y part"},
      {"q_z", "1", "orientation quaternion, z part"},
      {"v_x", "m/s", "velocity of G along x" + internal},
      {"v_y", "m/s", "velocity of G along y" + internal},
      {"v_z", "m/s", "velocity of G along z" + internal},
      {"omega_x", "rad/s", "angular velocity about x" + internal},
      {"omega_y", "rad/s", "angular velocity about y" + internal},
      {"omega_z", "rad/s", "angular velocity about z" + internal},
      {"y_G_thesis", "m", "y_G of the thesis: horizontal distance of G from the quay edge, positive toward the water"},
      {"z_G_thesis", "m", "z_G of the thesis: depth of G below the quay edge (positive down)"},
      {"phi_G_thesis", "rad", std::string("heel phi_G: ") + kHeelConvention},
      {"N", "N", "normal force of the slipway (phase 1) or the quay edge (phase 2) on the sleigh, (2.43); 0 in phase 3"},
      {"W", "N", "friction force on the sleigh: W = mu_M N while tilting (2.18), mu_slide N on the slipway"},
      {"hydro_Fx", "N", "water force on the hull along x (hydrostatic model: buoyancy + damping of the wetted hull)"},
      {"hydro_Fy", "N", "water force along y"},
      {"hydro_Fz", "N", "water force along z"},
      {"hydro_Mx", "N m", "water moment about G, x component"},
      {"hydro_My", "N m", "water moment about G, y component"},
      {"hydro_Mz", "N m", "water moment about G, z component"},
      {"wind_Fx", "N", "wind force on the dry hull along x, (2.53)-(2.62)"},
      {"wind_Fy", "N", "wind force along y"},
      {"wind_Fz", "N", "wind force along z"},
      {"wind_Mx", "N m", "wind moment about G, x component"},
      {"wind_My", "N m", "wind moment about G, y component"},
      {"wind_Mz", "N m", "wind moment about G, z component"},
      {"dt", "s", "integrator step that led to this sample (Cash-Karp with step doubling, 3.1.1)"},
      {"rk_evaluations", "1", "right-hand-side evaluations of that step"},
      {"left_chine_y", "m", "quay-side chine: horizontal distance from the quay edge, positive toward the water"},
      {"left_chine_z", "m", "quay-side chine: depth below the quay edge (positive down)"},
      {"right_chine_y", "m", "water-side chine: horizontal distance from the quay edge"},
      {"right_chine_z", "m", "water-side chine: depth below the quay edge (positive down)"},
  };
  return c;
}

std::vector<double> launch_row(const motion::LaunchSample& s, const motion::QuayEdge& edge) {
  std::vector<double> r = {s.t, static_cast<double>(static_cast<int>(s.phase)), s.state.x.x(), s.state.x.y(),
                           s.state.x.z(), s.state.q.w(), s.state.q.x(), s.state.q.y(), s.state.q.z(),
                           s.state.v.x(), s.state.v.y(), s.state.v.z(), s.state.omega.x(), s.state.omega.y(),
                           s.state.omega.z(), s.y_G, s.z_G, s.phi_G, s.N, s.W};
  for (int i = 0; i < 3; ++i) r.push_back(s.hydro.force[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.hydro.torque[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.wind.force[i]);
  for (int i = 0; i < 3; ++i) r.push_back(s.wind.torque[i]);
  r.push_back(s.dt);
  r.push_back(s.iterations);
  for (const Vec3* chine : {&s.left_chine, &s.right_chine})  // thesis frame, as the columns say
    for (double v : motion::to_thesis(*chine, edge)) r.push_back(v);
  return r;
}

std::vector<io::Column> fluid_columns(std::size_t probes) {
  std::vector<io::Column> c = {
      {"t", "s", "simulated time"},
      {"dt", "s", "time step that led here (CFL rule (3.20), diffusive limit, output times)"},
      {"pressure_iterations", "1", "iterations of the pressure solver in this step"},
      {"pressure_residual", "1", "relative residual of the pressure solve"},
      {"water_volume", "m^3", "volume of water in the domain, sum of F_s V_c"},
      {"volume_error_rel", "1", "(water_volume - initial volume) / initial volume"},
      {"max_velocity", "m/s", "largest |u| on a wet face"},
      {"max_divergence", "1/s", "largest discrete divergence of a full cell"},
      {"min_F_s", "1", "smallest fluid fraction F_s (>= 0 up to round-off)"},
      {"max_F_s_excess", "1", "largest F_s - F_b (<= 0 up to round-off: no cell holds more water than its open volume)"},
  };
  for (std::size_t i = 0; i < probes; ++i)
    c.push_back({"p_probe" + std::to_string(i), "Pa", "pressure at probes.points[" + std::to_string(i) + "]"});
  return c;
}

std::vector<io::Column> forced_columns(std::size_t probes) {
  std::vector<io::Column> c = fluid_columns(probes);
  const std::vector<io::Column> body = {
      {"x_G", "m", "x of the centre of gravity G (internal frame)"},
      {"y_G", "m", "y of G (internal frame)"},
      {"z_G", "m", "z of G (internal frame)"},
      {"phi", "rad", "heel angle (thesis sign: positive toward the water)"},
      {"vx", "m/s", "velocity of G along x"},
      {"vy", "m/s", "velocity of G along y"},
      {"vz", "m/s", "velocity of G along z"},
      {"wx", "rad/s", "angular velocity about x"},
      {"wy", "rad/s", "angular velocity about y"},
      {"wz", "rad/s", "angular velocity about z"},
  };
  c.insert(c.end(), body.begin(), body.end());
  auto name = [](const char* a, const char* b, const std::string& k) {
    std::string n(a);
    n += b;
    n += '_';
    n += k;
    return n;
  };
  for (const char* kind : {"raw", "filtered"}) {
    const std::string k(kind);
    std::string note = " on the wetted hull (2.46)-(2.47), from the ";
    note += k == "raw" ? "pressure" : "median-filtered pressure (numerics.pressure_filter; = raw when off)";
    note += "; in 2D scaled from the grid's slice to the hull length";
    for (const char* a : {"x", "y", "z"}) {
      std::string d = "hydrodynamic force along ";
      d += a;
      d += note;
      c.push_back({name("F", a, k), "N", d});
    }
    for (const char* a : {"x", "y", "z"}) {
      std::string d = "hydrodynamic moment about the axis ";
      d += a;
      d += " through G";
      d += note;
      c.push_back({name("M", a, k), "N m", d});
    }
    c.push_back({name("R_y", "", k), "N", "thesis frame: force along y (toward the water)" + note});
    c.push_back({name("R_z", "", k), "N", "thesis frame: force along z (positive down)" + note});
    c.push_back({name("M_x_thesis", "", k), "N m", "thesis frame: heeling moment about G (positive toward the water)" + note});
  }
  c.push_back({"wetted_area", "m^2", "hull surface in the water"});
  c.push_back({"reclipped_cells", "1", "cells whose apertures were recomputed around the hull this step"});
  c.push_back({"pressure_pockets", "1", "components of the pressure cells without a free surface (trapped water, pinned)"});
  return c;
}

}  // namespace sl
