// Output helpers for a launch run (no dependency on io/): the body time series and the events as
// CSV (internal frame and thesis frame, DESIGN.md "Input and output"), and a short end-of-run
// summary (events, maximum heel, drift, clearances).
#pragma once
#include "motion/launch.hpp"
#include <ostream>
#include <string>

namespace sl::motion {

// One header line, then one line per sample. Columns (SI): t, phase, x, y, z, qw, qx, qy, qz,
// vx, vy, vz, wx, wy, wz, y_G, z_G, phi_G (thesis frame), N, W, hydro F(3) M(3), wind F(3) M(3),
// iterations, dt, left/right chine (y, z) in the thesis frame.
void write_samples_csv(std::ostream& os, const std::vector<LaunchSample>& samples, const QuayEdge& edge);
void write_events_csv(std::ostream& os, const std::vector<LaunchEvent>& events);

// The extrema (SampleExtremes: heel, drift, and in phase 3 the chine, keel and chine clearances
// with their times; 1e300 / -1 where phase 3 is not reached or there is no canal) with the run's
// ending.
struct LaunchSummary : SampleExtremes {
  double t_requested = 0.0;  // s, the run's t_end
  double t_end = 0.0;        // s, time reached
  double t_slide_to_tilt = -1.0, t_contact_lost = -1.0;  // s, −1 if not reached
  bool reached_end = false;               // the run reached t_requested
  std::vector<LaunchEvent> risks;         // risk events (is_risk), in time order
  // A launch is ok only when it reached t_end with no risk event.
  bool ok() const { return reached_end && risks.empty(); }
};
// t_requested: the run's end time; a launch that stopped before it (a terminal event) is not ok.
LaunchSummary summarise(const Launch& launch, double t_requested);
// What went wrong, "" for an ok launch: every risk event with its time, then "the run stopped at t
// = … s of … s" if it ended early, e.g. "far_contact at t = 1.9180 s; the run stopped at …".
std::string failure_reasons(const LaunchSummary& s);
// The events, then one verdict line: "launch ok: ..." or "launch FAILED: <every risk event with
// its time>; ...", then the extrema.
std::string format_summary(const LaunchSummary& s, const std::vector<LaunchEvent>& events);

}  // namespace sl::motion
