# Reproducible performance measurements (never timed tests). Each benchmarks/<name>.cpp becomes
# bench_<name>; each prints the machine, thread count and its table.
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(FILTER bench_srcs EXCLUDE REGEX ".*/bench_common\\.cpp$")
if(NOT SIDELAUNCH_MPI)  # bench_mpi_*: MPI builds only
  list(FILTER bench_srcs EXCLUDE REGEX ".*/mpi_[^/]*\\.cpp$")
endif()
add_library(sidelaunch_bench_common STATIC bench_common.cpp)
target_include_directories(sidelaunch_bench_common PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sidelaunch_bench_common PUBLIC OpenMP::OpenMP_CXX PRIVATE sidelaunch_warnings)
foreach(src ${bench_srcs})
  get_filename_component(nm ${src} NAME_WE)
  add_executable(bench_${nm} ${src})
  target_link_libraries(bench_${nm} PRIVATE sidelaunch_app sidelaunch_bench_common sidelaunch_warnings)
  if(nm STREQUAL "poisson" AND HYPRE_FOUND AND MPI_FOUND)
    target_link_libraries(bench_${nm} PRIVATE HYPRE::HYPRE MPI::MPI_C)
    target_compile_definitions(bench_${nm} PRIVATE SIDELAUNCH_HAVE_HYPRE=1)
  endif()
endforeach()
