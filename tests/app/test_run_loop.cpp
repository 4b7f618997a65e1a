// The one run loop (app/run_loop.hpp) driving a stand-in model that steps a fixed δt: the field
// outputs land on the output times (multiples of the interval, or accumulated sums for a model
// that asks for them) and where a model ends by itself; the time series follows
// output.timeseries_interval and keeps the last row; a reported failure and a NaN stop the run
// "failed" with the step and the cause (exit 4), with the model's records written.
#include "app/exit_codes.hpp"
#include "app/run_loop.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

class SteppingModel : public sl::RunModel {
 public:
  double dt = 0.01;
  double fail_at = 1e300, nan_at = 1e300, end_at = 1e300;  // when advance fails, NaN appears, the model ends
  sl::OutputClock clock = sl::OutputClock::multiples;
  std::vector<double> snapshot_times;
  int records = 0, conclusions = 0;

  double time() const override { return t_; }
  bool finished() const override { return t_ >= end_at - 1e-12; }
  sl::OutputClock output_clock() const override { return clock; }
  std::string advance(double t_target, const std::function<bool()>&) override {
    t_ = t_target - t_ <= dt ? t_target : t_ + dt;
    ++n_;
    rows_.push_back({t_, static_cast<double>(n_)});
    nan_ = t_ >= nan_at - 1e-12;
    return t_ >= fail_at - 1e-12 ? "the stand-in failed" : "";
  }
  std::string non_finite() const override { return nan_ ? "x is NaN" : ""; }
  void take_samples(std::vector<std::vector<double>>& rows) override {
    for (auto& r : rows_) rows.push_back(r);
    rows_.clear();
  }
  long steps() const override { return n_; }
  double last_dt() const override { return dt; }
  bool snapshot(sl::io::Snapshot& snap) override {
    snapshot_times.push_back(t_);
    snap = sl::io::Snapshot{n_, t_, {}, {}};
    return true;
  }
  void write_records(sl::io::RunOutput&) override { ++records; }
  sl::RunEnding conclude(sl::io::RunOutput&) override {
    ++conclusions;
    return {"completed", "reached run.t_end", sl::kExitOk};
  }
  void print_summary(std::ostream& os) const override { os << "stand-in done\n"; }

 private:
  double t_ = 0.0;
  long n_ = 0;
  bool nan_ = false;
  std::vector<std::vector<double>> rows_;
};

struct LoopRun {
  int code = -1;
  fs::path dir;
  std::vector<double> csv_times;
};

LoopRun run_model(SteppingModel& m, const std::string& name, double t_end, double interval, double ts_interval) {
  LoopRun r;
  r.dir = fs::temp_directory_path() / ("sl_test_run_loop_" + std::to_string(getpid())) / name;
  fs::remove_all(r.dir);
  const sl::Grid g(sl::Axis::uniform(1, 0.0, 1.0), sl::Axis::uniform(2, 0.0, 1.0), sl::Axis::uniform(2, 0.0, 1.0));
  {
    sl::io::RunOutput out(r.dir.string(), "run", g);
    out.set_timeseries_columns(std::vector<std::string>{"t", "n"});
    out.set_t_end(t_end);
    sl::RunLoopSettings s;
    s.t_end = t_end;
    s.output_interval = interval;
    s.timeseries_interval = ts_interval;
    s.progress = 0;
    r.code = sl::run_loop(m, s, out);
  }
  std::ifstream csv(r.dir / "run.csv");
  std::string line;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#' && line[0] != 't') r.csv_times.push_back(std::stod(line.substr(0, line.find(','))));
  return r;
}

// The /status attributes state and reason as "state|reason".
std::string status_of(const fs::path& h5) {
  const fs::path o = h5.parent_path() / "status.txt";
  const std::string cmd = "/usr/bin/python3 -c \"import h5py,sys; a=h5py.File(sys.argv[1])['status'].attrs; "
                          "d=lambda v: v.decode() if isinstance(v, bytes) else str(v); "
                          "print(d(a['state']) + '|' + d(a['reason']))\" '" + h5.string() + "' > '" + o.string() + "'";
  if (std::system(cmd.c_str()) != 0) return "(unreadable)";
  std::ifstream in(o);
  std::string s;
  std::getline(in, s);
  return s;
}

