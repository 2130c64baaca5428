# basin::hand — hand description (URDF via urdfdom + synergy JSON), forward kinematics,
# adaptive synergy, link geometry queries. urdfdom, console_bridge, tinyxml and nlohmann
# stay private: the public headers speak Eigen and basin's own types.
basin_add_module(NAME hand
  SOURCES hand_model.cpp synergy_io.cpp synergy.cpp kinematics.cpp geometry.cpp
  PUBLIC_DEPS basin::core
  PRIVATE_DEPS urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
