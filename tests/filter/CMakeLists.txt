conetrack_test(filter_test
  SOURCES particle_set_test.cc weights_test.cc resampling_test.cc particle_filter_test.cc
  DEPS conetrack::filter)
