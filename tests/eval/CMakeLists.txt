conetrack_test(eval_test
  SOURCES metrics_test.cc summary_table_test.cc
  DEPS conetrack::eval)
