# Bad input for the viewer: a ball already overlapping the Gen3's base link
# when the run starts, so the simulator stops at step 0 with a collision and
# the page must show it (tests/viewer/browser_test.mjs).
name: collide_at_start
description: a ball overlapping the arm's base at t = 0
robot:
  urdf: ../../../robots/gen3.urdf
  arms: [{name: arm, root_link: shoulder_link}]
simulation: {dt: 0.002, duration: 1.0, settle_time: 0.2, stop_on_collision: true}
start:
  joints: {joint_1: 0.0, joint_2: 0.26, joint_3: 3.14, joint_4: -2.27, joint_5: 0.0, joint_6: 0.96, joint_7: 1.57}
obstacles:
  - name: ball
    sphere: {center: [0.0, 0.0, 0.2], radius: 0.1}
arms:
  - arm: arm
    end_effector_link: end_effector_link
    goal: [0.456, 0.45, 0.434]
    duration: 1.0
tolerances: {arm: 0.01}
