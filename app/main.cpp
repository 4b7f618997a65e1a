// sidelaunch: command-line entry point (check | run | presets | preset | keys); see app/cli.hpp.
#include "app/cli.hpp"

int main(int argc, char** argv) { return sl::cli_main(argc, argv); }
