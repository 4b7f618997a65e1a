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
# each TEST registered with ctest (gtest_discover_tests) with one label: the module's name, with
# "-slow" appended for tests whose name contains "Slow" (long validations, left to
# validation/run-all) and "-heavy" for those whose name contains "Heavy" (minutes under the
# sanitizers). ctest matches labels as regular expressions, so `ctest -L solver` runs every solver
# test and `ctest -LE slow` every test but the slow ones; CI runs `ctest -LE slow` in Release and
# `ctest -LE "slow|heavy"` under the sanitizers. (One label per test: a list of labels does not
# survive gtest_discover_tests' PROPERTIES.)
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
  gtest_discover_tests(test_${T_NAME} TEST_FILTER "-*Slow*:*Heavy*" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 1200 LABELS "${T_NAME}")
  gtest_discover_tests(test_${T_NAME} TEST_FILTER "*Slow*" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 3600 LABELS "${T_NAME}-slow")
  gtest_discover_tests(test_${T_NAME} TEST_FILTER "*Heavy*-*Slow*" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 1200 LABELS "${T_NAME}-heavy")
endfunction()
