conetrack_test(image_test
  SOURCES gaussian_derivatives_test.cc scale_selection_test.cc responses_test.cc
  DEPS conetrack::image conetrack_opencv OpenMP::OpenMP_CXX)
