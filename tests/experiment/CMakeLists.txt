conetrack_test(experiment_module_test
  SOURCES experiment_test.cc
  DEPS conetrack::experiment conetrack::io)
