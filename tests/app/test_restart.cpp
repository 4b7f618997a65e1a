// Checkpoint and restart (issue 13, Must show 3 and 4), through the `sidelaunch` executable: a
// run stopped by a signal writes a checkpoint, and `sidelaunch restart` gives time series, events
// and fields bitwise equal to the uninterrupted run; a run killed (SIGKILL) at 20 random moments
// leaves files that h5py and ParaView open, and every restart from the last checkpoint equals the
// uninterrupted run.
#include "tests/app/cli_test_util.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using sl::test::kBinary;
using sl::test::slurp;
const std::string kScripts = SIDELAUNCH_SOURCE_DIR "/tests/app/";

fs::path scratch() { return sl::test::scratch_dir("sl_test_restart"); }

int sh(const std::string& cmd) { return sl::test::exit_code(std::system(cmd.c_str())); }

// `sidelaunch run 2a` with checkpoints, as a child process (stdout/stderr to files in dir).
pid_t start_run(const fs::path& dir, const std::vector<std::string>& extra) {
  fs::create_directories(dir);
  std::vector<std::string> args = {kBinary, "run", "2a", "--out", dir.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::fflush(stdout);  // else the child's freopen writes this process's pending output again
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string log = (dir / "log.txt").string();
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(kBinary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

// The outputs of two runs are the same: CSV and events CSV byte for byte, the HDF5 datasets bitwise.
void expect_same(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(slurp(a / "2a.csv"), slurp(b / "2a.csv")) << b;
  EXPECT_EQ(slurp(a / "2a.events.csv"), slurp(b / "2a.events.csv")) << b;
  EXPECT_EQ(slurp(a / "2a.xmf"), slurp(b / "2a.xmf")) << b;
  EXPECT_EQ(sh("/usr/bin/python3 " + kScripts + "h5_same.py '" + (a / "2a.h5").string() + "' '" + (b / "2a.h5").string() +
               "' >'" + (b / "same.txt").string() + "' 2>&1"),
            0)
      << slurp(b / "same.txt");
}

const std::vector<std::string> kCase = {"--set", "run.t_end=8", "--set", "output.checkpoint_interval=0.1",
                                        "--set", "output.interval=0.25", "--threads", "1"};

}  // namespace

TEST(Restart, SignalWritesACheckpointAndTheRestartIsBitwiseTheUninterruptedRun) {
  const fs::path full = scratch() / "full", cut = scratch() / "cut";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_exit(start_run(full, kCase)), 0) << slurp(full / "log.txt");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // SIGTERM in the middle of the run: "interrupted", a checkpoint where it stopped.
  const pid_t pid = start_run(cut, kCase);
  std::this_thread::sleep_for(std::chrono::duration<double>(0.5 * wall));
  kill(pid, SIGTERM);
  const int code = wait_exit(pid);
  if (code == 0) GTEST_SKIP() << "the run ended before the signal (" << wall << " s)";
  ASSERT_EQ(code, 128 + SIGTERM) << slurp(cut / "log.txt");
  EXPECT_NE(slurp(cut / "log.txt").find("checkpoint at t ="), std::string::npos) << slurp(cut / "log.txt");
  ASSERT_TRUE(fs::exists(cut / "2a.checkpoint.h5"));
  const std::string restart = kBinary + " restart '" + cut.string() + "' --threads 1 >'" + (cut / "restart.txt").string() + "' 2>&1";
  ASSERT_EQ(sh(restart), 0) << slurp(cut / "restart.txt");
  expect_same(full, cut);
  // The chain of runs is recorded.
  EXPECT_EQ(sh("/usr/bin/python3 -c \"import h5py,sys; c=h5py.File(sys.argv[1])['metadata'].attrs['case_chain']; "
               "c=c.decode() if isinstance(c,bytes) else c; sys.exit(0 if 'restart:' in c and 'run:' in c else 1)\" '" +
               (cut / "2a.h5").string() + "'"),
            0);
  // No checkpoint: a clear error.
  fs::create_directories(scratch() / "none");
  EXPECT_EQ(sh(kBinary + " restart '" + (scratch() / "none").string() + "' 2>/dev/null"), 2);
  // A checkpoint of another format (an older version's magic) is refused by name, not read.
  fs::create_directories(scratch() / "old");
  for (const char* f : {"2a.checkpoint.h5", "2a.h5"}) fs::copy_file(cut / f, scratch() / "old" / f);
  ASSERT_EQ(sh("/usr/bin/python3 -c \"import h5py,numpy,sys; f=h5py.File(sys.argv[1],'r+'); del f['magic']; "
               "f['magic']=numpy.frombuffer(b'sidelaunch checkpoint 1',dtype=numpy.uint8)\" '" +
               (scratch() / "old" / "2a.checkpoint.h5").string() + "'"),
            0);
  EXPECT_NE(sh(kBinary + " restart '" + (scratch() / "old").string() + "' >'" + (scratch() / "old.txt").string() + "' 2>&1"), 0);
  EXPECT_NE(slurp(scratch() / "old.txt").find("a checkpoint of format 1, written by another sidelaunch version"),
            std::string::npos)
      << slurp(scratch() / "old.txt");
  fs::remove_all(scratch());
}

TEST(Restart, KilledAtTwentyRandomMomentsFilesOpenAndRestartsEqualTheUninterruptedRun) {
  const fs::path full = scratch() / "full";
  // The uninterrupted run, timed: its wall time and when its first checkpoint appeared.
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t full_pid = start_run(full, kCase);
  int st = 0;
  bool reaped = false;
  while (!fs::exists(full / "2a.checkpoint.h5") && !(reaped = waitpid(full_pid, &st, WNOHANG) == full_pid))
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!reaped) waitpid(full_pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << slurp(full / "log.txt");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_LT(first, wall);
  // 5 kills at any moment of the run (start-up included: the files must still open), 15 after the
  // first checkpoint (each must restart).
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> any_time(0.0, wall), after(first + 0.05 * (wall - first), first + 0.95 * (wall - first));
  int expect_checkpoints = 0, torn_first = 0;
  std::vector<std::string> h5s, xmfs;
  std::vector<fs::path> with_checkpoint;
  for (int k = 0; k < 20; ++k) {
    const fs::path dir = scratch() / ("kill" + std::to_string(k));
    const pid_t pid = start_run(dir, kCase);
    const bool late = k >= 5;
    expect_checkpoints += late ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::duration<double>(late ? after(rng) : any_time(rng)));
    kill(pid, SIGKILL);
    wait_exit(pid);
    // A kill while the first checkpoint is written leaves its .tmp and no checkpoint (the
    // rename has not happened): restart must refuse the folder, not read the torn file. Only an
    // early kill can land there (the late ones come after the first checkpoint).
    if (fs::exists(dir / "2a.checkpoint.h5.tmp") && !fs::exists(dir / "2a.checkpoint.h5")) {
      EXPECT_FALSE(late) << dir;
      EXPECT_EQ(sh(kBinary + " restart '" + dir.string() + "' >'" + (dir / "restart.txt").string() + "' 2>&1"), 2) << dir;
      EXPECT_NE(slurp(dir / "restart.txt").find("no checkpoint"), std::string::npos) << slurp(dir / "restart.txt");
      ++torn_first;
    }
    for (const char* f : {"2a.h5", "2a.checkpoint.h5"})
      if (fs::exists(dir / f)) h5s.push_back((dir / f).string());
    if (fs::exists(dir / "2a.xmf")) xmfs.push_back((dir / "2a.xmf").string());
    if (fs::exists(dir / "2a.checkpoint.h5")) with_checkpoint.push_back(dir);
  }
  // Every file opens and reads, except what a kill inside one of the run's own flushes can leave
  // (a dataset referencing space the flush had not yet declared; io/h5_output.hpp): counted and
  // printed. The checkpoints read in full, and every restart below reads the killed run's
  // snapshots and time-series rows up to its checkpoint from its file.
  std::string list;
  for (const auto& h : h5s) list += " '" + h + "'";
  EXPECT_EQ(sh("/usr/bin/python3 " + kScripts + "h5_open_all.py --killed" + list + " >'" + (scratch() / "h5.txt").string() +
               "' 2>&1"),
            0)
      << slurp(scratch() / "h5.txt");
  const std::string h5_report = slurp(scratch() / "h5.txt");
  const auto up = h5_report.find("h5_unreadable_parts ");
  const int unreadable = up == std::string::npos ? -1 : std::atoi(h5_report.c_str() + up + 20);
  // The time-series columns never gain space in place (one chunk each, rebuilt unlinked when
  // full or given an attribute: io/h5_output.cpp), so no kill leaves one unreadable; before,
  // 20-kill runs of this test left 37, 0, 15 and 34 of them.
  EXPECT_EQ(h5_report.find(":/timeseries/"), std::string::npos) << h5_report;
  for (const char* pv : {"/usr/bin/pvbatch", "/usr/local/bin/pvbatch"}) {
    if (!fs::exists(pv) || xmfs.empty()) continue;
    std::string xl;
    for (const auto& x : xmfs) xl += " '" + x + "'";
    EXPECT_EQ(sh(std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + pv + " " + kScripts +
                 "pv_open_all.py" + xl + " >'" + (scratch() / "pv.txt").string() + "' 2>&1"),
              0)
        << slurp(scratch() / "pv.txt");
    break;
  }
  // Every kill after the first checkpoint left one; each restarts to the uninterrupted run.
  EXPECT_GE(static_cast<int>(with_checkpoint.size()), expect_checkpoints);
  for (const auto& dir : with_checkpoint) {
    ASSERT_EQ(sh(kBinary + " restart '" + dir.string() + "' --threads 1 >'" + (dir / "restart.txt").string() + "' 2>&1"), 0)
        << dir << "\n" << slurp(dir / "restart.txt");
    expect_same(full, dir);
  }
  std::printf("restart: %zu of 20 kills left a checkpoint, %d a torn first one (refused); %zu HDF5 files and %zu XDMF "
              "files opened, %d datasets unreadable after a kill inside a flush\n",
              with_checkpoint.size(), torn_first, h5s.size(), xmfs.size(), unreadable);
  fs::remove_all(scratch());
}

