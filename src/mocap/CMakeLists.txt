conetrack_module(mocap
  SOURCES
    joint_trajectories.cc
    skeleton.cc
    text_reader.cc
    asf_amc.cc
    bvh.cc
    motion_file.cc
    body_animation.cc
    body_fit.cc
    retarget_ik.cc
    retarget.cc
    retarget_report.cc
    animation_report.cc
  DEPS conetrack::body conetrack::core nlohmann_json::nlohmann_json)
