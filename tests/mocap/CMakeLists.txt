conetrack_test(retarget_test
  SOURCES retarget_test.cc retarget_report_test.cc
  DEPS conetrack::mocap conetrack::body)
conetrack_test(mocap_test
  SOURCES
    skeleton_test.cc
    asf_amc_test.cc
    bvh_test.cc
    malformed_input_test.cc
    shared_data_test.cc
    cross_format_test.cc
    motion_file_test.cc
    body_animation_test.cc
    animation_report_test.cc
  DEPS conetrack::mocap)

# The options tables' contract (YAML through io).
conetrack_test(mocap_options_test
  SOURCES options_test.cc
  DEPS conetrack::mocap conetrack::io)
