sidelaunch_test_dir(NAME config DEPS sidelaunch_config)
