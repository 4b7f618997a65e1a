sidelaunch_test_dir(NAME motion DEPS sidelaunch_motion)
