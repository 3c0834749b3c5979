conetrack_test(retarget_test
  SOURCES retarget_test.cc
  DEPS conetrack::mocap conetrack::body)
