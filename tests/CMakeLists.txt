# tests/ mirrors the modules: one GoogleTest binary per folder.
add_subdirectory(geometry)
add_subdirectory(solver)
add_subdirectory(motion)
add_subdirectory(io)
add_subdirectory(config)
add_subdirectory(app)
