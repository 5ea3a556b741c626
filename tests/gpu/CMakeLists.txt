# GPU tests: plain executables run by tests/gpu/run.sh on a GPU host, never registered with CTest
# (CI has no GPU). They are built into ${CMAKE_BINARY_DIR}/tests/gpu, which scripts/bundle.sh
# packs as the bundle's gpu-tests/.
add_executable(cuda_solver_test cuda_solver_test.cpp)
target_link_libraries(cuda_solver_test PRIVATE fluid_sim GTest::gtest_main fluid_warnings)
set_target_properties(cuda_solver_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/gpu")

# The CUDA DFSPH backend against the CPU one.
add_executable(cuda_dfsph_test cuda_dfsph_test.cpp)
target_link_libraries(cuda_dfsph_test PRIVATE fluid_sim GTest::gtest_main fluid_warnings)
set_target_properties(cuda_dfsph_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/gpu")

# The stress suite (tests/sph/stress_suite.h) on the CUDA backend.
add_executable(cuda_stress_test cuda_stress_test.cpp)
target_link_libraries(cuda_stress_test PRIVATE fluid_sim GTest::gtest_main fluid_warnings)
set_target_properties(cuda_stress_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/gpu")

# The CUDA surface extractor's tests, written in their own file.
include(${CMAKE_CURRENT_SOURCE_DIR}/surface_tests.cmake OPTIONAL)

# CUDA-OpenGL interop of the renderer's fluid buffers (engine/gl/cuda_gl_interop.h) and the
# asynchronous readback, on the NVIDIA EGL device of CUDA device 0.
add_executable(interop_test interop_test.cpp interop_kernels.cu
  ${PROJECT_SOURCE_DIR}/tests/gl/test_meshes.cpp)
target_link_libraries(interop_test PRIVATE fluid_engine fluid_sim GTest::gtest_main fluid_warnings)
set_target_properties(interop_test PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/gpu")
