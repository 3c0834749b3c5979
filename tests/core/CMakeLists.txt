conetrack_test(core_test
  SOURCES error_test.cc random_test.cc rotation_test.cc math_test.cc progress_test.cc
          memory_test.cc
  DEPS conetrack::core OpenMP::OpenMP_CXX)
