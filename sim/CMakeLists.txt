# fluid_sim: physics and geometry compute (no OpenGL, no EGL). Each folder adds its own sources.
add_library(fluid_sim STATIC core/parallel_for.cpp core/stop_request.cpp)
target_include_directories(fluid_sim PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(fluid_sim PUBLIC Threads::Threads PRIVATE fluid_warnings)
add_subdirectory(neighbors)
add_subdirectory(obstacles)
add_subdirectory(sph)
add_subdirectory(surface)
add_subdirectory(cuda)
