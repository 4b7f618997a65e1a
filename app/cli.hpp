// The `sidelaunch` command line (CLI11): check CASE | run CASE [--set k=v ...] [--out DIR]
// [--threads N] | presets | preset NAME | keys | --version. Exit codes: 0 ok, 2 input error
// (nothing written), 1 run failure.
#pragma once

namespace sl {

int cli_main(int argc, char** argv);

}  // namespace sl
