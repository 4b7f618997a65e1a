# Warnings on for every sidelaunch target (not for third-party headers, which are SYSTEM).
add_library(sidelaunch_warnings INTERFACE)
target_compile_options(sidelaunch_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
