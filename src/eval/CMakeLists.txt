conetrack_module(eval
  SOURCES metrics.cc
  DEPS conetrack::io conetrack::body nlohmann_json::nlohmann_json)
