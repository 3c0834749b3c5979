conetrack_module(likelihood
  SOURCES edge_cue.cc flow_cue.cc likelihood.cc occlusion.cc histogram_model.cc
  DEPS conetrack::image conetrack::camera conetrack::body conetrack::core conetrack_opencv)
