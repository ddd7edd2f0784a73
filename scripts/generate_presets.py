#!/usr/bin/env python3
"""Writes the shipped model presets (crates/parastiff/src/mechanism/model/presets/*.toml).

The frames' roll-pitch-yaw angles are computed here, in full precision, from the geometry
stated below (URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)). Run it from the repository
root: `python3 scripts/generate_presets.py`. Pure Python, no dependencies.
"""

import math
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "crates/parastiff/src/mechanism/model/presets"


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def rpy_of(r):
    """URDF roll, pitch, yaw of rotation matrix r; at pitch = ±pi/2 (gimbal lock) yaw = 0."""
    if abs(abs(r[2][0]) - 1.0) < 1e-15:
        pitch = -math.copysign(math.pi / 2, r[2][0])
        roll = math.atan2(-r[0][1], -r[0][2]) if r[2][0] > 0 else math.atan2(r[0][1], r[0][2])
        yaw = 0.0
    else:
        pitch = math.asin(-r[2][0])
        roll = math.atan2(r[2][1], r[2][2])
        yaw = math.atan2(r[1][0], r[0][0])
    clean = [0.0 if abs(v) < 1e-15 else v for v in (roll, pitch, yaw)]
    check = matmul(rot_z(clean[2]), matmul(rot_y(clean[1]), rot_x(clean[0])))
    assert max(abs(check[i][j] - r[i][j]) for i in range(3) for j in range(3)) < 1e-14
    return clean


