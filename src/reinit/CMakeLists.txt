conetrack_module(reinit
  SOURCES pso.cc
  DEPS conetrack::core OpenMP::OpenMP_CXX)
