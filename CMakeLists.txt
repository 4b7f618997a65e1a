# sidelaunch: one build, a library per folder (geometry, solver, motion, io, config)
# and the `sidelaunch` executable in app/. Dependencies point one way:
# app -> {solver, motion, io, config}; solver -> geometry; motion -> geometry; io -> {solver, geometry};
# config -> geometry (the hull a case describes).
cmake_minimum_required(VERSION 3.20)
project(sidelaunch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release, Debug, RelWithDebInfo, Sanitize)" FORCE)
endif()

option(SIDELAUNCH_MPI "Build with MPI slab decomposition (so far: Comm, the pressure solvers, the filled flow core and the HDF5 output; tests/mpi)" OFF)
option(SIDELAUNCH_HYPRE_BENCH "Compare against hypre PFMG in benchmarks/ when libHYPRE is found" ON)
option(SIDELAUNCH_TESTS "Build the tests" ON)
option(SIDELAUNCH_BENCHMARKS "Build the benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SidelaunchDependencies)
include(SidelaunchWarnings)

# Sanitize: address + undefined, with debug info and light optimisation.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
    CACHE STRING "" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -march=x86-64-v2" CACHE STRING "" FORCE)

include(SidelaunchModule)

add_subdirectory(geometry)
add_subdirectory(solver)
add_subdirectory(motion)
add_subdirectory(io)
add_subdirectory(config)
add_subdirectory(app)

if(SIDELAUNCH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SIDELAUNCH_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
add_subdirectory(validation/slamming)
add_subdirectory(validation/heave)
add_subdirectory(validation/free_decay)
