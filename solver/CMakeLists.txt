sidelaunch_module(NAME solver DEPS sidelaunch_geometry Eigen3::Eigen OpenMP::OpenMP_CXX CHOLMOD::CHOLMOD)
