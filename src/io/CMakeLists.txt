conetrack_module(io
  SOURCES body_model_io.cc pose_io.cc camera_io.cc video_source.cc h5_store.cc ground_truth.cc
          h5_common.cc results.cc joint_labels.cc likelihood_model_io.cc trial_list.cc
          pca_walking_io.cc example_prior_io.cc motion_prior_io.cc
          tracking_config.cc yaml_util.cc file_util.cc motion_export.cc
  DEPS conetrack::body conetrack::camera conetrack::filter conetrack::likelihood conetrack::prior conetrack_opencv conetrack_hdf5 yaml-cpp
       nlohmann_json::nlohmann_json)
