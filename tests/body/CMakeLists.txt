conetrack_test(body_test
  SOURCES cone_test.cc body_model_test.cc body_pose_test.cc kinematics_test.cc mirror_test.cc
          limb_chains_test.cc
  DEPS conetrack::body)
