// The progress report (io/progress.hpp): its line, an ETA that waits for a measured pace, and
// whole lines every few seconds when stderr is a file (a batch job), where it used to print
// nothing at all.
#include "io/progress.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace {

TEST(Progress, LineFormat) {
  const std::string l = sl::io::Progress::line(1.0, 3.0, 120, 2.5e-3, 20.0);
  EXPECT_NE(l.find("t = 1.0000 / 3 s"), std::string::npos) << l;
  EXPECT_NE(l.find("step 120"), std::string::npos) << l;
  EXPECT_NE(l.find("dt = 2.500e-03 s"), std::string::npos) << l;
  EXPECT_NE(l.find("ETA 0:00:20"), std::string::npos) << l;
  EXPECT_NE(sl::io::Progress::line(0.1, 3.0, 1, 1e-3, -1.0).find("ETA --:--:--"), std::string::npos);
}

// The ETA comes from the pace since the first update: 10 s for 1 of 3 s -> 20 s left. It is
// unknown before 1 s of wall time or 1 % of the run (the first ETA of a 9 s run used to read
// 11 min: the set-up time was counted as if it were the pace).
TEST(Progress, EtaWaitsForAMeasuredPace) {
  using P = sl::io::Progress;
  EXPECT_DOUBLE_EQ(P::eta(0.0, 0.0, 1.0, 10.0, 3.0), 20.0);
  EXPECT_DOUBLE_EQ(P::eta(0.5, 2.0, 1.5, 12.0, 3.0), 15.0);  // the pace after the start only
  EXPECT_LT(P::eta(0.0, 0.0, 1.0, 0.5, 3.0), 0.0);           // under 1 s of wall time
  EXPECT_LT(P::eta(0.0, 0.0, 0.02, 5.0, 3.0), 0.0);          // under 1 % of the run
  EXPECT_EQ(P::eta(0.0, 0.0, 3.0, 5.0, 3.0), 0.0);
}

// stderr redirected to a file: whole lines, one per interval, no carriage returns.
TEST(Progress, BatchJobGetsALineEveryInterval) {
  const std::filesystem::path f =
      std::filesystem::temp_directory_path() / ("sl_progress_" + std::to_string(getpid()) + ".txt");
  std::fflush(stderr);
  const int saved = dup(STDERR_FILENO);
  const int fd = open(f.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  dup2(fd, STDERR_FILENO);
  close(fd);
  {
    sl::io::Progress p(3.0, -1, 0.05);
    EXPECT_EQ(p.mode(), sl::io::Progress::Mode::lines);
    const auto t0 = std::chrono::steady_clock::now();
    long step = 0;
    while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(420)) {
      p.update(0.001 * static_cast<double>(step), step, 1e-3);
      ++step;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    p.finish();
  }
  std::fflush(stderr);
  dup2(saved, STDERR_FILENO);
  close(saved);
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::filesystem::remove(f);
  int lines = 0;
  for (char ch : text) lines += ch == '\n';
  std::printf("[progress] %d lines in 0.42 s at a 0.05 s interval:\n%s", lines, text.c_str());
  EXPECT_GE(lines, 4);
  EXPECT_LE(lines, 9);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("sidelaunch: t = "), std::string::npos);
  EXPECT_FALSE(sl::io::Progress(3.0, 0).enabled());
}

}  // namespace
