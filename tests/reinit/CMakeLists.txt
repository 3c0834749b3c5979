conetrack_test(reinit_test
  SOURCES pso_test.cc reinitializer_test.cc failure_training_test.cc
  DEPS conetrack::reinit)
# The options table's contract (YAML through io).
conetrack_test(reinit_options_test
  SOURCES pso_options_test.cc
  DEPS conetrack::reinit conetrack::io)
