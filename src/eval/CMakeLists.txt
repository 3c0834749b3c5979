conetrack_module(eval
  SOURCES metrics.cc summary_table.cc
  DEPS conetrack::camera conetrack::body conetrack::core nlohmann_json::nlohmann_json)
