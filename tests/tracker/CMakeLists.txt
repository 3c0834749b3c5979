conetrack_test(tracker_test
  SOURCES tracker_test.cc
  DEPS conetrack::tracker conetrack::eval conetrack_scene_testing
  TIMEOUT 1500)
conetrack_test(island_tracker_test
  SOURCES island_tracker_test.cc
  DEPS conetrack::tracker conetrack::io conetrack_scene_testing)
conetrack_test(tracker_regression_test
  SOURCES tracker_regression_test.cc
  DEPS conetrack::tracker conetrack::io conetrack_scene_testing
  TIMEOUT 900)
# The fixture holds the bits of the Release build (-O3, CONETRACK_NATIVE) that
# wrote it; the sanitizers change the code generated and so the last bits.
if(CONETRACK_SANITIZE)
  target_compile_definitions(tracker_regression_test PRIVATE CONETRACK_SANITIZED=1)
endif()
conetrack_test(estimates_test
  SOURCES estimates_test.cc
  DEPS conetrack::tracker)
conetrack_test(tracking_settings_test
  SOURCES tracking_settings_test.cc options_table_test.cc ground_contact_test.cc
  DEPS conetrack::tracker conetrack::io conetrack::eval)
# The re-initialisation of a lost arm (reinit/reinitializer.h) in the tracker.
conetrack_test(tracker_reinit_test
  SOURCES reinit_test.cc
  DEPS conetrack::tracker conetrack::io conetrack_scene_testing
  TIMEOUT 900)
