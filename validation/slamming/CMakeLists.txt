# Wedge water entry (issue #11 must-show 5): validate_slamming, run by validation/slamming/run.py.
add_executable(validate_slamming slamming.cpp)
target_link_libraries(validate_slamming PRIVATE sidelaunch_solver OpenMP::OpenMP_CXX sidelaunch_warnings)
# CI's fast version: β = 30° at h = 5 mm (about 40 s in Release; measured −6.1 % against 6.92),
# against the same 15 % bar; heavy (minutes under the sanitizers).
add_test(NAME Slamming.Wedge30Coarse
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run.py --build ${CMAKE_BINARY_DIR} --grids 0.005 --betas 30
                 --out ${CMAKE_BINARY_DIR}/validation_out/slamming)
set_tests_properties(Slamming.Wedge30Coarse PROPERTIES LABELS "solver-heavy" ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
