conetrack_module(mocap
  SOURCES joint_trajectories.cc
  DEPS conetrack::body conetrack::core)
