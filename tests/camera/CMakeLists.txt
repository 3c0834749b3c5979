conetrack_test(camera_test
  SOURCES camera_test.cc cone_projection_test.cc joint_projection_test.cc
  DEPS conetrack::camera conetrack_opencv)
