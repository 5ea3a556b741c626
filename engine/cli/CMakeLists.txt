add_executable(fluidsim main.cpp cli_checks.cpp render_command.cpp info_command.cpp compare_command.cpp validate_command.cpp bench_command.cpp)
target_link_libraries(fluidsim PRIVATE fluid_engine CLI11::CLI11 fluid_warnings)
# build/fluidsim: the path the README gives.
set_target_properties(fluidsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