def vec(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def frame(xyz, rpy):
    return f"{{ xyz = {vec(xyz)}, rpy = {vec(rpy)} }}"


# The Tripteron's leg bases (docs/conventions.md "The legs", `TripteronLeg::base()`):
# X: Ty(1)·Ry(π/2)·Rz(π), Y: Tz(1)·Rx(−π/2), Z: identity.
TRIPTERON_ROTATIONS = {
    "X": matmul(rot_y(math.pi / 2), rot_z(math.pi)),
    "Y": rot_x(-math.pi / 2),
    "Z": rot_z(0.0),
}
TRIPTERON_ORIGINS = {"X": [0.0, 1.0, 0.0], "Y": [0.0, 0.0, 1.0], "Z": [0.0, 0.0, 0.0]}
TRIPTERON_BASES = {
    n: (TRIPTERON_ORIGINS[n], [0.0, 0.0, 0.0] if n == "Z" else rpy_of(TRIPTERON_ROTATIONS[n]))
    for n in "XYZ"
}
#: Where the inverse kinematics starts: the legs' joint values with the platform point at the
#: workspace centre, on the elbow branch sin q2 > 0. A seed near the workspace keeps the
#: continuation from the seed's pose to a target short (fewer IK steps per pose).
SEED_CENTRE = [0.5, 0.5, 0.5]


def tripteron_seed(name, attach_xyz, link):
    """[d, q1, q2, q3] of leg ``name`` (equal links ``link``) with the platform point at
    SEED_CENTRE: the attachment point in the leg frame, then the planar 2R solution."""
    r, o = TRIPTERON_ROTATIONS[name], TRIPTERON_ORIGINS[name]
    a = [SEED_CENTRE[k] + attach_xyz[k] - o[k] for k in range(3)]
    x, y, z = (sum(r[k][i] * a[k] for k in range(3)) for i in range(3))  # Rᵀ a
    c2 = (x * x + y * y - 2.0 * link * link) / (2.0 * link * link)
    q2 = math.acos(c2)
    q1 = math.atan2(y, x) - math.atan2(link * math.sin(q2), link + link * math.cos(q2))
    return [z, q1, q2, -q1 - q2]


def tripteron_leg(name, attach_xyz, link):
    xyz, rpy = TRIPTERON_BASES[name]
    return f"""[[legs]]
name = "{name}"
base = {frame(xyz, rpy)}
# attach rotation = base rotation: the platform frame is the world's when q1 + q2 + q3 = 0
attach = {frame(attach_xyz, rpy)}
seed = {vec(tripteron_seed(name, attach_xyz, link))}   # workspace centre, sin q2 > 0
chain = [
  {{ joint = "prismatic", axis = [0.0, 0.0, 1.0], stiffness = 1.0e6 }},   # elastic actuator, N/m
  {{ joint = "revolute", axis = [0.0, 0.0, 1.0] }},
  {{ link = [{link!r}, 0.0, 0.0] }},
  {{ joint = "revolute", axis = [0.0, 0.0, 1.0] }},
  {{ link = [{link!r}, 0.0, 0.0] }},
  {{ joint = "revolute", axis = [0.0, 0.0, 1.0] }},
]
"""


TRIPTERON_HEAD = """# {title}
# Written by scripts/generate_presets.py; see docs/model-format.md.
name = "{title}"

[materials.aluminium]
young_modulus = 7.0e10                             # Pa
shear_modulus = 2.55e10                            # Pa

[sections.rod]
shape = "circle"
diameter = 0.15                                    # m

[defaults]
material = "aluminium"
section = "rod"
elements = 1

[workspace]
min = {min}
max = {max}
rpy = [0.0, 0.0, 0.0]

"""


def tripteron():
    head = TRIPTERON_HEAD.format(
        title="Tripteron (the paper's robot)", min=vec([0, 0, 0]), max=vec([1, 1, 1])
    )
    return head + "\n".join(tripteron_leg(n, [0.0, 0.0, 0.0], 0.75) for n in "XYZ")


def tripteron_platform():
    # Corners of an equilateral triangle 0.1 m from the platform point, in the platform's
    # xy-plane: X at 0°, Z at 120°, Y at 240°.
    half = 0.05 * math.sqrt(3.0)
    corner = {"X": [0.1, 0.0, 0.0], "Z": [-0.05, half, 0.0], "Y": [-0.05, -half, 0.0]}
    head = TRIPTERON_HEAD.format(
        title="Tripteron with a triangular platform",
        min=vec([0.1, 0.1, 0.1]),
        max=vec([0.9, 0.9, 0.9]),
    )
    return head + "\n".join(tripteron_leg(n, corner[n], 1.0) for n in "XYZ")


# Gough–Stewart 6-UPS: base joints on a 0.5 m circle in pairs (120k ± 15°), platform joints
# on a 0.3 m circle in pairs (60 + 120k ± 15°), home platform point 0.8 m above the base
# centre, platform parallel to the base.
BASE_RADIUS, PLATFORM_RADIUS, HOME_HEIGHT = 0.5, 0.3, 0.8
CYLINDER, PISTON = 0.45, 0.35  # beam lengths, m


def hexapod_leg(i):
    j, second = divmod(i, 2)
    base_angle = math.radians(120 * j + (105 if second else 15))
    platform_angle = math.radians(120 * j + (75 if second else 45))
    b = [BASE_RADIUS * math.cos(base_angle), BASE_RADIUS * math.sin(base_angle), 0.0]
    pr = PLATFORM_RADIUS
    a = [pr * math.cos(platform_angle), pr * math.sin(platform_angle), 0.0]
    s = [a[0] - b[0], a[1] - b[1], HOME_HEIGHT]
    length = math.sqrt(sum(x * x for x in s))
    z = [x / length for x in s]
    # x horizontal (world z × strut), y = z × x: the U joint's axes at the base.
    x = [-z[1], z[0], 0.0]
    nx = math.hypot(x[0], x[1])
    x = [v / nx for v in x]
    y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
    r = [[x[k], y[k], z[k]] for k in range(3)]
    rpy = rpy_of(r)
    extension = length - CYLINDER - PISTON
    return f"""[[legs]]
name = "{i + 1}"
base = {frame(b, rpy)}
attach = {frame(a, rpy)}
seed = [0.0, 0.0, {extension!r}, 0.0, 0.0, 0.0]   # home: strut length {length!r} m
chain = [
  {{ joint = "universal", axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] }},
  {{ link = [0.0, 0.0, {CYLINDER!r}], section = "cylinder" }},
  {{ joint = "prismatic", axis = [0.0, 0.0, 1.0], stiffness = 2.0e7 }},   # actuator, N/m
  {{ link = [0.0, 0.0, {PISTON!r}], section = "piston" }},
  {{ joint = "spherical" }},
]
"""


def gough_stewart():
    head = f"""# Gough–Stewart platform (6-UPS hexapod)
# Written by scripts/generate_presets.py; see docs/model-format.md.
# Base U joints on a {BASE_RADIUS} m circle, platform S joints on a {PLATFORM_RADIUS} m circle,
# both in pairs 30° apart; home: the platform point {HOME_HEIGHT} m above the base centre,
# the platform parallel to the base.
# Each leg's base frame sits at its U joint with z along the home strut.
name = "Gough-Stewart platform (6-UPS)"

[materials.steel]
young_modulus = 2.1e11                             # Pa
shear_modulus = 8.1e10                             # Pa

[sections.cylinder]
shape = "tube"
diameter = 0.05                                    # m
inner_diameter = 0.04                              # m

[sections.piston]
shape = "circle"
diameter = 0.03                                    # m

[defaults]
material = "steel"
elements = 1

[workspace]
min = [-0.1, -0.1, 0.7]
max = [0.1, 0.1, 0.9]
rpy = [0.0, 0.0, 0.0]

"""
    return head + "\n".join(hexapod_leg(i) for i in range(6))


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    for name, text in (
        ("tripteron", tripteron()),
        ("tripteron-platform", tripteron_platform()),
        ("gough-stewart", gough_stewart()),
    ):
        (OUT / f"{name}.toml").write_text(text)
        print("wrote", OUT / f"{name}.toml")
