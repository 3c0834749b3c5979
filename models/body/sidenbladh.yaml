# conetrack body model: Sidenbladh, Black & Fleet (ECCV 2000) style body of
# truncated cones with 25 DOF (global translation 3, global rotation 3,
# neck 3, shoulders 3 + 3, elbows 1 + 1, hips 3 + 3, knees 1 + 1).
#
# Units: mm and radians. Frames: world +z up; at the zero pose every part
# frame has the root's orientation: +x the person's right, +y forward, +z up.
# A part's cone runs from its proximal joint (the part frame origin) along
# `direction` for `length`. DOFs act in the order listed (see
# include/conetrack/body/body_model.h). Limits are anatomical ranges after
# Kapandji, "The Physiology of the Joints", rounded outwards by ~10% since
# the cone joints are simplified.
#
# Dimensions: a 1.70 m adult (pelvis to neck 520 mm, upper arm 290, forearm
# 260, thigh 430, shin 420), near the anthropometric means of Winter,
# "Biomechanics and Motor Control of Human Movement", Table 4.1. Hands and
# feet are optional parts (no DOF); the tracker may leave them out.
name: sidenbladh
parts:
  - name: torso
    offset: [0, 0, 0]
    direction: [0, 0, 1]
    length: 520
    radius_proximal: 130
    radius_distal: 145
    dofs:
      - {name: global_tx, type: prismatic, axis: x}
      - {name: global_ty, type: prismatic, axis: y}
      - {name: global_tz, type: prismatic, axis: z}
      - {name: global_rx, type: rotation_vector, axis: x}
      - {name: global_ry, type: rotation_vector, axis: y}
      - {name: global_rz, type: rotation_vector, axis: z}
  - name: head
    parent: torso
    offset: [0, 0, 520]
    direction: [0, 0, 1]
    length: 260
    radius_proximal: 75
    radius_distal: 95
    dofs:
      - {name: neck_flexion, axis: -x, min: -0.70, max: 0.90}
      - {name: neck_lateral, axis: y, min: -0.70, max: 0.70}
      - {name: neck_twist, axis: z, min: -1.40, max: 1.40}
  - name: right_upper_arm
    parent: torso
    offset: [185, 0, 480]
    direction: [0, 0, -1]
    length: 290
    radius_proximal: 50
    radius_distal: 40
    dofs:
      - {name: right_shoulder_flexion, axis: x, min: -1.05, max: 3.15}
      - {name: right_shoulder_abduction, axis: -y, min: -0.50, max: 3.15}
      - {name: right_shoulder_twist, axis: z, min: -1.60, max: 1.60}
  - name: right_forearm
    parent: right_upper_arm
    offset: [0, 0, -290]
    direction: [0, 0, -1]
    length: 260
    radius_proximal: 40
    radius_distal: 30
    dofs:
      - {name: right_elbow, axis: x, min: 0.0, max: 2.70}
  - name: right_hand
    parent: right_forearm
    offset: [0, 0, -260]
    direction: [0, 0, -1]
    length: 170
    radius_proximal: 30
    radius_distal: 25
    optional: true
  - name: left_upper_arm
    parent: torso
    offset: [-185, 0, 480]
    direction: [0, 0, -1]
    length: 290
    radius_proximal: 50
    radius_distal: 40
    dofs:
      - {name: left_shoulder_flexion, axis: x, min: -1.05, max: 3.15}
      - {name: left_shoulder_abduction, axis: y, min: -0.50, max: 3.15}
      - {name: left_shoulder_twist, axis: -z, min: -1.60, max: 1.60}
  - name: left_forearm
    parent: left_upper_arm
    offset: [0, 0, -290]
    direction: [0, 0, -1]
    length: 260
    radius_proximal: 40
    radius_distal: 30
    dofs:
      - {name: left_elbow, axis: x, min: 0.0, max: 2.70}
  - name: left_hand
    parent: left_forearm
    offset: [0, 0, -260]
    direction: [0, 0, -1]
    length: 170
    radius_proximal: 30
    radius_distal: 25
    optional: true
  - name: right_thigh
    parent: torso
    offset: [95, 0, 0]
    direction: [0, 0, -1]
    length: 430
    radius_proximal: 85
    radius_distal: 55
    dofs:
      - {name: right_hip_flexion, axis: x, min: -0.55, max: 2.10}
      - {name: right_hip_abduction, axis: -y, min: -0.50, max: 0.95}
      - {name: right_hip_twist, axis: z, min: -0.85, max: 0.85}
  - name: right_shin
    parent: right_thigh
    offset: [0, 0, -430]
    direction: [0, 0, -1]
    length: 420
    radius_proximal: 55
    radius_distal: 40
    dofs:
      - {name: right_knee, axis: -x, min: 0.0, max: 2.60}
  - name: right_foot
    parent: right_shin
    offset: [0, 0, -420]
    direction: [0, 0.94, -0.34]
    length: 190
    radius_proximal: 40
    radius_distal: 30
    optional: true
  - name: left_thigh
    parent: torso
    offset: [-95, 0, 0]
    direction: [0, 0, -1]
    length: 430
    radius_proximal: 85
    radius_distal: 55
    dofs:
      - {name: left_hip_flexion, axis: x, min: -0.55, max: 2.10}
      - {name: left_hip_abduction, axis: y, min: -0.50, max: 0.95}
      - {name: left_hip_twist, axis: -z, min: -0.85, max: 0.85}
  - name: left_shin
    parent: left_thigh
    offset: [0, 0, -430]
    direction: [0, 0, -1]
    length: 420
    radius_proximal: 55
    radius_distal: 40
    dofs:
      - {name: left_knee, axis: -x, min: 0.0, max: 2.60}
  - name: left_foot
    parent: left_shin
    offset: [0, 0, -420]
    direction: [0, 0.94, -0.34]
    length: 190
    radius_proximal: 40
    radius_distal: 30
    optional: true
# The 15 HumanEva joints. `at`: proximal, distal, or [x, y, z] mm in the part frame.
joints:
  - {name: pelvis, part: torso, at: proximal}
  - {name: thorax, part: torso, at: distal}
  - {name: head, part: head, at: distal}
  - {name: left_shoulder, part: left_upper_arm, at: proximal}
  - {name: left_elbow, part: left_forearm, at: proximal}
  - {name: left_wrist, part: left_forearm, at: distal}
  - {name: right_shoulder, part: right_upper_arm, at: proximal}
  - {name: right_elbow, part: right_forearm, at: proximal}
  - {name: right_wrist, part: right_forearm, at: distal}
  - {name: left_hip, part: left_thigh, at: proximal}
  - {name: left_knee, part: left_shin, at: proximal}
  - {name: left_ankle, part: left_shin, at: distal}
  - {name: right_hip, part: right_thigh, at: proximal}
  - {name: right_knee, part: right_shin, at: proximal}
  - {name: right_ankle, part: right_shin, at: distal}
