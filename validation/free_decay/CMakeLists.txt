# Free heave decay of a half-submerged circular cylinder (issue must-show "free heave decay"):
# validation driver. The coupled step (app/coupled_step.hpp) lives in sidelaunch_app. No CTest
# test: the default run takes minutes (validation/free_decay/run.py, validation/run-all).
add_executable(validation_free_decay free_decay.cpp)
target_link_libraries(validation_free_decay PRIVATE sidelaunch_app sidelaunch_solver sidelaunch_motion sidelaunch_warnings)
