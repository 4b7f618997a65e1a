sidelaunch_test_dir(NAME solver DEPS sidelaunch_solver)
