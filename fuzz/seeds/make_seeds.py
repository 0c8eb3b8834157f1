#!/usr/bin/env python3
"""Writes the seed corpora fuzz/seeds/<target>/ (committed; run.sh copies them into fuzz/corpus).

The inputs come from the tests: the Section V problem (DeltaLab, legs 1,2,4, pose
(-0.1, 0.1, 0.3)), robot files in the forms of the README and tests/cli/fk.rs, good and bad batch
lines of tests/cli/batch.rs. The binary layouts of hidden_fk and certify_boxes are documented in
fuzz/src/lib.rs (struct Bytes). Regenerate with: python3 fuzz/seeds/make_seeds.py
"""
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    d = os.path.join(HERE, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- DeltaLab geometry (solver/src/robot.rs, Robot::symmetric with the DeltaLab pairing) ---
RB, RE, ALPHA, BETA = 0.27, 0.195, math.radians(4.25), math.radians(5.885)


def deltalab():
    a, p = [None] * 6, [None] * 6
    for k in range(3):
        ca, cp = k * 2 * math.pi / 3, (2 * k + 1) * math.pi / 3
        for s, sign in ((0, -1), (1, 1)):
            j = 2 * k + s
            a[j] = [RB * math.cos(ca + sign * ALPHA), RB * math.sin(ca + sign * ALPHA), 0.0]
            p[j] = [RE * math.cos(cp + sign * BETA), RE * math.sin(cp + sign * BETA), 0.0]
    platform = [p[(n + 5) % 6] for n in range(6)]
    return a, platform


BASE, PLATFORM = deltalab()
POSE = [-0.1, 0.1, 0.3]


def directions(pose, legs):
    out = []
    for n in legs:
        v = [pose[i] + PLATFORM[n - 1][i] - BASE[n - 1][i] for i in range(3)]
        norm = math.sqrt(sum(c * c for c in v))
        out.append([c / norm for c in v])
    return out


SECTION_V_DIRS = directions(POSE, [1, 2, 4])

# --- robot_file: TOML and JSON in the three forms, with and without leg range, and bad ones ---
legs_toml = ",\n  ".join(
    "{ base = [%r, %r, %r], platform = [%r, %r, %r] }" % (*BASE[i], *PLATFORM[i]) for i in range(6)
)
sym_toml = (
    "leg_range = [0.345, 0.485]\n\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\n"
    "base_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n"
)
sym_json = {
    "leg_range": [0.345, 0.485],
    "symmetric": {
        "base_radius": 0.27,
        "platform_radius": 0.195,
        "base_half_angle_deg": 4.25,
        "platform_half_angle_deg": 5.885,
    },
}
legs_json = {
    "legs": [{"base": BASE[i], "platform": PLATFORM[i]} for i in range(6)],
    "leg_range": [0.345, 0.485],
}
arrays_json = {"base": BASE, "platform": PLATFORM}
write("robot_file", "legs.toml", "leg_range = [0.345, 0.485]\nlegs = [\n  %s\n]\n" % legs_toml)
write("robot_file", "symmetric.toml", sym_toml)
write("robot_file", "symmetric_no_range.toml", sym_toml.replace("leg_range = [0.345, 0.485]\n", ""))
write("robot_file", "arrays.toml", "base = %s\nplatform = %s\n" % (json.dumps(BASE), json.dumps(PLATFORM)))
write("robot_file", "symmetric.json", json.dumps(sym_json))
write("robot_file", "legs.json", json.dumps(legs_json))
write("robot_file", "arrays.json", json.dumps(arrays_json))
write("robot_file", "bad_malformed.toml", "legs = [ { base = [0, 0 }\n")
write(
    "robot_file",
    "bad_five_legs.toml",
    "base = [[0.3,0,0],[0,0.3,0],[-0.3,0,0],[0,-0.3,0],[0.2,0.2,0]]\n"
    "platform = [[0.2,0,0],[0,0.2,0],[-0.2,0,0],[0,-0.2,0],[0.1,0.1,0]]\n",
)
collinear = {"base": BASE, "platform": [[0.1 * i, 0.0, 0.0] for i in range(6)]}
write("robot_file", "bad_collinear.json", json.dumps(collinear))
write("robot_file", "bad_range.toml", sym_toml.replace("[0.345, 0.485]", "[0.5, 0.4]"))
write("robot_file", "bad_two_forms.json", json.dumps({**sym_json, **arrays_json}))
# Camera files (solver/src/camera/model.rs): top level, under [camera], in a robot file, bad ones.
camera_toml = (
    "width = 1280\nheight = 1024\nfx = 1000.0\nfy = 1000.0\ncx = 639.5\ncy = 511.5\n"
    "eye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nup = [0.0, 0.0, 1.0]\nleg_radius = 0.015\n"
)
camera_json = {
    "width": 1280, "height": 1024, "fx": 1000.0, "eye": [-0.95, 0.0, 0.5],
    "target": [0.0, 0.0, 0.2], "leg_radii": [0.015, 0.015, 0.02, 0.02, 0.015, 0.015],
    "visible_extent": [0.1, 0.9], "min_segment_px": 10.0,
}
write("robot_file", "camera.toml", camera_toml)
write("robot_file", "camera_table.toml", "[camera]\n" + camera_toml)
write("robot_file", "camera.json", json.dumps(camera_json))
write("robot_file", "robot_with_camera.toml", sym_toml + "\n[camera]\n" + camera_toml)
write("robot_file", "robot_with_camera.json", json.dumps({**legs_json, "camera": camera_json}))
write(
    "robot_file",
    "camera_quaternion.toml",
    "width = 640\nheight = 480\nfx = 500.0\nposition = [-1.0, 0.0, 0.3]\n"
    "quaternion = [0.5, -0.5, 0.5, -0.5]\nleg_radius = 0.02\n",
)
write("robot_file", "bad_camera_focal.toml", camera_toml.replace("fx = 1000.0", "fx = -1.0"))
write("robot_file", "bad_camera_up.toml", camera_toml.replace("up = [0.0, 0.0, 1.0]", "up = [0.95, 0.0, -0.3]"))
write("robot_file", "bad_camera_inside.toml", camera_toml.replace("eye = [-0.95, 0.0, 0.5]", "eye = [0.694075, 0.358264, -0.822459]"))

# --- batch_line: the lines of tests/cli/batch.rs (good and bad) ---
pose = {"position": POSE, "quaternion": [1.0, 0.0, 0.0, 0.0]}
d = dict(zip([1, 2, 4], SECTION_V_DIRS))
lines = {
    "pose": {"id": 1, "legs": [1, 2, 4], "pose": pose},
    "pose_no_quaternion": {"id": "s", "legs": [1, 2, 4], "pose": {"position": POSE}},
    "directions": {"id": "dirs", "legs": [1, 2, 4], "directions": [d[1], d[2], d[4]]},
    "bad_leg": {"id": 3, "legs": [1, 2, 7], "pose": pose},
    "bad_repeated_leg": {"id": 4, "legs": [1, 1, 2], "pose": pose},
    "bad_two_legs": {"id": 5, "legs": [1, 2], "pose": pose},
    "bad_non_unit": {"id": 6, "legs": [1, 2, 4], "directions": [[0.0, 0.0, 2.0], d[2], d[4]]},
    "bad_zero": {"id": 7, "legs": [1, 2, 4], "directions": [d[1], [0.0, 0.0, 0.0], d[4]]},
    "bad_no_observation": {"id": 8, "legs": [1, 2, 4]},
    "bad_collinear_robot": {"id": {"k": [9]}, "robot": collinear, "legs": [1, 2, 4], "pose": pose},
    "robot": {"id": "robot", "robot": {**arrays_json, "leg_range": [0.345, 0.485]}, "legs": [1, 2, 4], "pose": pose},
    "bad_quaternion": {"id": 10, "legs": [1, 2, 4], "pose": {"position": POSE, "quaternion": [1.0, 1.0, 0.0, 0.0]}},
    "other_triple": {"id": 11, "legs": [2, 3, 5], "pose": {"position": [0.05, -0.02, 0.35], "quaternion": [0.9950041652780258, 0.09983341664682815, 0.0, 0.0]}},
}
# Limbs of legs 1, 2, 4 at the Section V pose, seen by the DeltaLab camera (legsight observe
# --pose=-0.1,0.1,0.3 --json), and bad ones.
LIMBS_124 = [
    [[-0.9774947894479431, -0.21095956153282452, 754.094695972023],
     [0.9680575051772571, 0.2507282725780739, -794.4372102280274]],
    [[-0.5880898316298995, 0.8087956169104259, -125.56454119452053],
     [0.6082739146969154, -0.7937271853094674, 81.0868864313276]],
    [[-0.97276503473242, -0.2317934149237929, 545.8494457136378],
     [0.9628492183278821, 0.27003959481044, -604.8220968134752]],
]
lines["limbs"] = {"id": "limbs", "legs": [1, 2, 4], "limbs": LIMBS_124}
lines["limbs_robot_camera"] = {
    "id": "rc", "robot": {**arrays_json, "camera": camera_json}, "legs": [1, 2, 4], "limbs": LIMBS_124,
}
lines["bad_limbs_not_a_line"] = {"id": 15, "legs": [1, 2, 4], "limbs": [[[0, 0, 1], LIMBS_124[0][1]]] + LIMBS_124[1:]}
lines["bad_limbs_two"] = {"id": 16, "legs": [1, 2, 4], "limbs": LIMBS_124[:2]}
for name, v in lines.items():
    write("batch_line", name + ".json", json.dumps(v))
write("batch_line", "bad_malformed.json", '{"id": 12, "legs": [1,2,4], "pose": ')
write("batch_line", "bad_nan.json", '{"id": 13, "legs": [1,2,4], "directions": [[NaN,0,1],[0,0,1],[0,0,1]]}')
write("batch_line", "bad_huge.json", '{"id": 14, "legs": [1,2,4], "pose": {"position": [1e308, 1e308, 1e308]}}')

# --- parse_args: LEGS|POSE|DIRECTIONS ---
dirs_arg = ";".join(",".join(repr(c) for c in v) for v in SECTION_V_DIRS)
write("parse_args", "section_v", "1,2,4|-0.1,0.1,0.3|" + dirs_arg)
write("parse_args", "section_v_quaternion", "1,2,4|-0.1,0.1,0.3,1,0,0,0|" + dirs_arg)
write("parse_args", "rotated", "2,3,5|0.05,-0.02,0.35,0.995,0.0998,0,0|0,0,1;0,0,1;0,0,1")
write("parse_args", "bad", "1,2,7|0,0,abc|0,0;1,2,3")
write("parse_args", "bad_nan", "1, 2 ,4|NaN,0,0.3|inf,0,1;0,0,1;0,0,1")
write("parse_args", "six_legs", "1,2,3,4,5,6|0,0,0.3,1,1,0,0|" + dirs_arg + ";0,0,1")


# --- hidden_fk (layout in fuzz/src/lib.rs) ---
def raw(x):
    return bytes([192]) + struct.pack("<d", x)


TRIPLE_124 = 1  # index of {1,2,4} among the 20 sorted triples
write("hidden_fk", "section_v_observed", bytes([0, TRIPLE_124, 3]) + bytes(32))
write(
    "hidden_fk",
    "section_v_pose",
    bytes([0, TRIPLE_124, 2]) + b"".join(raw(x) for x in POSE + [1.0, 0.0, 0.0, 0.0]),
)
write(
    "hidden_fk",
    "section_v_directions",
    bytes([0, TRIPLE_124, 0]) + b"".join(raw(c) for v in SECTION_V_DIRS for c in v),
)
write(
    "hidden_fk",
    "section_v_directions_normalised",
    bytes([0, TRIPLE_124, 1]) + b"".join(raw(c) for v in SECTION_V_DIRS for c in v),
)
write(
    "hidden_fk",
    "non_finite_directions",
    bytes([0, TRIPLE_124, 1, 240, 0, 0, 0, 0, 244, 248, 0, 0, 0, 0, 0, 0, 0]),
)
write(
    "hidden_fk",
    "perturbed_robot",
    bytes([2, 7, 3, 3]) + struct.pack("<36h", *([3, -5, 0] * 12)) + bytes([0]) + bytes(20),
)
write(
    "hidden_fk",
    "symmetric_robot",
    bytes([3, 12, 2]) + b"".join(raw(x) for x in [0.27, 0.195, 4.25, 5.885] + POSE + [1.0, 0.0, 0.0, 0.0]),
)
write(
    "hidden_fk",
    "explicit_robot",
    bytes([1, TRIPLE_124, 3]) + b"".join(raw(c) for v in BASE + PLATFORM for c in v) + bytes(32),
)
write(
    "hidden_fk",
    "nearly_parallel",
    bytes([0, TRIPLE_124, 3]) + bytes(18) + bytes([17, 1, 255, 0, 0, 1, 0, 255, 0, 1]),
)


# --- certify_boxes ---
def small(x):
    return bytes([0]) + struct.pack("<h", round(x * 1024))


def c(re, im=0.0):
    return small(re) + small(im)


# f1 = z1^2 + z2^2 - 4, f2 = z1 - z2 (the certify crate's doc example), then options (default),
# 2 complex approximations, a real-form approximation, 2 real approximations, boxes.
circle = (
    c(1) + c(0) + c(1) + c(0) + c(0) + c(0)  # quad
    + c(0) + c(0) + c(1) + c(-1)  # lin
    + c(-4) + c(0)  # constant
    + bytes([1])  # real coefficients
    + bytes([0])  # default options
    + bytes([2]) + c(1.414) + c(1.414) + c(-1.414) + c(-1.414)
    + small(1.414) + small(0) + small(1.414) + small(0)
    + small(1.414) + small(1.414) + small(-1.414) + small(-1.414)
    + small(1.3) + small(1.5) + small(1.3) + small(1.5)  # box around (sqrt 2, sqrt 2)
    + small(1.4) + small(1.4) + small(0.35) + small(0.35) + small(0.35) + small(-0.35)
    + small(1.3) + small(1.5) + small(-0.1) + small(0.1) + small(1.3) + small(1.5) + small(-0.1) + small(0.1)
)
write("certify_boxes", "circle_line", circle)
# z1^2 + 1 = 0, z2^2 + 1 = 0: four non-real roots (±i, ±i), four approximations.
four = (
    c(1) + c(0) + c(0) + c(0) + c(0) + c(1)
    + c(0) + c(0) + c(0) + c(0)
    + c(1) + c(1)
    + bytes([1, 0, 4])
    + c(0, 1) + c(0, 1) + c(0, -1) + c(0, 1) + c(0, 1) + c(0, -1) + c(0, -1) + c(0, -1)
)
write("certify_boxes", "four_nonreal", four)
# A double root (z1^2 = 0) with custom options and a NaN coefficient elsewhere.
double = c(1) + bytes(40) + bytes([240]) + bytes(30) + bytes([1, 1, 3, 200, 5, 5, 5, 20, 2, 2])
write("certify_boxes", "double_root_nan", double)

# --- poly_roots: degree byte, then degree + 1 numbers (ascending) ---
def poly(coeffs):
    out = bytes([len(coeffs) - 1])
    for x in coeffs:
        out += bytes([192]) + struct.pack("<d", x)  # raw bits: exact
    return out


# The five octics on which nalgebra's eigensolver hangs (docs/solver.md).
write("poly_roots", "x8_minus_1", poly([-1, 0, 0, 0, 0, 0, 0, 0, 1]))
write("poly_roots", "x8_plus_1", poly([1, 0, 0, 0, 0, 0, 0, 0, 1]))
write("poly_roots", "x2_plus_1_to_4", poly([1, 0, 4, 0, 6, 0, 4, 0, 1]))
write("poly_roots", "x8_minus_x4", poly([0, 0, 0, 0, -1, 0, 0, 0, 1]))
write("poly_roots", "x8_minus_1_7748", poly([-1.7748, 0, 0, 0, 0, 0, 0, 0, 1]))
# A DeltaLab octic whose real root is reached through the complex plane (laguerre tests).
write("poly_roots", "deltalab_octic", poly([30.241347889176506, -131.16430487465294,
                                             269.7575408486761, -338.7204076878438,
                                             279.95523147321626, -154.54618209667225,
                                             55.38425785972551, -11.749629521755391,
                                             1.1284632767604483]))
# A degree-one polynomial whose root overflows (found by fuzzing: both finders now refuse it).
write("poly_roots", "overflow_degree_one", poly([1e300, 1e-300]))
print("seeds written under", HERE)
