# SPH kernels, neighbour grid, the CPU solver and its thread pool. The hydrostatic column (about 18 s on one
# core) has its own executable so CTest can run it beside the others.
fluid_add_test(sph_tests
  sph_kernels_test.cpp
  neighbor_grid_test.cpp
  particle_fill_test.cpp
  periodic_test.cpp
  flow_options_test.cpp
  sph_solver_test.cpp
  substep_observer_test.cpp
  thread_pool_test.cpp)
fluid_add_test(sph_hydrostatic_tests hydrostatic_test.cpp)
# DFSPH: hydrostatic column and scene keys; thread-count determinism and the dam break against
# WCSPH in a second executable (each about 10 s on one core).
fluid_add_test(sph_dfsph_tests dfsph_test.cpp)
fluid_add_test(sph_dfsph_dam_break_tests dfsph_dam_break_test.cpp)
# Stress suite of both CPU solvers (stress_test.cpp); FLUIDSIM_STRESS_LARGE=1 runs bigger sizes.
fluid_add_test(sph_stress_tests stress_test.cpp)
# render --stats (CSV writer and through the fluidsim binary), and a run that cannot go on.
fluid_add_test(sph_stats_cli_tests stats_cli_test.cpp)
# Boundary particles (Akinci volumes, box sampler).
fluid_add_test(sph_boundary_tests boundary_particles_test.cpp)
# Obstacle meshes: inside test, samples and volumes, face collision, both solvers around a block.
fluid_add_test(sph_obstacle_tests obstacle_test.cpp)
