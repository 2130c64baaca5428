basin_add_module(NAME learn
  SOURCES contact_model.cpp configuration_model.cpp
  PUBLIC_DEPS basin::core basin::density basin::cloud basin::hand)
