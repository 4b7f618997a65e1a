# The `sidelaunch` executable: CLI, and the time loop that owns a fluid and a body.
file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(FILTER app_srcs EXCLUDE REGEX ".*/main\\.cpp$")
add_library(sidelaunch_app STATIC ${app_srcs})
target_include_directories(sidelaunch_app PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sidelaunch_app PUBLIC sidelaunch_solver sidelaunch_motion sidelaunch_io sidelaunch_config
                      CLI11::CLI11 PRIVATE sidelaunch_warnings)
add_executable(sidelaunch main.cpp)
target_link_libraries(sidelaunch PRIVATE sidelaunch_app sidelaunch_warnings)
# One documented place for the executable: <build>/sidelaunch (build/release/sidelaunch).
set_target_properties(sidelaunch PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
