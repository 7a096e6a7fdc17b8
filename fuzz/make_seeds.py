#!/usr/bin/env python3
"""Writes the encoded seeds of fuzz/corpus/kernels and fuzz/corpus/monitor
(run from the project root). The other corpora are copies of robots/,
robots/scenarios/ (with "../" replaced by ROBOTS_DIR/) and small meshes
written by hand (fuzz/data/). Values are encoded as ByteReader::bounded reads
them (fuzz/fuzz_support.h): a mode byte, then an int8 numerator over 2^k
(exact values) or a big-endian raw double."""
import struct

R = 'fuzz/corpus/'


def g(v):
    for k in range(8):
        n = v * (1 << k)
        if n == int(n) and -128 <= n <= 127:
            return bytes([k << 2, int(n) & 0xff])
    return bytes([2]) + struct.pack('>d', v)


def pt(*c):
    return b''.join(g(x) for x in c)


# kernels_fuzzer.cpp's records
def sphere(c, r): return pt(*c) + pt(r)
def capsule(p, q, r): return pt(*p) + pt(*q) + pt(r)
def box(t, h, rot=b'\x00\x00'): return rot + pt(*t) + pt(*h)
def hs_axis(axis, neg, off): return bytes([(axis << 1) | (0x80 if neg else 0)]) + pt(off)
def hs(n, off): return b'\x01' + pt(*n) + pt(off)
def rec(i, rev, a, b): return bytes([i + (9 if rev else 0)]) + a + b


PAIRS = [(0, 0), (0, 1), (0, 2), (0, 3), (1, 1), (1, 2), (1, 3), (2, 2), (2, 3)]
tilt = b'\x02\x00' + pt(1, 1, 0) + bytes([30])  # identity tilted by 2^-40 rad
quat = b'\x01\x00' + pt(0.5, 0.5, 0.5, 0.5)
shapes = (sphere((0, 0, 0), 1), capsule((0, 0, 0), (1, 1, 0), 0.25), box((0.5, 0, 0), (0.5, 0.25, 1), quat),
          hs_axis(2, False, 0.5))
kernels = {
    'sphere_sphere_touching': rec(0, 0, sphere((0, 0, 0), 1), sphere((2, 0, 0), 1)),
    'sphere_sphere_coincident': rec(0, 0, sphere((1, 1, 1), 0.5), sphere((1, 1, 1), 0.25)),
    'sphere_capsule_inside': rec(1, 0, sphere((0, 0, 0.5), 0.25), capsule((0, 0, 0), (0, 0, 1), 0.5)),
    'sphere_box_centre_inside': rec(2, 0, sphere((0, 0, 0), 0.125), box((0, 0, 0), (1, 1, 1))),
    'capsule_capsule_parallel': rec(4, 0, capsule((0, 0, 0), (1, 0, 0), 0.5), capsule((0.5, 1, 0), (1.5, 1, 0), 0.5)),
    'capsule_capsule_crossing': rec(4, 0, capsule((-1, 0, 0), (1, 0, 0), 0.5), capsule((0, -1, 0), (0, 1, 0), 0.5)),
    'capsule_box_edge': rec(5, 0, capsule((1, 1, -1), (1, 1, 1), 0.125), box((0, 0, 0), (1, 1, 1), quat)),
    'capsule_halfspace_parallel': rec(6, 1, hs_axis(2, False, 0), capsule((0, 0, 0.5), (3, 0, 0.5), 0.5)),
    'box_box_aligned_edge': rec(7, 0, box((0, 0, 0), (1, 1, 1)), box((2, 2, 0), (1, 1, 1))),
    'box_box_tilted_face': rec(7, 0, box((0, 0, 0), (1, 1, 1)), box((0, 0, 1.9921875), (1, 1, 1), tilt)),
    'box_box_far': rec(7, 0, box((99999, 0, 0), (1e4, 0.5, 0.5)), box((-99999, 0, 0), (1e4, 1e4, 1e4), quat)),
    'box_halfspace_tilted': rec(8, 0, box((0, 0, 1), (1, 1, 1), tilt), hs((0, 0.5, 1), 0.25)),
    'sphere_halfspace_far': rec(3, 0, sphere((1e5, 1e5, 1e5), 1e4), hs_axis(0, True, -1e5)),
    'all_nine': b''.join(rec(i, i % 2 == 1, *[shapes[k] for k in PAIRS[i]]) for i in range(8)),
}


# monitor_fuzzer.cpp's operations: 0 add, 1 move, 2 remove, 3 update, 4 query
def add_sphere(c, r): return b'\x00\x00' + pt(*c) + pt(r)
def add_capsule(p, q, r): return b'\x00\x01' + pt(*p) + pt(*q) + pt(r)
def add_box(c, h): return b'\x00\x02' + pt(0.5) + pt(0, 0, 1) + pt(*c) + pt(*h)
def add_hs(n, o): return b'\x00\x03' + pt(*n) + pt(o)
def update(q, base): return b'\x03' + bytes(q) + pt(*base)
def query(rng, cap): return b'\x04' + pt(rng) + bytes([cap])


NQ = 14  # dual_arm_box.urdf's movable joints
monitor = {
    'home_query': query(0.25, 3),
    'obstacles_update_query': add_sphere((0.5, 0.25, 1), 0.125) + add_box((0, 0.5, 0.5), (0.125, 0.125, 0.25)) +
    add_hs((0, 0, 1), 0) + query(0.5, 2) + update([128] * NQ, (0.25, 0, 0.5)) + query(0.5, 7),
    'move_remove': add_capsule((0, 0, 0.5), (1, 0, 0.5), 0.125) + add_sphere((0, -0.5, 1), 0.25) + b'\x01\x00' +
    b'\x00' + pt(0.25, 0.25, 0.75) + pt(0.125) + query(0.125, 1) + b'\x02\x01' + update([200, 60] * 7, (0, 0, 0)) +
    query(0.25, 4),
    'update_nan': update([255] + [100] * (NQ - 1), (0, 0, 0)) + query(0.125, 2) + update([1, 254] * 7, (1, 1, 3)) +
    query(0.5, 8),
}

for folder, seeds in (('kernels', kernels), ('monitor', monitor)):
    for name, data in seeds.items():
        with open(R + folder + '/' + name, 'wb') as f:
            f.write(data)
