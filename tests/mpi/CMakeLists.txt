# The MPI tests (SIDELAUNCH_MPI=ON): one GoogleTest binary run by mpiexec on 1, 2, 3 and 4 ranks
# (oversubscribed on a 2-core machine: correctness, not speed). Each rank builds the whole
# problem serially too and checks its slab against it. Label `mpi`: `ctest -L mpi`.
file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(test_mpi ${srcs})
target_link_libraries(test_mpi PRIVATE sidelaunch_solver sidelaunch_io GTest::gtest sidelaunch_warnings)
if(NOT SIDELAUNCH_MPIEXEC)
  message(FATAL_ERROR "SIDELAUNCH_MPI=ON: mpiexec was not found (Debian package openmpi-bin)")
endif()
foreach(np 1 2 3 4)
  add_test(NAME Mpi.Np${np}
           COMMAND ${SIDELAUNCH_MPIEXEC} -n ${np} --oversubscribe --bind-to none $<TARGET_FILE:test_mpi>)
  # Root in CI containers; one OpenMP thread per rank (the ranks share two cores).
  set_tests_properties(Mpi.Np${np} PROPERTIES LABELS mpi TIMEOUT 600
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMPI_MCA_mpi_yield_when_idle=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
endforeach()
# The executable of an MPI build refuses a run on two ranks (only the pressure solvers are
# decomposed so far): a non-zero exit, the message, and no output directory.
add_test(NAME Mpi.RunOnTwoRanksIsRefused
         COMMAND sh -c "out=$(\"$0\" -n 2 --oversubscribe \"$1\" run 2a --out \"$2\" 2>&1); rc=$?; echo \"$out\"; echo \"exit code $rc\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'start it on one rank' && [ ! -e \"$2\" ]"
                 ${SIDELAUNCH_MPIEXEC} $<TARGET_FILE:sidelaunch> ${CMAKE_CURRENT_BINARY_DIR}/refused-run)
set_tests_properties(Mpi.RunOnTwoRanksIsRefused PROPERTIES LABELS mpi TIMEOUT 120
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
# ParaView's own readers open the file the ranks wrote together (MpiOutput on 3 ranks leaves it in
# mpi_output/np3/shared): 13 x 6 x 5 = 390 cells, 2 time steps, the arrays written.
find_program(SIDELAUNCH_PVBATCH NAMES pvbatch)
if(SIDELAUNCH_PVBATCH)
  add_test(NAME Mpi.ParallelOutputOpensInParaView
           COMMAND ${SIDELAUNCH_PVBATCH} ${PROJECT_SOURCE_DIR}/tests/io/pv_check.py
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_output/np3/shared/run.xmf 390 2 p u surface_labels)
  set_tests_properties(Mpi.ParallelOutputOpensInParaView PROPERTIES LABELS mpi DEPENDS Mpi.Np3 TIMEOUT 300
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
