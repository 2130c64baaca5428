# learner.cpp reads the demonstration set (basin::sim's file format); it is added once
# the sim module exists.
set(sources contact_model.cpp configuration_model.cpp model_io.cpp)
set(deps basin::core basin::density basin::cloud basin::hand)
if(EXISTS ${PROJECT_SOURCE_DIR}/src/basin/sim/CMakeLists.txt)
  list(APPEND sources learner.cpp)
  list(APPEND deps basin::sim)
endif()
basin_add_module(NAME learn SOURCES ${sources} PUBLIC_DEPS ${deps} PRIVATE_DEPS nlohmann_json::nlohmann_json)
