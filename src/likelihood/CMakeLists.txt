conetrack_module(likelihood
  SOURCES edge_cue.cc likelihood.cc occlusion.cc histogram_model.cc limb2d.cc ridge_cue.cc
          flow_cue.cc training.cc throughput.cc cue_panel.cc discrimination.cc
          training_report.cc
  DEPS conetrack::image conetrack::camera conetrack::body conetrack::core conetrack_opencv
       OpenMP::OpenMP_CXX
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
