# Obstacle meshes: their solids sampled as boundary particles, their faces as a collider.
target_sources(fluid_sim PRIVATE
  obstacle_samples.cpp
  obstacle_solid.cpp
  thin_parts.cpp
  triangle_bins.cpp
  triangle_collider.cpp)
