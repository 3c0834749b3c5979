conetrack_module(io
  SOURCES body_model_io.cc pose_io.cc camera_io.cc video_source.cc h5_store.cc ground_truth.cc
          h5_common.cc results.cc joint_labels.cc likelihood_model_io.cc trial_list.cc
          pca_walking_io.cc example_prior_io.cc motion_prior_io.cc failure_model_io.cc
          options_yaml.cc yaml_util.cc file_util.cc motion_export.cc
  DEPS conetrack::body conetrack::camera conetrack::likelihood conetrack::prior conetrack::reinit
       conetrack_opencv yaml-cpp
       nlohmann_json::nlohmann_json
  # HDF5 stays in io (ARCHITECTURE.md): only h5_store.cc includes it, and
  # layering.check fails on an HDF5 header anywhere else.
  PRIVATE_DEPS conetrack_hdf5)
