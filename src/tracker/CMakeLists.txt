conetrack_module(tracker
  SOURCES estimates.cc body_pool.cc tracker.cc island_tracker.cc tracking_settings.cc ground_contact.cc
  DEPS conetrack::likelihood conetrack::prior conetrack::filter conetrack::image conetrack::camera
       conetrack::reinit conetrack::body conetrack::core conetrack_opencv OpenMP::OpenMP_CXX)
