// The exit codes of `sidelaunch` (README "Exit codes"), distinct so batch scripts can tell a bad
// case from a failed launch from a numerical failure.
#pragma once

namespace sl {

enum ExitCode : int {
  kExitOk = 0,             // completed; for a launch: reached t_end with no risk event
  kExitInternal = 1,       // an error of the program or the system (e.g. the disk filled up)
  kExitInput = 2,          // bad input: nothing was run, no output written
  kExitLaunchFailed = 3,   // the launch failed: a risk event (quay re-contact, far-side or bottom
                           // contact, capsize, heel beyond run.heel_limit)
  kExitNumerical = 4,      // numerical failure: divergence, NaN/Inf, time-step collapse, solver
  kExitInterrupted = 128,  // + the signal number: stopped by SIGINT (130), SIGTERM (143), SIGHUP (129)
};

}  // namespace sl
