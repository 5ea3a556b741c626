target_sources(fluid_engine PRIVATE camera_path.cpp json_reader.cpp scene_file.cpp scene_loader.cpp sun_path.cpp)
