# One Gen3 arm moves its end effector 0.45 m sideways past a ball whose
# centre is 5 cm beside the straight path, so that the wrist would pass
# through it. Start, goal, obstacle and every other parameter as in
# single_arm_gamma0.yaml; only gamma differs.
name: single_arm_gamma35
description: Hoffmann et al. 2009 with gamma = 35
robot:
  urdf: ROBOTS_DIR/gen3.urdf
  arms: [{name: arm, root_link: shoulder_link}]
simulation: {dt: 0.002, duration: 8.0, settle_time: 1.0, stop_on_collision: true}
start:
  joints: {joint_1: 0.0, joint_2: 0.26, joint_3: 3.14, joint_4: -2.27, joint_5: 0.0, joint_6: 0.96, joint_7: 1.57}
obstacles:
  - name: ball
    sphere: {center: [0.506, 0.225, 0.434], radius: 0.05}
arms:
  - arm: arm
    end_effector_link: end_effector_link
    goal: [0.456, 0.45, 0.434]
    duration: 4.0
    dmp: {K: 25, alpha: 4, basis_functions: 25}
    obstacle_term: {gamma: 35, beta: 2.0, influence_distance: 0.3}
    controller: {damping: 0.05, repulsion_distance: 0.1, repulsion_speed: 0.3, tracking_gain: 5.0}
tolerances: {arm: 0.01}
