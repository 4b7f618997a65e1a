# motion/ never links solver/: the body sees the fluid only through a Wrench callback.
sidelaunch_module(NAME motion DEPS sidelaunch_geometry Eigen3::Eigen)
