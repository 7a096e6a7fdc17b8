// Forward kinematics of the page's robot, as clearance's kinematics.cpp
// computes it: X_WC = X_WP * X_PJ * motion(axis_J, q), the root link at the
// planar base pose (x, y, yaw about +z). Metres and radians; three.js math
// works in doubles, so the page's poses match the library's to rounding.
import { Matrix4, Quaternion, Vector3 } from 'three';

/** Pose {p: [x, y, z], quat: [x, y, z, w]} as a Matrix4. */
export function poseMatrix(pose) {
  return new Matrix4().compose(
    new Vector3(...pose.p),
    new Quaternion(...pose.quat),
    new Vector3(1, 1, 1),
  );
}

/** X_W0 of the planar base [x, y, yaw]. */
export function baseMatrix(base) {
  const [x, y, yaw] = base;
  return new Matrix4().makeRotationZ(yaw).setPosition(x, y, 0);
}

/** The motion of a joint by its value q (rad or m) about or along axis_J. */
function jointMotion(joint, q) {
  const axis = new Vector3(...joint.axis);
  if (joint.type === 'revolute' || joint.type === 'continuous') {
    return new Matrix4().makeRotationAxis(axis.normalize(), q);
  }
  if (joint.type === 'prismatic') {
    const d = axis.normalize().multiplyScalar(q);
    return new Matrix4().makeTranslation(d.x, d.y, d.z);
  }
  return new Matrix4();
}

/**
 * Link poses X_WL (Matrix4, one per link) for configuration q (model order)
 * and base pose [x, y, yaw]. Links come in depth-first order, joint j moving
 * link j + 1 (robot_model.h), so one pass suffices.
 */
export function forwardKinematics(robot, q, base) {
  const X_WL = new Array(robot.links.length);
  X_WL[0] = baseMatrix(base);
  const X_PJ = robot.joints.map((j) => poseMatrix(j.origin));
  robot.joints.forEach((joint, j) => {
    const value = joint.q_index >= 0 ? q[joint.q_index] : 0;
    X_WL[joint.child] = X_WL[joint.parent].clone().multiply(X_PJ[j]).multiply(jointMotion(joint, value));
  });
  return X_WL;
}

/**
 * Largest difference (m) between the page's link poses and the library's
 * (check.X_WL), over positions and the images of the unit axes.
 */
export function kinematicsError(robot, frame, check) {
  const X_WL = forwardKinematics(robot, frame.q, frame.base);
  let worst = 0;
  check.X_WL.forEach((pose, l) => {
    const expected = poseMatrix(pose);
    for (const v of [new Vector3(0, 0, 0), new Vector3(1, 0, 0), new Vector3(0, 1, 0), new Vector3(0, 0, 1)]) {
      const a = v.clone().applyMatrix4(X_WL[l]);
      const b = v.clone().applyMatrix4(expected);
      worst = Math.max(worst, a.distanceTo(b));
    }
  });
  return worst;
}