void expect_times(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
}

}  // namespace

TEST(RunLoop, OutputTimesAndTimeSeriesCadence) {
  SteppingModel m;
  const LoopRun r = run_model(m, "cadence", 0.1, 0.025, 0.03);
  EXPECT_EQ(r.code, sl::kExitOk);
  // steps of 0.01 cut to land on 0.025, 0.05, 0.075, 0.1
  expect_times(m.snapshot_times, {0.0, 0.025, 0.05, 0.075, 0.1});
  EXPECT_EQ(m.snapshot_times[3], 3 * 0.025);  // a multiple of the interval, not a sum
  // a row once 0.03 s have passed since the last one written, and the last row
  expect_times(r.csv_times, {0.01, 0.045, 0.075, 0.1});
  EXPECT_EQ(m.records, 1);
  EXPECT_EQ(m.conclusions, 1);
  EXPECT_EQ(status_of(r.dir / "run.h5"), "completed|reached run.t_end");
  fs::remove_all(r.dir.parent_path());
}

TEST(RunLoop, AccumulatedOutputClock) {
  SteppingModel m;
  m.clock = sl::OutputClock::accumulated;
  m.dt = 0.05;
  const LoopRun r = run_model(m, "accumulated", 0.5, 0.05, 0.0);
  EXPECT_EQ(r.code, sl::kExitOk);
  ASSERT_EQ(m.snapshot_times.size(), 11u);
  double t = 0.0;
  for (std::size_t k = 1; k < m.snapshot_times.size(); ++k) {
    t += 0.05;
    EXPECT_EQ(m.snapshot_times[k], std::min(t, 0.5)) << k;
  }
  EXPECT_EQ(r.csv_times.size(), 10u);  // every step
  fs::remove_all(r.dir.parent_path());
}

TEST(RunLoop, ModelThatEndsItselfGetsItsLastFieldOutput) {
  SteppingModel m;
  m.end_at = 0.063;
  m.dt = 0.009;
  const LoopRun r = run_model(m, "ends", 1.0, 0.05, 0.02);
  EXPECT_EQ(r.code, sl::kExitOk);
  ASSERT_EQ(m.snapshot_times.size(), 3u);
  EXPECT_NEAR(m.snapshot_times.back(), 0.068, 1e-12);  // 0.05 + 2 steps: the step that ended it
  ASSERT_FALSE(r.csv_times.empty());
  EXPECT_NEAR(r.csv_times.back(), 0.068, 1e-12);
  EXPECT_EQ(m.conclusions, 1);
  fs::remove_all(r.dir.parent_path());
}

TEST(RunLoop, FailureAndNaNStopTheRunFailed) {
  {
    SteppingModel m;
    m.fail_at = 0.05;
    const LoopRun r = run_model(m, "fail", 1.0, 0.025, 0.0);
    EXPECT_EQ(r.code, sl::kExitNumerical);
    EXPECT_EQ(m.records, 1);
    EXPECT_EQ(m.conclusions, 0);
    EXPECT_EQ(status_of(r.dir / "run.h5"), "failed|step 6: the stand-in failed");
    ASSERT_FALSE(r.csv_times.empty());
    EXPECT_NEAR(r.csv_times.back(), 0.05, 1e-12);  // the output up to the stop is kept
  }
  {
    SteppingModel m;
    m.nan_at = 0.03;
    m.fail_at = 0.03;  // NaN is reported before the failure advance() returned
    const LoopRun r = run_model(m, "nan", 1.0, 0.025, 0.0);
    EXPECT_EQ(r.code, sl::kExitNumerical);
    EXPECT_EQ(status_of(r.dir / "run.h5"), "failed|step 4: x is NaN");
    fs::remove_all(r.dir.parent_path());
  }
}
