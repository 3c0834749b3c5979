conetrack_test(tracker_test
  SOURCES tracker_test.cc
  DEPS conetrack::tracker conetrack::eval conetrack_scene_testing)
