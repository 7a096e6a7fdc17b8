// three.js objects for clearance's shapes (sphere, capsule, oriented box,
// half-space), in the frame their fields are given in (the link frame L for a
// robot element, W for an obstacle). Metres.
import {
  BoxGeometry,
  BufferAttribute,
  BufferGeometry,
  CapsuleGeometry,
  DoubleSide,
  Mesh,
  MeshStandardMaterial,
  PlaneGeometry,
  Quaternion,
  SphereGeometry,
  Vector3,
} from 'three';

/** Side of the square drawn for a half-space (m). */
const kHalfspaceDrawnSize = 8;

export function material(color, opacity) {
  return new MeshStandardMaterial({
    color,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
    roughness: 0.6,
    metalness: 0.0,
    side: opacity < 1 ? DoubleSide : undefined,
  });
}

/** A Mesh for `shape` ({type, ...} as scene_page.cpp writes it). */
export function shapeMesh(shape, mat) {
  if (shape.type === 'sphere') {
    const mesh = new Mesh(new SphereGeometry(shape.radius, 24, 16), mat);
    mesh.position.set(...shape.center);
    return mesh;
  }
  if (shape.type === 'capsule') {
    const p = new Vector3(...shape.p);
    const q = new Vector3(...shape.q);
    const length = p.distanceTo(q);
    // CapsuleGeometry's core runs along +y, centred.
    const mesh = new Mesh(new CapsuleGeometry(shape.radius, length, 8, 24), mat);
    mesh.position.copy(p.clone().add(q).multiplyScalar(0.5));
    if (length > 0) {
      mesh.quaternion.setFromUnitVectors(new Vector3(0, 1, 0), q.clone().sub(p).normalize());
    }
    return mesh;
  }
  if (shape.type === 'box') {
    const [hx, hy, hz] = shape.half_extents;
    const mesh = new Mesh(new BoxGeometry(2 * hx, 2 * hy, 2 * hz), mat);
    mesh.position.set(...shape.center);
    mesh.quaternion.copy(new Quaternion(...shape.quat));
    return mesh;
  }
  if (shape.type === 'halfspace') {
    // {x : n . x <= offset}: the boundary plane through offset * n.
    const n = new Vector3(...shape.normal).normalize();
    const mesh = new Mesh(new PlaneGeometry(kHalfspaceDrawnSize, kHalfspaceDrawnSize), mat);
    mesh.position.copy(n.clone().multiplyScalar(shape.offset));
    mesh.quaternion.setFromUnitVectors(new Vector3(0, 0, 1), n);
    return mesh;
  }
  throw new Error(`unknown shape type '${shape.type}'`);
}

function decodeBase64(text) {
  const bytes = atob(text);
  const out = new Uint8Array(bytes.length);
  for (let i = 0; i < bytes.length; ++i) out[i] = bytes.charCodeAt(i);
  return out.buffer;
}

/** A collision mesh ({positions, indices} base64, in L) as a Mesh. */
export function triangleMesh(mesh, mat) {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(new Float32Array(decodeBase64(mesh.positions)), 3));
  geometry.setIndex(new BufferAttribute(new Uint32Array(decodeBase64(mesh.indices)), 1));
  geometry.computeVertexNormals();
  return new Mesh(geometry, mat);
}
