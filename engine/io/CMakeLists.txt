# Output writers: atomic files, PNG, MP4 (libav), particle PLY, progress reporting.
target_sources(fluid_engine PRIVATE
  atomic_output.cpp
  input_file.cpp
  mp4_writer.cpp
  ply_writer.cpp
  png_writer.cpp
  progress.cpp
  stats_csv_writer.cpp)
