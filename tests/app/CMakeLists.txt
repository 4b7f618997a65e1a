sidelaunch_test_dir(NAME app DEPS sidelaunch_app)
# The CLI tests run the real executable.
add_dependencies(test_app sidelaunch)
