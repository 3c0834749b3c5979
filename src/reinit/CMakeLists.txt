conetrack_module(reinit
  SOURCES pso.cc reinitializer.cc
  DEPS conetrack::filter conetrack::body conetrack::core OpenMP::OpenMP_CXX)
