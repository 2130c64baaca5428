# basin::formats — the file formats that cross module boundaries: the demonstration set
# (what the teacher writes and the learner reads) and the grasp plan (what inference writes
# and a trial executes), and the JSON helpers basin's JSON formats share (json_io.h, internal).
# It needs no simulator: learn and infer link it, not basin::sim. nlohmann stays private:
# the public headers speak Eigen and basin's own types.
basin_add_module(NAME formats
  SOURCES json_io.cpp grasp_plan.cpp demo_set.cpp
  PUBLIC_DEPS basin::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
