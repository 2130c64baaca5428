# basin::objects — the procedural object catalogue: meshes, simulator shapes, mass
# properties, rest poses and metadata; the mesh-building toolkit they are made with.
basin_add_module(NAME objects
  SOURCES mesh_builder.cpp mass_properties.cpp shape.cpp object.cpp catalogue.cpp catalogue_parts.cpp
          catalogue_objects.cpp catalogue_deep.cpp proxy.cpp
  PUBLIC_DEPS basin::core basin::cloud)
