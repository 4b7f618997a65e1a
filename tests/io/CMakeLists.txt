sidelaunch_test_dir(NAME io DEPS sidelaunch_io)
