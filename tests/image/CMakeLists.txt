conetrack_test(image_test
  SOURCES gaussian_derivatives_test.cc scale_selection_test.cc responses_test.cc
  DEPS conetrack::image conetrack_opencv OpenMP::OpenMP_CXX)

# The options table's contract (testing/options_contract.h: the YAML round
# trip needs the io module, so a separate binary).
conetrack_test(image_options_test
  SOURCES options_test.cc
  DEPS conetrack::image conetrack::io)
