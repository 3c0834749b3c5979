conetrack_test(io_test
  SOURCES body_model_io_test.cc pose_io_test.cc camera_io_test.cc video_source_test.cc
          h5_store_test.cc ground_truth_test.cc results_test.cc joint_labels_test.cc
          likelihood_model_io_test.cc trial_list_test.cc pca_walking_io_test.cc
          example_prior_io_test.cc motion_prior_io_test.cc motion_export_test.cc
          options_test.cc failure_model_io_test.cc
  DEPS conetrack::io nlohmann_json::nlohmann_json)
# Tests on the shared development data (video/vtest.avi).
conetrack_test(io_data_test
  SOURCES video_source_data_test.cc
  DEPS conetrack::io
  LABELS data)
