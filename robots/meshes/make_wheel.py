#!/usr/bin/env python3
"""Writes wheel.stl: the drive wheel of robots/mobile_manipulator.urdf.

Frame: the axle is the y axis, the wheel's centre plane y = 0.01 m. The tyre
is a 64-sided prism of radius 0.08 m from y = -0.01 to y = 0.03; the hub, a
prism of radius 0.035 m from y = -0.03 to y = -0.01, sits on the -y side
(towards the body on the left side). The right wheel is the same file with
<mesh scale="1 -1 1">, so its hub faces -y's mirror image, the body again.
Metres, ASCII STL, outward normals.
"""
import math
import pathlib

SIDES = 64


def prism(radius, y0, y1):
    ring0 = [(radius * math.cos(2 * math.pi * k / SIDES), y0, radius * math.sin(2 * math.pi * k / SIDES)) for k in range(SIDES)]
    ring1 = [(x, y1, z) for (x, _, z) in ring0]
    tris = []
    c0, c1 = (0.0, y0, 0.0), (0.0, y1, 0.0)
    for k in range(SIDES):
        a0, b0 = ring0[k], ring0[(k + 1) % SIDES]
        a1, b1 = ring1[k], ring1[(k + 1) % SIDES]
        tris += [(a0, b0, b1), (a0, b1, a1)]  # side
        tris += [(c0, b0, a0)]  # cap at y0, normal -y
        tris += [(c1, a1, b1)]  # cap at y1, normal +y
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u = (bx - ax, by - ay, bz - az)
    v = (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(c * c for c in n)) or 1.0
    return tuple(c / length for c in n)


def main():
    tris = prism(0.08, -0.01, 0.03) + prism(0.035, -0.03, -0.01)
    lines = ["solid wheel"]
    for t in tris:
        n = normal(t)
        lines.append(f"  facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}")
        lines.append("    outer loop")
        for p in t:
            lines.append(f"      vertex {p[0]:.9f} {p[1]:.9f} {p[2]:.9f}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid wheel")
    path = pathlib.Path(__file__).with_name("wheel.stl")
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
