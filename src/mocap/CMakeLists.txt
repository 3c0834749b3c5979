conetrack_module(mocap
  SOURCES joint_trajectories.cc body_fit.cc retarget_ik.cc retarget.cc
  DEPS conetrack::body conetrack::core)
