conetrack_test(likelihood_test
  SOURCES edge_cue_test.cc likelihood_test.cc occlusion_test.cc histogram_model_test.cc
          limb2d_test.cc ridge_cue_test.cc flow_cue_test.cc training_test.cc
  DEPS conetrack::likelihood conetrack_scene_testing)
