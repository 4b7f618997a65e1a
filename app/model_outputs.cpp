// What the run models write in common (app/model_outputs.hpp).
#include "app/model_outputs.hpp"

#include "app/exit_codes.hpp"
#include "app/output_docs.hpp"

#include <algorithm>
#include <fstream>

namespace sl {

void describe_flow_fields(io::RunOutput& out) {
  out.describe_field("p", "Pa", "pressure (gauge unless fluid.p0 > 0), cell centre");
  out.describe_field("u", "m/s", "velocity along x, averaged from the two x faces to the cell centre");
  out.describe_field("v", "m/s", "velocity along y, averaged from the two y faces to the cell centre");
  out.describe_field("w", "m/s", "velocity along z, averaged from the two z faces to the cell centre");
  out.describe_field("F_s", "1", "fluid fraction of the cell volume (VOF), 0 <= F_s <= F_b");
  out.describe_field("F_b", "1", "open volume fraction of the cell (canal and hull exactly clipped, at the hull's pose)");
  out.describe_field("geometry_labels", "1", std::string("geometry label: ") + kGeometryLabelCodes);
  out.describe_field("surface_labels", "1", std::string("free-surface label (thesis 3.2.1): ") + kSurfaceLabelCodes);
}

void flow_snapshot(const FreeSurfaceFlow& flow, const std::vector<std::string>& fields, long index, io::Snapshot& snap) {
  const FlowState& s = flow.state();
  const Apertures& ap = flow.apertures();
  auto want = [&](const char* n) { return std::find(fields.begin(), fields.end(), n) != fields.end(); };
  snap = io::Snapshot{index, flow.time(), {}, {}};
  if (want("p")) snap.fields.push_back({"p", &s.p});
  if (want("u")) snap.fields.push_back({"u", &s.u});
  if (want("v")) snap.fields.push_back({"v", &s.v});
  if (want("w")) snap.fields.push_back({"w", &s.w});
  if (want("F_s")) snap.fields.push_back({"F_s", &flow.vof().Fs});
  if (want("F_b")) snap.fields.push_back({"F_b", &ap.Fb});
  if (want("labels")) {
    snap.labels.push_back({"geometry_labels", &ap.label});
    snap.labels.push_back({"surface_labels", &flow.vof().cell_label});
  }
}

void probe_summary_rows(const FreeSurfaceFlow& flow, std::vector<SummaryRow>& rows) {
  for (std::size_t i = 0; i < flow.probes().size(); ++i) {
    const ProbeStats& p = flow.probe_stats(i);
    if (p.count == 0) continue;
    const std::string n = "probe" + std::to_string(i);
    const std::string where = " pressure at probes.points[" + std::to_string(i) + "] over the run's steps";
    rows.push_back({n + "_max", summary_number(p.max), "Pa", "largest" + where});
    rows.push_back({n + "_min", summary_number(p.min), "Pa", "smallest" + where});
    rows.push_back({n + "_mean", summary_number(p.sum / static_cast<double>(p.count)), "Pa", "mean" + where});
  }
}

void write_launch_events(io::RunOutput& out, const motion::Launch& launch, const std::string& csv_path) {
  std::vector<io::EventRow> rows;
  for (const auto& e : launch.events()) rows.push_back({e.t, motion::event_name(e.kind), e.value, e.description});
  out.write_events(rows);
  std::ofstream ev(csv_path);
  motion::write_events_csv(ev, launch.events());
}

RunEnding launch_ending(const motion::LaunchSummary& sum, io::RunOutput& out) {
  out.write_attribute("/status", "verdict", sum.ok() ? "launch ok" : "launch failed: " + motion::failure_reasons(sum));
  const int code = sum.ok() ? kExitOk : kExitLaunchFailed;
  if (sum.reached_end) return {"completed", "reached run.t_end", code};
  return {"stopped",
          sum.risks.empty() ? "stopped early"
                            : std::string("terminal event ") + motion::event_name(sum.risks.back().kind) + ": " +
                                  sum.risks.back().description,
          code};
}

}  // namespace sl
