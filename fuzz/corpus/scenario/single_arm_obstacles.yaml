# One Gen3 arm reaches 0.45 m sideways through three obstacles near its
# straight path: a ball, a tilted box and a vertical pole (capsule).
name: single_arm_obstacles
description: one arm through several obstacles
robot:
  urdf: ROBOTS_DIR/gen3.urdf
  arms: [{name: arm, root_link: shoulder_link}]
simulation: {dt: 0.002, duration: 10.0, settle_time: 1.0, stop_on_collision: true}
start:
  joints: {joint_1: 0.0, joint_2: 0.26, joint_3: 3.14, joint_4: -2.27, joint_5: 0.0, joint_6: 0.96, joint_7: 1.57}
obstacles:
  - name: ball
    sphere: {center: [0.50, 0.12, 0.45], radius: 0.04}
  - name: box
    box: {center: [0.43, 0.28, 0.38], rpy: [0.3, 0.2, 0.5], size: [0.06, 0.06, 0.06]}
  - name: pole
    capsule: {p: [0.52, 0.36, 0.10], q: [0.52, 0.36, 0.48], radius: 0.025}
arms:
  - arm: arm
    end_effector_link: end_effector_link
    goal: [0.456, 0.45, 0.434]
    duration: 4.0
    dmp: {K: 25, alpha: 4, basis_functions: 25}
    obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}
    controller: {damping: 0.05, repulsion_distance: 0.1, repulsion_speed: 0.3, tracking_gain: 5.0}
tolerances: {arm: 0.01}
