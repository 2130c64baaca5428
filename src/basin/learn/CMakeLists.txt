# basin::learn — contact models (Eq. 14–16), the configuration model (Eq. 17), the model
# file, and the learner (demonstration set → models). The demonstration set's format is
# basin::formats: learning needs no simulator. nlohmann stays private.
basin_add_module(NAME learn
  SOURCES contact_model.cpp configuration_model.cpp model_io.cpp learner.cpp
  PUBLIC_DEPS basin::core basin::density basin::cloud basin::hand basin::formats
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
