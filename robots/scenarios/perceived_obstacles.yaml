# The mobile manipulator of mobile_manipulator.yaml on the same drive past a
# pillar and a crossing ball, but its monitor and controllers see obstacles
# only through the depth camera in its head: every 1/30 s the camera casts
# 64 x 48 rays against the obstacles and the robot, the robot's own points
# (within 2 cm) are filtered out, and the rest (spheres of 3 cm) is the
# monitor's "sensor" obstacle set. Clearance and collisions are judged on
# the true obstacles; perceived_clearance_min in trajectory.csv is what the
# controllers saw. The head is tilted 0.35 rad down to see the arms'
# workspace. The ball crosses 10 cm farther out than in
# mobile_manipulator.yaml: on that path the right arm, reaching, hides the
# ball's near side from the head and the self filter takes the ball's points
# within its padding of the arm, so the arm saw the ball too late and
# touched it (a collision of 0.3 mm with 15 Hz, 2 cm spheres and a 3 cm
# padding; 0.65 mm of clearance only with 5 cm spheres at 30 Hz): a head
# camera alone does not see what the arm covers.
name: perceived_obstacles
description: base drives while both arms reach, obstacles seen only by the head camera
robot:
  urdf: ../mobile_manipulator.urdf
  srdf: ../mobile_manipulator.srdf
simulation: {dt: 0.004, duration: 30.0, settle_time: 1.0, stop_on_collision: true}
start:
  base: {x: 0.0, y: 0.0, yaw_deg: 0}
  joints: {head_tilt_joint: 0.35}
obstacles:
  - name: pillar
    box: {center: [1.0, 0.62, 0.75], size: [0.3, 0.3, 1.5]}
  - name: ball
    sphere: {center: [3.0, 1.2, 0.8], radius: 0.08}
    path: {waypoints: [[3.0, -0.8, 0.8]], speed: 0.1, loop: true}
sensor:
  type: camera
  link: head_tilt_link
  xyz: [0.07, 0.0, 0.02]            # the lens, on the front face of the camera head (m)
  rpy: [-1.5707963, 0.0, -1.5707963]  # optical frame: z along the link's +x, x along -y, y along -z
  width: 64
  height: 48
  fov: 1.4                            # rad, horizontal
  max_range: 6.0
  noise: 0.003
  rate: 30
  radius: 0.03
  self_filter_padding: 0.02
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
