sidelaunch_test_dir(NAME app DEPS sidelaunch_app)
