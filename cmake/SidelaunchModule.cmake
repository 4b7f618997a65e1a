# sidelaunch_module(NAME name DEPS ...): one library per folder, sources globbed from the folder
# (recursively), public include root = the repository root (so headers are included as
# "solver/grid.hpp").
function(sidelaunch_module)
  cmake_parse_arguments(M "" "NAME" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  if(NOT srcs)  # header-only so far
    add_library(sidelaunch_${M_NAME} INTERFACE)
    target_include_directories(sidelaunch_${M_NAME} INTERFACE "${PROJECT_SOURCE_DIR}")
    target_link_libraries(sidelaunch_${M_NAME} INTERFACE ${M_DEPS})
    return()
  endif()
  add_library(sidelaunch_${M_NAME} STATIC ${srcs})
  target_include_directories(sidelaunch_${M_NAME} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(sidelaunch_${M_NAME} PUBLIC ${M_DEPS} PRIVATE sidelaunch_warnings)
endfunction()

# sidelaunch_test_dir(module DEPS ...): every tests/<module>/*.cpp into one GoogleTest binary,
# each TEST registered with ctest (gtest_discover_tests). Tests whose name contains "Slow" are
# labelled "slow"; CI runs everything else.
function(sidelaunch_test_dir)
  cmake_parse_arguments(T "" "NAME" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${T_NAME} ${srcs})
  target_link_libraries(test_${T_NAME} PRIVATE ${T_DEPS} GTest::gtest_main sidelaunch_warnings)
  target_compile_definitions(test_${T_NAME} PRIVATE
    SIDELAUNCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SIDELAUNCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
endfunction()
