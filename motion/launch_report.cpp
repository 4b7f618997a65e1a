// CSV time series / events and the end-of-run summary of a launch.
#include "motion/launch_report.hpp"
#include <algorithm>
#include <cstdio>

namespace sl::motion {

void write_samples_csv(std::ostream& os, const std::vector<LaunchSample>& samples, const QuayEdge& edge) {
  os << "t,phase,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,y_G,z_G,phi_G,N,W,"
        "Fh_x,Fh_y,Fh_z,Mh_x,Mh_y,Mh_z,Fw_x,Fw_y,Fw_z,Mw_x,Mw_y,Mw_z,iterations,dt,"
        "left_chine_y,left_chine_z,right_chine_y,right_chine_z\n";
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.10g", v);
    os << buf;
  };
  for (const auto& s : samples) {
    std::snprintf(buf, sizeof buf, "%.10g,%d", s.t, static_cast<int>(s.phase));
    os << buf;
    const RigidState& r = s.state;
    for (int i = 0; i < 3; ++i) put(r.x[i]);
    put(r.q.w()); put(r.q.x()); put(r.q.y()); put(r.q.z());
    for (int i = 0; i < 3; ++i) put(r.v[i]);
    for (int i = 0; i < 3; ++i) put(r.omega[i]);
    put(s.y_G); put(s.z_G); put(s.phi_G); put(s.N); put(s.W);
    for (int i = 0; i < 3; ++i) put(s.hydro.force[i]);
    for (int i = 0; i < 3; ++i) put(s.hydro.torque[i]);
    for (int i = 0; i < 3; ++i) put(s.wind.force[i]);
    for (int i = 0; i < 3; ++i) put(s.wind.torque[i]);
    os << ',' << s.iterations;
    put(s.dt);
    for (const Vec3* chine : {&s.left_chine, &s.right_chine})
      for (double v : to_thesis(*chine, edge)) put(v);
    os << '\n';
  }
}

void write_events_csv(std::ostream& os, const std::vector<LaunchEvent>& events) {
  os << "t,kind,value,description\n";
  char buf[64];
  for (const auto& e : events) {
    std::snprintf(buf, sizeof buf, "%.10g,%s,%.10g,", e.t, event_name(e.kind), e.value);
    os << buf << '"' << e.description << "\"\n";
  }
}

LaunchSummary summarise(const Launch& launch, double t_requested) {
  LaunchSummary s;
  s.t_requested = t_requested;
  const auto& smp = launch.samples();
  if (!smp.empty()) s.t_end = smp.back().t;
  s.reached_end = !launch.finished() && s.t_end >= t_requested - 1e-9;
  for (const auto& e : launch.events()) {
    if (e.kind == EventKind::slide_to_tilt && s.t_slide_to_tilt < 0) s.t_slide_to_tilt = e.t;
    if (e.kind == EventKind::contact_lost) s.t_contact_lost = e.t;  // the last: contact may be regained
    if (is_risk(e.kind)) s.risks.push_back(e);
  }
  static_cast<SampleExtremes&>(s) = launch.extremes();
  return s;
}

std::string failure_reasons(const LaunchSummary& s) {
  std::string out;
  char buf[160];
  for (std::size_t i = 0; i < s.risks.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%s at t = %.4f s", i ? "; " : "", event_name(s.risks[i].kind), s.risks[i].t);
    out += buf;
  }
  if (!s.reached_end) {
    std::snprintf(buf, sizeof buf, "%sthe run stopped at t = %.4f s of %g s", s.risks.empty() ? "" : "; ", s.t_end,
                  s.t_requested);
    out += buf;
  }
  return out;
}

std::string format_summary(const LaunchSummary& s, const std::vector<LaunchEvent>& events) {
  std::string out;
  char buf[320];
  for (const auto& e : events) {
    std::snprintf(buf, sizeof buf, "  t = %9.5f s  %-15s %s\n", e.t, event_name(e.kind), e.description.c_str());
    out += buf;
  }
  if (s.ok()) {
    std::snprintf(buf, sizeof buf, "launch ok: reached t_end = %g s with no risk event\n", s.t_requested);
    out += buf;
  } else {
    out += "launch FAILED: " + failure_reasons(s) + "\n";
  }
  auto when = [](double t) {
    char b[32];
    if (t < 0.0) return std::string("not reached");
    std::snprintf(b, sizeof b, "%.4f s", t);
    return std::string(b);
  };
  char cy[32] = "not reached";  // phase 3's closest quay-side chine
  if (s.min_left_chine_y < 1e299) std::snprintf(cy, sizeof cy, "%.4f m", s.min_left_chine_y);
  const std::string chine_y = cy;
  std::snprintf(buf, sizeof buf,
                "  tilt at %s, free at %s; heel %.4f rad (t = %.3f s, phase %d) ... %.4f rad (t = %.3f s, "
                "phase %d); max y_G %.4f m; closest quay-side chine y %s\n",
                when(s.t_slide_to_tilt).c_str(), when(s.t_contact_lost).c_str(), s.min_heel, s.t_min_heel, s.phase_min_heel, s.max_heel,
                s.t_max_heel, s.phase_max_heel, s.max_y_G, chine_y.c_str());
  out += buf;
  if (s.min_keel_clearance < 1e299) {
    std::snprintf(buf, sizeof buf, "  least keel clearance %.4f m (t = %.3f s); least quay-side chine to the canal's profile %.4f m (t = %.3f s)\n",
                  s.min_keel_clearance, s.t_min_keel_clearance, s.min_chine_clearance, s.t_min_chine_clearance);
    out += buf;
  }
  return out;
}

}  // namespace sl::motion
