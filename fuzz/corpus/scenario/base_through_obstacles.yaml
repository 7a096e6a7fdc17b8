# The mobile base (differential drive) drives 3 m past two pillars and a
# crate, with both arms held upright inside its footprint, and stops at its
# goal pose. Driving straight at the goal, the base would graze the first
# pillar: its centre line passes 0.29 m from the pillar's face, and the base
# is 0.30 m half wide.
name: base_through_obstacles
description: the base drives to its goal between obstacles
robot:
  urdf: ROBOTS_DIR/mobile_manipulator.urdf
  srdf: ROBOTS_DIR/mobile_manipulator.srdf
simulation: {dt: 0.005, duration: 40.0, settle_time: 1.0, stop_on_collision: true}
start:
  base: {x: 0.0, y: 0.0, yaw_deg: 0}
obstacles:
  - name: pillar_left
    box: {center: [1.2, 0.55, 0.75], size: [0.3, 0.3, 1.5]}
  - name: pillar_right
    box: {center: [2.2, -0.75, 0.75], size: [0.3, 0.3, 1.5]}
  - name: crate
    box: {center: [2.6, 1.45, 0.2], rpy: [0, 0, 0.4], size: [0.4, 0.4, 0.4]}
arms:
  - {arm: left, end_effector_link: left_end_effector_link, hold: true}
  - {arm: right, end_effector_link: right_end_effector_link, hold: true}
base:
  goal: {x: 3.2, y: 0.3, yaw_deg: 30}
  controller: {attraction_gain: 1.0, repulsion_gain: 0.02, influence_distance: 0.6, heading_gain: 2.5,
               max_linear_velocity: 0.5, max_angular_velocity: 1.0, max_linear_acceleration: 0.5,
               max_angular_acceleration: 2.0, position_tolerance: 0.01, angle_tolerance_deg: 1.0}
tolerances: {base_position: 0.02, base_angle_deg: 2}
