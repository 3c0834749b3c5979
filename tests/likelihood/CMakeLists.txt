conetrack_test(likelihood_test
  SOURCES edge_cue_test.cc likelihood_test.cc occlusion_test.cc histogram_model_test.cc
          limb2d_test.cc ridge_cue_test.cc flow_cue_test.cc training_test.cc throughput_test.cc
          discrimination_test.cc training_report_test.cc
  DEPS conetrack::likelihood conetrack_scene_testing nlohmann_json::nlohmann_json)
# The shipped model file (models/likelihood/default.h5).
conetrack_test(likelihood_shipped_test
  SOURCES shipped_model_test.cc
  DEPS conetrack::likelihood conetrack::io conetrack_scene_testing nlohmann_json::nlohmann_json)
# The options tables' contract (testing/options_contract.h: the YAML round
# trip needs the io module).
conetrack_test(likelihood_options_test
  SOURCES likelihood_options_test.cc
  DEPS conetrack::likelihood conetrack::io)
