conetrack_module(eval
  SOURCES metrics.cc
  DEPS conetrack::camera conetrack::body conetrack::core nlohmann_json::nlohmann_json)
