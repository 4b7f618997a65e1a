# Forced heave of a half-submerged circular cylinder (issue #11, must-show 4): validation driver.
add_executable(validation_heave heave.cpp)
target_link_libraries(validation_heave PRIVATE sidelaunch_solver sidelaunch_motion sidelaunch_warnings)
# CI's fast version: omega sqrt(R/g) = 1.1 alone (the cheapest tank; about 2 min in Release;
# measured a* +1.6 %, b* +6.5 % against Ursell), against the same 10 % bar; heavy.
add_test(NAME Heave.HalfCylinderOmega11
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run.py --build ${CMAKE_BINARY_DIR} --omega 1.1
                 --out ${CMAKE_BINARY_DIR}/validation_out/heave)
set_tests_properties(Heave.HalfCylinderOmega11 PROPERTIES LABELS "solver-heavy" ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
