# CUDA backend: compiled when nvcc is found (cmake/Cuda.cmake), else a stub answers "no CUDA".
if(FLUIDSIM_HAVE_CUDA)
  target_sources(fluid_sim PRIVATE cuda_devices.cu cuda_solver.cu cuda_surface.cu
    sph_cell_grid.cu sph_particle_kernels.cu sph_stage_timer.cu sph_step_control.cu
    cuda_dfsph_solver.cu cuda_particle_transfer.cu dfsph_kernels.cu dfsph_sweep_loop.cu
    surface_binning.cu surface_bricks.cu surface_field.cu surface_mesh.cu)
  # Static cudart: a bundle then needs only the driver's libcuda on the host.
  target_link_libraries(fluid_sim PUBLIC CUDA::cudart_static)
  target_compile_definitions(fluid_sim PUBLIC FLUIDSIM_HAVE_CUDA=1)
  target_compile_options(fluid_sim PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo>)
else()
  target_sources(fluid_sim PRIVATE cuda_devices_none.cpp)
endif()
