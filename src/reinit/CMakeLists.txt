conetrack_module(reinit
  SOURCES pso.cc reinitializer.cc failure_training.cc
  DEPS conetrack::filter conetrack::body conetrack::core OpenMP::OpenMP_CXX)
