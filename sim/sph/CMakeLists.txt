# SPH solver: shared per-particle maths in headers, CPU backend loops in cpu_solver.cpp.
target_sources(fluid_sim PRIVATE
  boundary_particles.cpp
  cpu_solver.cpp
  density_stats.cpp
  dfsph_setup.cpp
  dfsph_solver.cpp
  failure_report.cpp
  particle_fill.cpp
  sph_constants.cpp
  viscous_step.cpp
  wall_particles.cpp)
