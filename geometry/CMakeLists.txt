sidelaunch_module(NAME geometry DEPS Eigen3::Eigen)
