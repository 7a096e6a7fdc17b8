# The whole mobile manipulator: the base drives 2.2 m past a pillar to its goal
# pose while both arms, starting upright, reach forward to goals given in the
# base frame; a ball crosses in front of the robot on a path. The default
# scenario of the main job (scripts/main.sh).
name: mobile_manipulator
description: base drives while both arms reach, around a pillar and a moving ball
robot:
  urdf: ROBOTS_DIR/mobile_manipulator.urdf
  srdf: ROBOTS_DIR/mobile_manipulator.srdf
simulation: {dt: 0.004, duration: 30.0, settle_time: 1.0, stop_on_collision: true}
start:
  base: {x: 0.0, y: 0.0, yaw_deg: 0}
obstacles:
  - name: pillar
    box: {center: [1.0, 0.62, 0.75], size: [0.3, 0.3, 1.5]}
  - name: ball
    sphere: {center: [2.9, 1.2, 0.8], radius: 0.08}
    path: {waypoints: [[2.9, -0.8, 0.8]], speed: 0.1, loop: true}
arms:
  - arm: left
    end_effector_link: left_end_effector_link
    frame: base
    goal: [0.55, 0.30, 0.75]
    duration: 6.0
    dmp: {K: 25, alpha: 4, basis_functions: 25}
    obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}
    controller: {damping: 0.05, repulsion_distance: 0.1, repulsion_speed: 0.3, tracking_gain: 5.0}
  - arm: right
    end_effector_link: right_end_effector_link
    frame: base
    goal: [0.55, -0.30, 0.75]
    duration: 6.0
    dmp: {K: 25, alpha: 4, basis_functions: 25}
    obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}
    controller: {damping: 0.05, repulsion_distance: 0.1, repulsion_speed: 0.3, tracking_gain: 5.0}
base:
  goal: {x: 2.2, y: 0.3, yaw_deg: 15}
  controller: {attraction_gain: 1.0, repulsion_gain: 0.02, influence_distance: 0.6, heading_gain: 2.5,
               max_linear_velocity: 0.4, max_angular_velocity: 1.0, max_linear_acceleration: 0.4,
               max_angular_acceleration: 2.0, position_tolerance: 0.01, angle_tolerance_deg: 1.0}
tolerances: {arm: 0.01, base_position: 0.02, base_angle_deg: 2}
