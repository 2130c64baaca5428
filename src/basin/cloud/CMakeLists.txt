# basin::cloud — meshes, clouds, the virtual depth camera, surface features, object model.
# PCL is private: its headers appear only in the .cpp files. basin_pcl is a build-tree
# interface target (not exported), hence $<BUILD_INTERFACE:...>. The depth camera casts
# rays with its own hierarchy (sensor.cpp), not ODE: see sensor.hpp for why.
basin_add_module(NAME cloud
  SOURCES mesh.cpp ply_io.cpp cloud_io.cpp sensor.cpp features.cpp object_model.cpp
  PUBLIC_DEPS basin::core basin::density
  PRIVATE_DEPS $<BUILD_INTERFACE:basin_pcl>)
