# Two Gen3 arms on the mobile base share the space in front of it. The right
# arm is held still at its home pose; the left arm reaches across to a goal
# beyond it, and the straight path runs through the right arm's wrist. The
# left arm's obstacle term sees the right arm's links near its end effector,
# and every left link near the right arm is pushed away in the null space.
name: two_arms_shared_workspace
description: the left arm reaches past the held right arm
robot:
  urdf: ROBOTS_DIR/mobile_manipulator.urdf
  srdf: ROBOTS_DIR/mobile_manipulator.srdf
simulation: {dt: 0.002, duration: 10.0, settle_time: 1.0, stop_on_collision: true}
start:
  joints: {left_joint_2: 0.26, left_joint_3: 3.14, left_joint_4: -2.27, left_joint_6: 0.96, left_joint_7: 1.57,
           right_joint_2: 0.26, right_joint_3: 3.14, right_joint_4: -2.27, right_joint_6: 0.96, right_joint_7: 1.57}
arms:
  - arm: left
    end_effector_link: left_end_effector_link
    goal: [0.50, -0.30, 0.62]
    duration: 4.0
    dmp: {K: 25, alpha: 4, basis_functions: 25}
    obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}
    controller: {damping: 0.05, repulsion_distance: 0.1, repulsion_speed: 0.3, tracking_gain: 5.0}
  - {arm: right, end_effector_link: right_end_effector_link, hold: true}
tolerances: {arm: 0.01}