// Every flow model (the fluid with the hull held, the forced hull, the coupled launch): a run
// killed after its first checkpoints restarts to the uninterrupted run, bitwise, on 2 threads.
TEST(Restart, FlowModelsRestartBitwise) {
  const std::vector<std::string> common = {"--set", "grid.ny=80",  "--set", "grid.nz=30", "--set", "output.interval=0.1",
                                           "--set", "output.checkpoint_interval=0.05", "--threads", "2",
                                           "--set", "probes.points=[[0, 0.6, -0.1]]"};
  // the probe's summary rows (extrema and mean over every step, carried through the checkpoint)
  auto probe_rows = [](const fs::path& dir) {
    std::istringstream in(slurp(dir / "2a.summary.csv"));
    std::string rows;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("probe0_", 0) == 0) rows += line + "\n";
    return rows;
  };
  const std::vector<std::vector<std::string>> models = {
      {"--set", "run.model=fluid", "--set", "run.t_end=1"},
      {"--set", "run.model=forced", "--set", "forced.amplitude=[0,0,0.01,0,0.02,0]", "--set", "forced.ramp=0.3",
       "--set", "forced.fit_skip=0.5", "--set", "sleigh.mu_M=0", "--set", "run.t_end=1"},
      {"--set", "run.model=coupled", "--set", "run.t_end=1"}};
  for (const auto& m : models) {
    std::vector<std::string> args = m;
    args.insert(args.end(), common.begin(), common.end());
    const fs::path full = scratch() / "full", cut = scratch() / "cut";
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(wait_exit(start_run(full, args)), 0) << m[1] << "\n" << slurp(full / "log.txt");
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const pid_t pid = start_run(cut, args);
    // killed once a checkpoint or two are on disk (or, if it is that fast, after it ended)
    while (!fs::exists(cut / "2a.checkpoint.h5") &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 60 * wall + 60)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::this_thread::sleep_for(std::chrono::duration<double>(0.2 * wall));
    kill(pid, SIGKILL);
    wait_exit(pid);
    ASSERT_TRUE(fs::exists(cut / "2a.checkpoint.h5")) << m[1];
    ASSERT_EQ(sh(kBinary + " restart '" + cut.string() + "' --threads 2 >'" + (cut / "restart.txt").string() + "' 2>&1"), 0)
        << m[1] << "\n" << slurp(cut / "restart.txt");
    expect_same(full, cut);
    const std::string probes_full = probe_rows(full);
    EXPECT_EQ(std::count(probes_full.begin(), probes_full.end(), '\n'), 3) << probes_full;
    EXPECT_EQ(probes_full, probe_rows(cut)) << m[1];
    std::printf("restart: %s restarted bitwise\n", m[1].c_str());
    fs::remove_all(scratch());
  }
}
